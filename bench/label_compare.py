#!/usr/bin/python3
"""Times scipy.ndimage.label on a scan's pore mask, the comparison for ctvdb's pore labelling.

    /usr/bin/python3 bench/label_compare.py SCAN.mhd THRESHOLD [--repeat N] [--connectivity 6|26]

SCAN.mhd is a MetaImage header (as written by `ctvdb phantom`) whose ElementDataFile is a uint16
.raw (a headerless .raw works too with --dims X Y Z). The mask is raw < THRESHOLD (THRESHOLD a
value as read, e.g. the pore threshold `ctvdb pores` prints after "using:"). Prints one JSON
object: the best of N timings of scipy.ndimage.label (6-connected by default), the component
count, and how many components do not touch the scan's border (what ctvdb calls pores before
the size limits). Needs numpy and scipy (Debian: python3-numpy python3-scipy). Not part of CTest.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

TYPES = {"MET_USHORT": np.uint16, "MET_UCHAR": np.uint8, "MET_SHORT": np.int16, "MET_FLOAT": np.float32}


def read_mhd(path):
    header = {}
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for line in f:
            if "=" in line:
                key, value = line.split("=", 1)
                header[key.strip()] = value.strip()
    dims = [int(v) for v in header["DimSize"].split()]
    if len(dims) != 3:
        raise ValueError("need a 3D MetaImage, DimSize = %s" % header["DimSize"])
    dtype = np.dtype(TYPES.get(header.get("ElementType", "MET_USHORT"), np.uint16))
    if header.get("BinaryDataByteOrderMSB", header.get("ElementByteOrderMSB", "False")).lower() == "true":
        dtype = dtype.newbyteorder(">")
    data_file = header["ElementDataFile"]
    if data_file == "LOCAL":
        raise ValueError("inline (LOCAL) data is not supported; use a .mhd with a separate .raw")
    raw = os.path.join(os.path.dirname(os.path.abspath(path)), data_file)
    offset = int(header.get("HeaderSize", "0"))
    return raw, dims, dtype, offset


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scan", help=".mhd header (or a headerless uint16 .raw with --dims)")
    ap.add_argument("threshold", type=float, help="mask = value < threshold")
    ap.add_argument("--dims", type=int, nargs=3, metavar=("X", "Y", "Z"), help="for a headerless .raw")
    ap.add_argument("--repeat", type=int, default=3, help="timings to take, the best is reported")
    ap.add_argument("--connectivity", type=int, default=6, choices=(6, 26))
    args = ap.parse_args()

    try:
        from scipy import ndimage
    except ImportError:
        print(json.dumps({"error": "scipy is not installed (apt-get install python3-scipy)"}))
        return 2

    if args.scan.lower().endswith((".mhd", ".mha")):
        raw, dims, dtype, offset = read_mhd(args.scan)
    else:
        if not args.dims:
            ap.error("a .raw needs --dims X Y Z")
        raw, dims, dtype, offset = args.scan, args.dims, np.dtype(np.uint16), 0
    count = dims[0] * dims[1] * dims[2]
    t0 = time.perf_counter()
    volume = np.fromfile(raw, dtype=dtype, count=count, offset=offset)
    if volume.size != count:
        raise ValueError("%s holds %d voxels, expected %d" % (raw, volume.size, count))
    volume = volume.reshape(dims[2], dims[1], dims[0])  # Z, Y, X: X fastest in the file
    read_s = time.perf_counter() - t0

    structure = ndimage.generate_binary_structure(3, 1 if args.connectivity == 6 else 3)
    times = []
    labels, n = None, 0
    for _ in range(max(1, args.repeat)):
        t = time.perf_counter()
        mask = volume < args.threshold  # the threshold is part of the labelling's cost
        labels, n = ndimage.label(mask, structure=structure)
        times.append(time.perf_counter() - t)

    border = set()
    for face in (labels[0], labels[-1], labels[:, 0], labels[:, -1], labels[:, :, 0], labels[:, :, -1]):
        border.update(np.unique(face).tolist())
    border.discard(0)
    print(json.dumps({
        "scan": args.scan,
        "dims": dims,
        "threshold": args.threshold,
        "connectivity": args.connectivity,
        "mask_voxels": int(np.count_nonzero(labels)),
        "components": int(n),
        "interior_components": int(n) - len(border),
        "label_seconds": min(times),
        "label_seconds_all": times,
        "read_seconds": read_s,
        "scipy": __import__("scipy").__version__,
        "numpy": np.__version__,
    }, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
