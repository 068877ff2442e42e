#!/usr/bin/python3
"""Times VTK's vtkGPUVolumeRayCastMapper (offscreen) and vtkFixedPointVolumeRayCastMapper on the
frame `ctvdb bench render` describes (scan, camera, transfer function, size, sample distance), for
the dvr and dvr-shaded modes. Usage: vtk_render_bench.py FRAME.json RESULT.json

Median milliseconds a frame after warm-up frames; each frame is Render() of a fresh view (the
camera azimuth is nudged by 1e-3 degrees so no mapper reuses a cached image), then glFinish via
the window's WaitForCompletion."""
import json
import statistics
import sys
import time

import vtk


def volume_image(frame):
    reader = vtk.vtkImageReader2()
    reader.SetFileName(frame["raw"])
    reader.SetFileDimensionality(3)
    nx, ny, nz = frame["dims"]
    reader.SetDataExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
    reader.SetDataSpacing(*frame["spacing"])
    reader.SetDataOrigin(*frame["origin"])
    {"uint8": reader.SetDataScalarTypeToUnsignedChar, "float32": reader.SetDataScalarTypeToFloat}[frame["type"]]()
    reader.SetDataByteOrderToLittleEndian()
    reader.Update()
    return reader


def volume_property(frame, shaded):
    lo, hi = frame["tf_range"]
    colour = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    table = frame["tf_table"]
    for i, (r, g, b, a) in enumerate(table):
        x = lo + (hi - lo) * i / (len(table) - 1)
        colour.AddRGBPoint(x, r, g, b)
        opacity.AddPoint(x, a)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    # Opacity given per voxel-length sample, as ctvdb's TF is.
    prop.SetScalarOpacityUnitDistance(min(frame["spacing"]))
    ka, kd, ks, shininess = frame["light"]
    prop.SetShade(1 if shaded else 0)
    prop.SetAmbient(ka)
    prop.SetDiffuse(kd)
    prop.SetSpecular(ks)
    prop.SetSpecularPower(shininess)
    return prop


def time_mapper(frame, reader, mapper, shaded):
    mapper.SetInputConnection(reader.GetOutputPort())
    if hasattr(mapper, "SetAutoAdjustSampleDistances"):
        mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(frame["sample_distance"])
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(frame, shaded))
    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(0, 0, 0)
    renderer.AutomaticLightCreationOff()
    light = vtk.vtkLight()
    light.SetLightTypeToHeadlight()
    renderer.AddLight(light)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*frame["size"])
    window.AddRenderer(renderer)
    cam = renderer.GetActiveCamera()
    cam.SetPosition(*frame["eye"])
    cam.SetFocalPoint(*frame["focal"])
    cam.SetViewUp(*frame["up"])
    cam.SetViewAngle(frame["view_angle"])
    renderer.ResetCameraClippingRange()
    times = []
    for i in range(frame["warmup"] + frame["frames"]):
        cam.Azimuth(1e-3)
        t0 = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        if i >= frame["warmup"]:
            times.append((time.perf_counter() - t0) * 1000.0)
    return statistics.median(times)


def main():
    frame = json.load(open(sys.argv[1]))
    reader = volume_image(frame)
    result = {"vtk": vtk.vtkVersion.GetVTKVersion()}
    for mode, shaded in (("dvr", False), ("dvr-shaded", True)):
        r = {}
        r["gpu_ms"] = time_mapper(frame, reader, vtk.vtkGPUVolumeRayCastMapper(), shaded)
        fixed = vtk.vtkFixedPointVolumeRayCastMapper()
        fixed.SetImageSampleDistance(1.0)
        fixed.SetInteractiveSampleDistance(frame["sample_distance"])
        r["fixed_point_ms"] = time_mapper(frame, reader, fixed, shaded)
        result[mode] = r
    json.dump(result, open(sys.argv[2], "w"), indent=2)


if __name__ == "__main__":
    main()
