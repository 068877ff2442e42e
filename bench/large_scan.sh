#!/usr/bin/env bash
# Issue 7, item 5: a generated scan end to end, each step under /usr/bin/time -v (wall time and
# peak memory), at two sizes side by side: ~1 GB (1024x1024x500 uint16) and ~8 GB
# (2048x2048x1000 uint16).
#
#   bench/large_scan.sh [BUILD_DIR] [DATA_DIR] [SIZES...]    (sizes: 1g 8g; default both)
#   BUDGET_1G=1024 BUDGET_8G=5120 bench/large_scan.sh build /var/tmp/ctvdb-large 1g
#
# The out-of-core steps run with --memory-budget-mb BUDGET_1G / BUDGET_8G (defaults 1024 and
# 5120: well under the tree, about 1.1 GB and 8.8 GB); histogram-ooc-vdb-small runs again at
# SMALL_BUDGET_MB (default 256): peak memory must follow the budget, not the file.
#
# STEPS="ingest histograms ..." runs only those (default: all, in the order below).
# Writes DATA_DIR/results.tsv (size, step, seconds, peak MB, exit code) and each step's log.
# Needs about 3x the scan on disk (raw, .vdb, outputs); deletes each size's files when done
# unless KEEP=1. Run it under `nice` on a shared machine.
set -uo pipefail
BUILD=${1:-build}
DATA=${2:-/var/tmp/ctvdb-large}
shift 2 2>/dev/null || shift $#
SIZES=${*:-1g 8g}
CTVDB=$(realpath "$BUILD/ctvdb")
export CTVDB_QUIET=1
mkdir -p "$DATA"
RESULTS=$DATA/results.tsv
[ -f "$RESULTS" ] || printf 'size\tstep\tseconds\tpeak_MB\texit\n' > "$RESULTS"

STEPS=${STEPS:-phantom ingest histograms histogram-cli histogram-ooc-raw convert-vdb histogram-ooc-vdb histogram-ooc-vdb-small pores-ooc-vdb pores-memory render}
wanted() { [[ " $STEPS " == *" $1 "* ]]; }

# step SIZE NAME COMMAND...: runs it under /usr/bin/time -v, appends a row to results.tsv.
step() {
  local size=$1 name=$2
  wanted "$name" || return 0
  shift 2
  local log=$DATA/${size}_${name}.log
  echo "== $size $name: $*" >&2
  /usr/bin/time -v "$@" > "$log" 2>&1
  local rc=$?
  local wall peak
  wall=$(grep 'Elapsed (wall clock)' "$log" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
  peak=$(grep 'Maximum resident set size' "$log" | awk '{printf "%.0f", $NF / 1024}')
  printf '%s\t%s\t%s\t%s\t%s\n' "$size" "$name" "$wall" "$peak" "$rc" | tee -a "$RESULTS" >&2
  free -m | sed -n 2p >&2
}

# same SIZE WHAT A B: says whether two outputs are byte-identical (when both exist).
same() {
  [ -f "$3" ] && [ -f "$4" ] || return 0
  if cmp -s "$3" "$4"; then echo "$1: $2: identical" | tee -a "$DATA/identical.txt" >&2
  else echo "$1: $2: DIFFER" | tee -a "$DATA/identical.txt" >&2; fi
}

for size in $SIZES; do
  case $size in
    1g) dims="1024 1024 500"; BUDGET_MB=${BUDGET_1G:-1024} ;;
    8g) dims="2048 2048 1000"; BUDGET_MB=${BUDGET_8G:-5120} ;;
    *) echo "unknown size $size (1g, 8g)" >&2; exit 2 ;;
  esac
  p=$DATA/p$size
  [ -f "$p.raw" ] || step "$size" phantom "$CTVDB" phantom "$p.mhd" --dims $dims
  # Ingest into a tree in memory (bench ingest reads the file once first, so it measures the
  # ingest from the page cache, and prints MB/s and the peak over the tree).
  step "$size" ingest "$CTVDB" bench ingest "$p.mhd" --json
  # Leaf statistics and histograms on the tree in memory (no dense baseline: it would need 4x
  # the scan as floats).
  step "$size" histograms "$CTVDB" bench histogram "$p.mhd" --no-dense --json
  # The same through the CLI, the whole tree in memory (the default budget fits it).
  step "$size" histogram-cli "$CTVDB" histogram "$p.mhd" --no-cache --out "$p"
  # Out of core straight from the reader: never more than a window of the tree.
  step "$size" histogram-ooc-raw "$CTVDB" histogram "$p.mhd" --no-cache --memory-budget-mb "$BUDGET_MB" --out "${p}_ooc"
  same "$size" "out-of-core 2D histogram (reader)" "${p}_2d.csv" "${p}_ooc_2d.csv"
  # Export the tree as a .vdb (ingest plus write).
  step "$size" convert-vdb "$CTVDB" convert "$p.mhd" "$p.vdb"
  # Out of core over the .vdb through OpenVDB's delayed loading.
  step "$size" histogram-ooc-vdb "$CTVDB" histogram "$p.vdb" --no-cache --memory-budget-mb "$BUDGET_MB" --out "${p}_vdb"
  same "$size" "out-of-core 2D histogram (.vdb)" "${p}_2d.csv" "${p}_vdb_2d.csv"
  step "$size" histogram-ooc-vdb-small "$CTVDB" histogram "$p.vdb" --no-cache --memory-budget-mb "${SMALL_BUDGET_MB:-256}" --out "${p}_vdbs"
  same "$size" "out-of-core 2D histogram (.vdb, small budget)" "${p}_2d.csv" "${p}_vdbs_2d.csv"
  # Pores with every export, out of core over the .vdb (the analysis comes from its cache).
  step "$size" pores-ooc-vdb "$CTVDB" pores "$p.vdb" --memory-budget-mb "$BUDGET_MB" \
    --vdb "${p}_pores.vdb" --csv "${p}_pores.csv" --json "${p}_pores.json"
  # Pores with the whole tree in memory, to compare.
  step "$size" pores-memory "$CTVDB" pores "$p.mhd" --no-cache --csv "${p}_pores_mem.csv" \
    --vdb "${p}_pores_mem.vdb" --json "${p}_pores_mem.json"
  same "$size" "pores CSV, out of core and in memory" "${p}_pores.csv" "${p}_pores_mem.csv"
  # A render: with --atlas-budget-mb where the renderer has it (issue 7 item 3), else as it is.
  if "$CTVDB" render --help 2>/dev/null | grep -q -- --atlas-budget-mb; then
    step "$size" render "$CTVDB" render "$p.vdb" --mode dvr --size 256 256 --atlas-budget-mb 256 --out "${p}_render.png"
  elif [ "$size" = 1g ] || [ "${RENDER_WITHOUT_BUDGET:-0}" = 1 ]; then
    # Without a GPU budget every visible brick goes to the atlas (the 8 GB scan: about 4.7 GB
    # more, on top of the tree): only on request.
    step "$size" render "$CTVDB" render "$p.vdb" --mode dvr --size 256 256 --out "${p}_render.png"
  fi
  [ "${KEEP:-0}" = 1 ] || rm -f "$p".raw "$p".mhd "$p".vdb "$p"_*.vdb "$p".*cache "$p"_*.csv "$p"_*.png "$p"_*.json "$p"*.ctvdb-cache
done
column -t "$RESULTS" >&2
