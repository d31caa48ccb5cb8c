#!/usr/bin/env bash
# The accuracy benchmark: for every scene of scenes.txt, `floorscan simulate` a scan with exact
# ground truth, `floorscan plan` it, `floorscan eval --json` the plan against gt.json, then write a
# markdown table per scene and in total to BENCHMARKS.md under "## Accuracy".
#
#   bench/accuracy/run.sh [--bin FLOORSCAN] [--out DIR] [--points N] [--subset] [--no-write]
#                         [--gt-only]
#
#   --bin       the floorscan binary (default: $FLOORSCAN, else build/release/bin/floorscan)
#   --out       working folder for scans, plans and scores (default: out/bench-accuracy)
#   --points    points per simulated scan (default 400000)
#   --subset    only the 3 scenes marked "yes" in scenes.txt; never touches BENCHMARKS.md
#   --no-write  print the table and write OUT/summary.json but leave BENCHMARKS.md alone
#   --gt-only   score a perturbed copy of gt.json instead of running `floorscan plan` (checks the
#               scorer and this script without the plan pipeline)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${FLOORSCAN:-$root/build/release/bin/floorscan}
out=$root/out/bench-accuracy
points=400000
subset=""
write=1
gt_only=0
while [ $# -gt 0 ]; do
    case "$1" in
        --bin) bin=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --points) points=$2; shift 2 ;;
        --subset) subset="--subset"; write=0; shift ;;
        --no-write) write=0; shift ;;
        --gt-only) gt_only=1; shift ;;
        -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
if [ ! -x "$bin" ]; then
    echo "run.sh: no floorscan binary at $bin (build it with 'make build' or pass --bin)" >&2
    exit 2
fi
command -v python3 >/dev/null || { echo "run.sh: python3 is needed" >&2; exit 2; }

mkdir -p "$out"
scenes="$here/scenes.txt"
mapfile -t lines < <(grep -v '^[[:space:]]*\(#\|$\)' "$scenes")
count=0
for line in "${lines[@]}"; do
    name=$(echo "${line%%|*}" | xargs)
    rest=${line#*|}
    in_subset=$(echo "${rest%%|*}" | xargs)
    args=$(echo "${rest#*|}" | xargs)
    if [ -n "$subset" ] && [ "$in_subset" != "yes" ]; then continue; fi
    count=$((count + 1))
    dir="$out/$name"
    rm -rf "$dir"
    mkdir -p "$dir"
    echo "accuracy: [$count] $name: simulate $args" >&2
    # shellcheck disable=SC2086  # the scene's arguments are meant to split
    if ! "$bin" -q simulate $args --points "$points" -o "$dir/scene" >"$dir/simulate.log" 2>&1; then
        echo "simulate failed" >"$dir/status"
        echo "accuracy: $name: simulate failed: $(tail -1 "$dir/simulate.log")" >&2
        continue
    fi
    scan=$(find "$dir/scene" -maxdepth 1 -name 'scan.*' | head -1)
    start=$(date +%s.%N)
    status=ok
    if [ "$gt_only" = 1 ]; then
        mkdir -p "$dir/plan"
        python3 "$here/accuracy.py" perturb "$dir/scene/gt.json" "$dir/plan/plan.json" \
            --shift 0.02,-0.01 --scale 1.003
    elif ! "$bin" -q plan "$scan" -o "$dir/plan" --no-render >"$dir/plan.log" 2>&1; then
        status="plan failed"
        echo "accuracy: $name: plan failed: $(tail -1 "$dir/plan.log")" >&2
        # A failed plan finds nothing: score an empty plan so the totals count its misses.
        mkdir -p "$dir/plan"
        echo '{"schema": "floorscan.plan/1", "levels": []}' >"$dir/plan/plan.json"
    fi
    end=$(date +%s.%N)
    python3 -c "print(f'{$end - $start:.2f}')" >"$dir/seconds"
    if ! "$bin" -q eval "$dir/plan/plan.json" "$dir/scene/gt.json" --json -o "$dir/eval.json" \
        >/dev/null 2>"$dir/eval.log"; then
        status="eval failed"
        echo "accuracy: $name: eval failed: $(tail -1 "$dir/eval.log")" >&2
    fi
    echo "$status" >"$dir/status"
done

reproduce="make build && bench/accuracy/run.sh${subset:+ --subset}"
[ "$bin" != "$root/build/release/bin/floorscan" ] && reproduce="$reproduce --bin ${bin#"$root"/}"
[ "$gt_only" = 1 ] && reproduce="$reproduce --gt-only"
[ "$points" != 400000 ] && reproduce="$reproduce --points $points"
revision=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
    revision="$revision with uncommitted changes"
fi
provenance="Measured $(date -u +%Y-%m-%d) at commit $revision, $(nproc) cores,"
provenance="$provenance $points points per scan."
python3 "$here/accuracy.py" report "$out" "$scenes" $subset --command "$reproduce" \
    --provenance "$provenance" \
    --markdown "$out/accuracy.md" --summary "$out/summary.json"
if [ "$write" = 1 ]; then
    python3 "$here/accuracy.py" update "$root/BENCHMARKS.md" "$out/accuracy.md"
    echo "accuracy: wrote the \"## Accuracy\" section of BENCHMARKS.md" >&2
fi
