#!/usr/bin/env bash
# The GPU check (issue 18 item 6), prepared for a machine with a GPU and run as one script:
# builds ctvdb in Release, generates an N^3 uint16 phantom (default 1024^3), runs `ctvdb bench
# render --all-modes` at SIZE^2 (default 1024^2: every mode, empty-space skipping on and off),
# then renders a large phantom (default 2048x2048x1000, 8 GB) at an atlas budget, and writes one
# JSON with the device, the timings, the frame rates and the peak memory. Sized to fit in 10
# minutes on a GPU machine with 16 cores; the test `gpu_check_small` runs it here on llvmpipe at
# a small size (`--dims 48 --size 96 --big 64x64x48`).
#
#   bench/gpu_check.sh [--ctvdb BIN] [--build DIR] [--work DIR] [--dims N] [--size S]
#                      [--big XxYxZ|none] [--big-budget-mb MB] [--frames F] [--out FILE.json]
#
# --ctvdb BIN uses a ctvdb already built (no build step). Exit 2 for bad options, 1 when a step
# fails (its log is named), 0 with the JSON written.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
ctvdb="" build="$here/build-release" work="${TMPDIR:-/tmp}/ctvdb_gpu_check" dims=1024 size=1024
big="2048x2048x1000" budget=4096 frames=5 out="gpu_check.json"
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in -h|--help) ;; *) [ $# -ge 2 ] && [[ "$2" != --* ]] || { echo "error: $1: needs a value" >&2; exit 2; } ;; esac
  case "$1" in
    --ctvdb) ctvdb="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --dims) dims="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --big) big="$2"; shift 2 ;;
    --big-budget-mb) budget="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "error: $1: unknown option (--help lists them)" >&2; exit 2 ;;
  esac
done
positive() {  # positive OPTION VALUE
  [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "error: $1: $2 is not a positive whole number" >&2; exit 2; }
}
positive --dims "$dims"; positive --size "$size"; positive --big-budget-mb "$budget"; positive --frames "$frames"
[[ "$big" == none || "$big" =~ ^[1-9][0-9]*x[1-9][0-9]*x[1-9][0-9]*$ ]] ||
  { echo "error: --big: $big is not XxYxZ or none" >&2; exit 2; }
[ -z "$ctvdb" ] || [ -x "$ctvdb" ] || { echo "error: $ctvdb: no such executable (--ctvdb)" >&2; exit 2; }
mkdir -p "$work"
now() { date +%s%N; }
peak_rss() {  # peak_rss COMMAND...: runs it, then prints its peak RSS as /usr/bin/time -v does
  /usr/bin/python3 -c 'import resource, subprocess, sys
rc = subprocess.call(sys.argv[1:])
print("Maximum resident set size (kbytes): %d" % resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr)
sys.exit(rc)' "$@"
}
step() {  # step NAME LOG COMMAND...: runs it, timed; on failure names the log
  local name="$1" log="$2"; shift 2
  echo "gpu_check: $name" >&2
  local t0; t0=$(now)
  if ! "$@" >"$log" 2>&1; then echo "error: $name failed, see $log" >&2; tail -5 "$log" >&2; exit 1; fi
  echo $(( $(now) - t0 )) >"$log.ns"
}

build_s=0
if [ -z "$ctvdb" ]; then
  step "build (Release) in $build" "$work/build.log" bash -c \
    "cmake -S '$here' -B '$build' -G Ninja -DCMAKE_BUILD_TYPE=Release -DCTVDB_PYTHON=OFF && cmake --build '$build' --target ctvdb"
  build_s=$(( $(cat "$work/build.log.ns") / 1000000 ))
  ctvdb="$build/ctvdb"
fi
export CTVDB_QUIET=1
scan="$work/p$dims.mhd"
step "phantom ${dims}^3" "$work/phantom.log" "$ctvdb" phantom "$scan" --dims "$dims" "$dims" "$dims"
step "bench render --all-modes at ${size}^2" "$work/render.log" bash -c \
  "'$ctvdb' bench render '$scan' --size $size $size --frames $frames --json --no-vtk --all-modes >'$work/render.json'"
if [ "$big" != none ]; then
  read -r bx by bz <<<"${big//x/ }"
  step "phantom $big" "$work/big_phantom.log" "$ctvdb" phantom "$work/big.mhd" --dims "$bx" "$by" "$bz"
  step "render $big dvr at ${size}^2, atlas budget $budget MB" "$work/big_render.log" peak_rss \
    "$ctvdb" render "$work/big.mhd" --mode dvr --size "$size" "$size" --atlas-budget-mb "$budget" --out "$work/big.png"
fi
device="$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>/dev/null | head -1 || true)"
/usr/bin/python3 - "$work" "$out" "$dims" "$size" "$big" "$budget" "$build_s" "$device" <<'PY'
import json, os, re, sys
work, out, dims, size, big, budget, build_s, device = sys.argv[1:9]
def seconds(name):
    return int(open(os.path.join(work, name + ".log.ns")).read()) / 1e9
render = json.load(open(os.path.join(work, "render.json")))
modes = {k: v for k, v in render.items() if isinstance(v, dict) and "ms_skipping" in v}
result = {
    "device": device or "no nvidia-smi: " + render.get("gl", "?"),
    "gl": render.get("gl"),
    "build_seconds": int(build_s) / 1000.0,
    "phantom": {"dims": [int(dims)] * 3, "seconds": seconds("phantom")},
    "size": [int(size), int(size)],
    "render": render,
    "fps_skipping": {m: 1000.0 / v["ms_skipping"] for m, v in modes.items()},
    "target": {"mode": "dvr", "fps": 60, "on": "1024^3 at 1024^2, an H100 (GVDB: 35 fps, sparse 1024^3)"},
}
result["target"]["met"] = result["fps_skipping"].get("dvr", 0) >= 60 and int(dims) >= 1024 and int(size) >= 1024
if big != "none":
    log = open(os.path.join(work, "big_render.log")).read()
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", log)
    result["big"] = {
        "dims": [int(x) for x in big.split("x")],
        "phantom_seconds": seconds("big_phantom"),
        "render_seconds": seconds("big_render"),
        "atlas_budget_mb": int(budget),
        "peak_rss_mb": int(rss.group(1)) / 1024 if rss else None,
        "stderr": [l for l in log.splitlines() if re.match(r"(atlas|gpu memory|levels|render|engine)", l)],
    }
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(result, f, indent=2)
os.replace(tmp, out)
print("gpu_check: wrote", out, "- dvr %.1f fps" % result["fps_skipping"].get("dvr", 0), file=sys.stderr)
PY
