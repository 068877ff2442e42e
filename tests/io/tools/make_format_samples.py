"""Writes small scans in the vendors' formats with independent tools (pydicom, DCMTK's img2dcm
and dcmcjpeg/dcmcjpls/dcmcrle/dcmconv, numpy, Pillow, tifffile), each with the voxels it must
read as: CASE.expected.raw (little-endian, X fastest) and CASE.expected.json (dims, type,
spacing, origin). Run by tests/io/vendor_formats_test.cpp: make_format_samples.py CASE OUTDIR.
"""
import gzip
import json
import os
import struct
import subprocess
import sys

import numpy as np

OUT = sys.argv[2]


def expect(case, volume, spacing, origin=(0.0, 0.0, 0.0), path=None):
    """volume: numpy array [z][y][x]."""
    volume.astype(volume.dtype.newbyteorder("<")).tofile(os.path.join(OUT, case + ".expected.raw"))
    names = {"uint8": "uint8", "int16": "int16", "uint16": "uint16", "float32": "float32"}
    meta = {"dims": [volume.shape[2], volume.shape[1], volume.shape[0]], "type": names[str(volume.dtype)],
            "spacing": list(spacing), "origin": list(origin), "path": path or case}
    with open(os.path.join(OUT, case + ".expected.json"), "w") as f:
        json.dump(meta, f)


def ramp(shape, dtype, scale=1, offset=0):
    z, y, x = np.indices(shape)
    return (offset + scale * (x * 7 + y * 13 + z * 29)).astype(dtype)


# --- DICOM -----------------------------------------------------------------------------------

def dicom_slice(path, pixels, z, instance, series="1.2.826.0.1.3680043.2.1125.1", slope=None, intercept=None,
                spacing=(0.5, 0.25), thickness=None, rows_cols=None):
    import pydicom
    from pydicom.dataset import Dataset, FileMetaDataset
    from pydicom.uid import ExplicitVRLittleEndian, generate_uid
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.2"
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = meta
    ds.SOPClassUID = meta.MediaStorageSOPClassUID
    ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
    ds.SeriesInstanceUID = series
    ds.StudyInstanceUID = "1.2.826.0.1.3680043.2.1125.9"
    ds.Modality = "CT"
    ds.Manufacturer = "ctvdb tests"
    ds.KVP = "160"
    ds.XRayTubeCurrent = 62
    ds.StudyDate = "20240102"
    ds.PatientName = "Casting^Part 7"
    ds.PatientID = "COMPONENT-7"
    ds.InstanceNumber = instance
    ds.ImagePositionPatient = [1.5, -2.0, z]
    ds.ImageOrientationPatient = [1, 0, 0, 0, 1, 0]
    ds.PixelSpacing = list(spacing)
    if thickness:
        ds.SliceThickness = thickness
    ds.Rows, ds.Columns = pixels.shape
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    ds.BitsAllocated = 16
    ds.BitsStored = 12 if pixels.dtype == np.uint16 and pixels.max() < 4096 else 16
    ds.HighBit = ds.BitsStored - 1
    ds.PixelRepresentation = 1 if pixels.dtype == np.int16 else 0
    if slope is not None:
        ds.RescaleSlope = slope
        ds.RescaleIntercept = intercept
    ds.PixelData = pixels.tobytes()
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.save_as(path, write_like_original=False)


def series_of(case, nz=5, reverse=False, slope=1, intercept=-1024, dz=2.5, gaps=(), folder=None):
    folder = folder or os.path.join(OUT, case)
    os.makedirs(folder, exist_ok=True)
    stored = ramp((nz, 4, 6), np.uint16, 3, 100)
    order = list(range(nz))
    zs = [10.0 + dz * k + (dz if k in gaps else 0) for k in order]
    for k in order:
        z = zs[k] if not reverse else zs[nz - 1 - k]
        instance = k + 1
        # Files named so that name order is not slice order.
        dicom_slice(os.path.join(folder, "IM%04d" % ((k * 7) % 11)), stored[k if not reverse else nz - 1 - k], z, instance,
                    slope=slope, intercept=intercept)
    values = stored.astype(np.float64) * slope + intercept
    dtype = np.int16 if slope == 1 else np.float32
    expect(case, values.astype(dtype), (0.25, 0.5, dz), (1.5, -2.0, 10.0), path=case)
    return folder


def dicom_cases(case):
    if case == "dicom_ct":
        series_of(case)
    elif case == "dicom_reverse":
        series_of(case, reverse=True)
    elif case == "dicom_slope":
        series_of(case, slope=0.5, intercept=10.25)
    elif case == "dicom_gap":
        series_of(case, nz=6, gaps=(4, 5))
    elif case == "dicom_two_series":
        folder = series_of(case, nz=5)
        os.makedirs(folder, exist_ok=True)
        for k in range(2):
            dicom_slice(os.path.join(folder, "OTHER%d" % k), ramp((1, 4, 6), np.uint16)[0], float(k), k + 1,
                        series="1.2.826.0.1.3680043.2.1125.2")
    elif case.startswith("dicom_codec_"):
        tool = {"jpegls": ["dcmcjpls"], "jpeg": ["dcmcjpeg"], "rle": ["dcmcrle"], "deflate": ["dcmconv", "+td"]}[case[12:]]
        plain = series_of(case, folder=os.path.join(OUT, case + "_plain"))
        os.makedirs(os.path.join(OUT, case), exist_ok=True)
        for name in os.listdir(plain):
            subprocess.check_call(tool + [os.path.join(plain, name), os.path.join(OUT, case, name)])
    elif case == "dicom_multiframe":
        multiframe(case)
    elif case == "dicom_img2dcm":
        img2dcm(case)


def multiframe(case):
    import pydicom
    from pydicom.dataset import Dataset
    folder = os.path.join(OUT, case)
    os.makedirs(folder)
    dicom_slice(os.path.join(folder, "mf.dcm"), np.zeros((4, 6), np.uint16), 0.0, 1)
    ds = pydicom.dcmread(os.path.join(folder, "mf.dcm"))
    stored = ramp((3, 4, 6), np.uint16, 5)
    ds.NumberOfFrames = 3
    ds.PixelData = stored.tobytes()
    del ds.ImagePositionPatient
    frames = []
    for k in (2, 0, 1):  # frames stored out of slice order
        item, plane = Dataset(), Dataset()
        plane.ImagePositionPatient = [0.0, 0.0, 4.0 + 1.5 * k]
        item.PlanePositionSequence = [plane]
        frames.append(item)
    ds.PerFrameFunctionalGroupsSequence = frames
    ds.RescaleSlope, ds.RescaleIntercept = 1, 0
    ds.save_as(os.path.join(folder, "mf.dcm"))
    ordered = stored[[1, 2, 0]]
    expect(case, ordered.astype(np.uint16), (0.25, 0.5, 1.5), (0.0, 0.0, 4.0), path=case)


def img2dcm(case):
    from PIL import Image
    folder = os.path.join(OUT, case)
    os.makedirs(folder)
    stored = ramp((4, 5, 7), np.uint8, 2)
    for k in range(4):
        bmp = os.path.join(OUT, "s%d.bmp" % k)
        Image.fromarray(stored[k], "L").save(bmp)
        z = 20.0 - 0.75 * k  # written top down: reverse slice order
        subprocess.check_call(["img2dcm", "-i", "BMP", bmp, os.path.join(folder, "img%d.dcm" % k),
                               "-k", "SeriesInstanceUID=1.2.826.0.1.3680043.2.1125.5",
                               "-k", "ImagePositionPatient=0\\0\\%g" % z, "-k", "ImageOrientationPatient=1\\0\\0\\0\\1\\0",
                               "-k", "PixelSpacing=0.5\\0.5", "-k", "InstanceNumber=%d" % (k + 1)])
    expect(case, stored[::-1].copy(), (0.5, 0.5, 0.75), (0.0, 0.0, 17.75), path=case)


# --- SkyScan, Nikon, NSI, SCV, VGL ---------------------------------------------------------------

def skyscan(case):
    from PIL import Image
    folder = os.path.join(OUT, case)
    os.makedirs(folder)
    sixteen = case.endswith("png16")
    stored = ramp((5, 6, 9), np.uint16 if sixteen else np.uint8, 31 if sixteen else 1)
    ext = "png" if sixteen else "bmp"
    for k, n in enumerate(range(40, 45)):
        img = Image.fromarray(stored[k].astype(np.uint16) if sixteen else stored[k], "I;16" if sixteen else "L")
        img.save(os.path.join(folder, "part_rec%08d.%s" % (n, ext)))
    Image.fromarray(stored[0]).save(os.path.join(folder, "part_spr.bmp")) if not sixteen else None
    with open(os.path.join(folder, "part_rec.log"), "w") as f:
        f.write("[System]\nScanner=SkyScan1272\n[Acquisition]\nSource Voltage (kV)= 100\nSource Current (uA)= 100\n"
                "Image Pixel Size (um)=4.000000\nStudy Date and Time=07 Jan 2024  10h:53m:19s\n[Reconstruction]\n"
                "Reconstruction Program=NRecon\nPixel Size (um)=8.00000\nResult File Type=%s\nFirst Section=40\n"
                "Last Section=44\nSection to Section Step=1\nFilename Prefix=part_rec\nFilename Index Length=8\n" % ext.upper())
    expect(case, stored, (0.008, 0.008, 0.008), path=case)


def nikon(case):
    a = ramp((3, 4, 5), np.float32, 0.5)
    a.astype("<f4").tofile(os.path.join(OUT, "part.vol"))
    with open(os.path.join(OUT, "part.xtekct"), "w") as f:
        f.write("[XTekCT]\nName=part\nVoxelsX=5\nVoxelsY=4\nVoxelsZ=3\nVoxelSizeX=0.05\nVoxelSizeY=0.05\nVoxelSizeZ=0.06\n"
                "OffsetX=1.5\nUnits=mm\nXraykV=160\nXrayuA=62\nProjections=1571\n")
    b = ramp((3, 4, 5), np.uint16, 9)
    b.astype("<u2").tofile(os.path.join(OUT, "part16.vol"))
    with open(os.path.join(OUT, "part16.xtekVolume"), "w") as f:
        f.write("[XTekCT]\nVoxelsX=5\nVoxelsY=4\nVoxelsZ=3\nVoxelSizeX=0.02\nVoxelSizeY=0.02\nVoxelSizeZ=0.025\n")
    expect("nikon", a, (0.05, 0.05, 0.06), path="part.xtekct")
    expect("nikon16", b, (0.02, 0.02, 0.025), path="part16.xtekVolume")


def nsi(case):
    # NSI order: <Voxels> Y Z X (DREAM3D's reading): the file is X fastest, then Y, then Z slices.
    nx, ny, nz = 6, 4, 5
    a = ramp((nz, ny, nx), np.float32, 0.25)
    a[:3].astype("<f4").tofile(os.path.join(OUT, "vol_1.nsidat"))
    a[3:].astype("<f4").tofile(os.path.join(OUT, "vol_2.nsidat"))
    sx, sy, sz = 0.1, 0.2, 0.3
    with open(os.path.join(OUT, "vol.nsihdr"), "w") as f:
        f.write("<NSI Reconstruction Project>\n  <Project Name>part</Project Name>\n  <kV>150\n  <Volume>\n"
                "    <Voxels> %d %d %d\n    <Location>\n      <Min> %g %g %g\n      <Max> %g %g %g\n    </Location>\n"
                "    <Bit Depth> 32\n  </Volume>\n  <Files>\n    <Name>vol_1.nsidat\n    <NbSlices> 3\n"
                "    <Name>vol_2.nsidat\n    <NbSlices> 2\n  </Files>\n</NSI Reconstruction Project>\n"
                % (ny, nz, nx, -1.0, 0.0, 2.0, -1.0 + ny * sy, nz * sz, 2.0 + nx * sx))
    expect("nsi", a, (sx, sy, sz), (2.0 + sx / 2, -1.0 + sy / 2, sz / 2), path="vol.nsihdr")


def scv(case):
    a = ramp((3, 4, 5), np.uint16, 11)
    head = struct.pack("<6I3d", 1024, 0, 16, 5, 4, 3, 0.1, 0.1, 0.2) + b"\0" * (1024 - 48)
    with open(os.path.join(OUT, "part.uint16_scv"), "wb") as f:
        f.write(head + a.astype("<u2").tobytes())
    expect("scv", a, (0.1, 0.1, 0.2), path="part.uint16_scv")


def vgl(case):
    a = ramp((3, 4, 5), np.int16, -3, 40)
    a.astype("<i2").tofile(os.path.join(OUT, "volume.raw"))
    xml = ('<?xml version="1.0"?><project><object class="VGLScene"><object class="VGLSampleGridImportRaw">'
           '<property name="FileName"><string>C:\\Data\\scans\\volume.raw</string></property>'
           '<property name="GridSize"><value>5 4 3</value></property>'
           '<property name="SamplingDistance"><value>0.07 0.07 0.09</value></property>'
           '<property name="SampleDataType"><value>Int16</value></property>'
           '<property name="Origin"><value>1 2 3</value></property></object></object></project>')
    with gzip.open(os.path.join(OUT, "project.vgl"), "wb") as f:
        f.write(xml.encode())
    expect("vgl", a, (0.07, 0.07, 0.09), (1, 2, 3), path="project.vgl")


def bigtiff(case):
    import tifffile
    a = ramp((4, 5, 6), np.uint16, 17)
    tifffile.imwrite(os.path.join(OUT, "big.tif"), a, bigtiff=True, photometric="minisblack")
    expect("bigtiff", a, (1, 1, 1), path="big.tif")


CASES = {"skyscan_bmp": skyscan, "skyscan_png16": skyscan, "nikon": nikon, "nsi": nsi, "scv": scv, "vgl": vgl,
         "bigtiff": bigtiff}

if __name__ == "__main__":
    name = sys.argv[1]
    if name.startswith("dicom"):
        dicom_cases(name)
    else:
        CASES[name](name)
