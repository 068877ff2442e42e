#!/usr/bin/python3
"""The whole-process 2D histogram in numpy, the peer of `ctvdb histogram` (issue 18 item 2).

    /usr/bin/python3 bench/numpy_histogram.py SCAN.mhd [--json]

Reads an uncompressed MetaImage (or a raw file with --dims and --type), then does what a numpy
user writes: np.gradient with the spacing, the magnitude, np.histogram2d with 256 x 256 bins over
the scan's own ranges. Prints the time of each step and of the whole process (from the start of
the interpreter: imports and reading included, as `/usr/bin/time ctvdb histogram` counts).
np.gradient takes one-sided differences at the border where ctvdb clamps the index (README
"Histograms"), so border bins may differ slightly; the timing is the point. Not part of CTest.
"""
import argparse
import json
import os
import sys
import time

T_START = time.monotonic()
import numpy as np  # noqa: E402  (imports count in the whole-process time)

TYPES = {"MET_UCHAR": np.uint8, "MET_USHORT": np.uint16, "MET_SHORT": np.int16, "MET_FLOAT": np.float32}


def read_header(path):
    fields = {}
    with open(path) as f:
        for line in f:
            if "=" in line:
                key, value = line.split("=", 1)
                fields[key.strip()] = value.strip()
    if fields.get("CompressedData", "False") == "True":
        sys.exit(f"error: {path}: compressed MetaImage is not supported here")
    dims = [int(v) for v in fields["DimSize"].split()]
    spacing = [float(v) for v in fields.get("ElementSpacing", "1 1 1").split()]
    data = os.path.join(os.path.dirname(path), fields["ElementDataFile"])
    return data, dims, spacing, TYPES[fields["ElementType"]]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scan")
    p.add_argument("--dims", type=int, nargs=3)
    p.add_argument("--type", default="uint16")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    if a.scan.endswith(".mhd"):
        data, dims, spacing, dtype = read_header(a.scan)
    else:
        data, dims, spacing, dtype = a.scan, a.dims, [1.0, 1.0, 1.0], np.dtype(a.type)
    times = {}
    t = time.monotonic()
    vol = np.fromfile(data, dtype=dtype).reshape(dims[2], dims[1], dims[0])
    times["read_s"] = time.monotonic() - t
    t = time.monotonic()
    gz, gy, gx = np.gradient(vol.astype(np.float32), spacing[2], spacing[1], spacing[0])
    g = np.sqrt(gx * gx + gy * gy + gz * gz)
    del gx, gy, gz
    times["gradient_s"] = time.monotonic() - t
    t = time.monotonic()
    vmin, vmax = float(vol.min()), float(vol.max())
    gmax = float(g.max())
    h, _, _ = np.histogram2d(g.ravel(), vol.ravel(), bins=256, range=[[0, gmax], [vmin, vmax]])
    times["histogram2d_s"] = time.monotonic() - t
    times["whole_process_s"] = time.monotonic() - T_START
    out = {"scan": a.scan, "numpy": np.__version__, "voxels": int(vol.size), **times,
           "nonzero_bins": int(np.count_nonzero(h)), "total": int(h.sum())}
    if a.json:
        print(json.dumps(out, indent=2))
    else:
        for k, v in out.items():
            print(f"{k:20s} {v}")


if __name__ == "__main__":
    main()
