"""numpy's crop and block mean of a raw scan, the reference for --crop and --downsample
(tests/io/subvolume_test.cpp): subvolume_reference.py IN.raw DTYPE NX NY NZ I0 J0 K0 I1 J1 K1 N OUT.raw
Blocks at the far edges hold fewer voxels; integer means round half up: (2 * sum + count) // (2 * count).
"""
import sys

import numpy as np

src, dtype = sys.argv[1], np.dtype(sys.argv[2]).newbyteorder("<")
nx, ny, nz, i0, j0, k0, i1, j1, k1, n = map(int, sys.argv[3:13])
a = np.fromfile(src, dtype).reshape(nz, ny, nx)[k0:k1 + 1, j0:j1 + 1, i0:i1 + 1]
shape = [(s + n - 1) // n for s in a.shape]
sums = np.zeros(shape, np.float64 if dtype.kind == "f" else np.int64)
counts = np.zeros(shape, np.int64)
for dz in range(n):
    for dy in range(n):
        for dx in range(n):
            part = a[dz::n, dy::n, dx::n]
            sl = tuple(slice(0, s) for s in part.shape)
            sums[sl] += part
            counts[sl] += 1
if dtype.kind == "f":
    out = (sums / counts).astype(dtype)
else:
    out = ((2 * sums + counts) // (2 * counts)).astype(dtype)
out.tofile(sys.argv[13])
