#!/usr/bin/env bash
# One scene of the accuracy suites: `floorscan simulate ARGS`, `floorscan plan` of the scan and
# `floorscan eval --json` of the plan against gt.json, in OUT (default out/scene).
#
#   bench/accuracy/scene.sh [--bin FLOORSCAN] [--out DIR] [--threads N] ARGS...
#
# Writes OUT/scene/ (scan, gt.json), OUT/plan/plan.json, OUT/eval.json, OUT/status ("ok" or what
# failed) and OUT/seconds (of `floorscan plan`). A failed or timed-out plan is scored as an empty
# plan, so that its misses count. Prints the eval table unless --quiet.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${FLOORSCAN:-$root/build/release/bin/floorscan}
out=$root/out/scene
threads=0
quiet=0
while [ $# -gt 0 ]; do
    case "$1" in
        --bin) bin=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --threads) threads=$2; shift 2 ;;
        --quiet) quiet=1; shift ;;
        -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) break ;;
    esac
done
# Seconds a plan may take before it counts as failed (a 10 M-point scan takes about 5 s alone).
limit=${FLOORSCAN_SCENE_TIMEOUT:-600}
rm -rf "$out"
mkdir -p "$out"
if ! timeout "$limit" "$bin" -q --threads "$threads" simulate "$@" -o "$out/scene" \
    >"$out/simulate.log" 2>&1; then
    echo "simulate failed" >"$out/status"
    echo "scene: simulate failed: $(tail -1 "$out/simulate.log")" >&2
    exit 0
fi
scan=$(find "$out/scene" -maxdepth 1 -name 'scan.*' | head -1)
status=ok
start=$(date +%s.%N)
if ! timeout "$limit" "$bin" -q --threads "$threads" plan "$scan" -o "$out/plan" --no-render \
    >"$out/plan.log" 2>&1; then
    status="plan failed"
    grep -q . "$out/plan.log" || status="plan timed out"
    mkdir -p "$out/plan"
    echo '{"schema": "floorscan.plan/1", "levels": []}' >"$out/plan/plan.json"
fi
end=$(date +%s.%N)
awk "BEGIN {printf \"%.2f\n\", $end - $start}" >"$out/seconds"
if ! "$bin" -q eval "$out/plan/plan.json" "$out/scene/gt.json" --json -o "$out/eval.json" \
    >/dev/null 2>"$out/eval.log"; then
    status="eval failed"
fi
echo "$status" >"$out/status"
# The scan is large and can be made again from its arguments.
[ "${FLOORSCAN_KEEP_SCANS:-0}" = 1 ] || rm -f "$out"/scene/scan.*
if [ "$quiet" = 0 ]; then
    "$bin" -q eval "$out/plan/plan.json" "$out/scene/gt.json" 2>/dev/null
    echo "scene: $status; outputs in $out"
fi
