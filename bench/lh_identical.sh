#!/bin/bash
# bench/lh_identical.sh OLD NEW: whether two ctvdb binaries give the same LH values, byte for byte
# (`ctvdb lh`'s .vdb and histogram CSV), on the shared scans: uint8, uint16, int16 and a float32
# copy of the walnut, other steps and step limits, a spacing with no exact reciprocal, and the
# engine out of core in chunks. Prints each case and "identical" or "DIFFERENT"; exit 1 on any
# difference. Needs ../shared/data and /usr/bin/python3 with numpy.
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
data=$(realpath "$(dirname "$0")/../../shared/data")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
/usr/bin/python3 -c "
import numpy as np
a = np.fromfile('$data/walnut/walnut_128x96x114_uint16.raw', dtype=np.uint16).astype(np.float32)
(a * np.float32(0.37) + np.float32(3.1)).tofile('$work/walnut_f_128x96x114_float32.raw')"
cases=(
  "engine|$data/engine/engine_256x256x128_uint8.raw"
  "walnut|$data/walnut/walnut_128x96x114_uint16.raw"
  "headsq|$data/headsq/headsq_64x64x93_int16.raw"
  "tooth-step0.25x40|$data/tooth/tooth_103x94x161_uint8.raw --step 0.25 --max-steps 40"
  "walnut-step1x5|$data/walnut/walnut_128x96x114_uint16.raw --step 1 --max-steps 5"
  "walnut-float32|$work/walnut_f_128x96x114_float32.raw"
  "walnut-spacing|$data/walnut/walnut_128x96x114_uint16.raw --spacing 0.3 0.3 0.7"
  "engine-chunks|$data/engine/engine_256x256x128_uint8.raw --memory-budget-mb 8"
)
status=0
for c in "${cases[@]}"; do
  name=${c%%|*}; args=${c#*|}
  for side in old new; do
    mkdir -p "$work/$side/$name"
    bin=$old; [ $side = new ] && bin=$new
    # shellcheck disable=SC2086
    "$bin" lh $args --no-cache --out "$work/$side/$name/lh" > /dev/null 2>&1
    rm -f "$work/$side/$name"/*.png
  done
  if diff -r -q "$work/old/$name" "$work/new/$name" > /dev/null; then echo "$name identical"; else echo "$name DIFFERENT"; status=1; fi
done
exit $status
