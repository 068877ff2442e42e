#!/bin/bash
# The issue 18 figures of bench/RESULTS.md ("Speed"): two ctvdb builds and numpy side by side,
# ROUNDS rounds (default 3), each round every program back to back on the same scan.
#   bench/speed_figures.sh OLD_CTVDB NEW_CTVDB SCAN.mhd OUTDIR [ROUNDS]
# SCAN: a 512^3 uint16 phantom (ctvdb phantom SCAN --dims 512 512 512). Prints /usr/bin/time's
# wall, user, sys and peak per run; bench ingest JSON, numpy JSON and the pores logs go to OUTDIR.
# Outputs of both builds are kept (OUTDIR/h_old_*, h_new_*, p_old.*, p_new.*) for cmp.
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 OLD_CTVDB NEW_CTVDB SCAN.mhd OUTDIR [ROUNDS]" >&2
  exit 2
fi
declare -A BIN=([old]=$1 [new]=$2)
S=$3
O=$4
ROUNDS=${5:-3}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$O"
T='%e wall %U user %S sys %M KB'
for i in $(seq "$ROUNDS"); do
  for b in old new; do
    "${BIN[$b]}" bench ingest "$S" --json > "$O/ingest_${b}_$i.json" 2> /dev/null
    /usr/bin/time -f "info $b $T" "${BIN[$b]}" info "$S" --no-cache > /dev/null
    /usr/bin/time -f "histogram $b $T" "${BIN[$b]}" histogram "$S" --no-cache --no-lod --out "$O/h_$b" > /dev/null
  done
  /usr/bin/time -f "numpy $T" /usr/bin/python3 "$HERE/numpy_histogram.py" "$S" --json > "$O/numpy_$i.json"
  for b in old new; do
    CTVDB_TIMING=1 /usr/bin/time -f "pores $b $T" "${BIN[$b]}" pores "$S" --no-cache --no-lod \
      --csv "$O/p_$b.csv" --vdb "$O/p_$b.vdb" > "$O/pores_${b}_$i.log" 2>&1
    tail -1 "$O/pores_${b}_$i.log"
  done
done
for f in h_old_1d.csv h_old_2d.csv h_old_2d.png p_old.csv p_old.vdb; do
  cmp -s "$O/$f" "$O/${f/old/new}" && echo "same: $f" || echo "DIFFERENT: $f"
done
