#!/usr/bin/env bash
# The drawing check (src/floorscan/render/drawing_check.h) on plans made from scans: the demo,
# every preset, random apartments and, when ../shared/data is there, the README's real scans.
# Each scene is simulated (or read), planned with `floorscan -v plan`, and the check's line of
# each level is read from the log. Prints a markdown table for BENCHMARKS.md ("Drawing check")
# on stdout, progress on stderr; exits 1 when any level has a collision.
#
#   bench/drawing/run.sh [path/to/floorscan]     default build/release/bin/floorscan
#   OUT=dir bench/drawing/run.sh                 outputs (default build/drawing-check)
#   SCENES="demo apartment-4" bench/drawing/run.sh   a subset (names as in the table)
#   FRESH=1 bench/drawing/run.sh                 simulate again (else OUT's scans are reused)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
floorscan=${1:-$root/build/release/bin/floorscan}
out=${OUT:-$root/build/drawing-check}
shared=$root/../shared/data
[ -x "$floorscan" ] || { echo "drawing check: $floorscan not found" >&2; exit 1; }
[ "${FRESH:-0}" = 1 ] && rm -rf "$out"
mkdir -p "$out"

# name|how: "preset NAME [SIMULATE OPTIONS]", "random ROOMS SEED" or "scan PATH"
scenes=("demo|preset demo-apartment --seed 7")
while read -r name _; do
    [ "$name" = demo-apartment ] && continue
    scenes+=("$name|preset $name --seed 1")
done < <("$floorscan" simulate --list-presets)
for rs in "2 11" "3 12" "4 13" "5 14" "6 15" "8 16" "10 17"; do
    set -- $rs
    scenes+=("random-$1-rooms-seed-$2|random $1 $2")
done
for scan in pcl-room-scans/room_scan1.pcd pcl-room-scans/room_scan2.pcd \
            3dtk-corridor-scans/scan000.3d; do
    [ -f "$shared/$scan" ] && scenes+=("$(basename "${scan%.*}")|scan $shared/$scan")
done

echo "| scene | levels | texts | dimensions | door swings | collisions | left out |"
echo "|---|---|---|---|---|---|---|"
total=0
for entry in "${scenes[@]}"; do
    name=${entry%%|*}
    how=${entry#*|}
    if [ -n "${SCENES:-}" ] && [[ " $SCENES " != *" $name "* ]]; then continue; fi
    dir=$out/$name
    mkdir -p "$dir"
    set -- $how
    kind=$1
    shift
    case $kind in
        preset) input=$dir/sample/scan.ply
                [ -s "$input" ] || "$floorscan" --quiet simulate --preset "$@" -o "$dir/sample" >/dev/null ;;
        random) input=$dir/sample/scan.ply
                [ -s "$input" ] || "$floorscan" --quiet simulate --random-apartment --rooms "$1" \
                    --seed "$2" -o "$dir/sample" >/dev/null ;;
        scan)   input=$1 ;;
    esac
    echo "drawing check: $name" >&2
    if ! "$floorscan" -v plan "$input" -o "$dir/plan" >"$dir/plan.log" 2>&1; then
        echo "| $name | no plan: $(tail -1 "$dir/plan.log") | | | | | |"
        continue
    fi
    # render: <level>: drawing check: N collisions among T texts, D dimensions, S door swings
    # and W wall pieces; L left out
    stats=$(sed -n 's/.*drawing check: \([0-9]*\) collisions among \([0-9]*\) texts, \([0-9]*\) dimensions, \([0-9]*\) door swings and [0-9]* wall pieces; \([0-9]*\) left out.*/\1 \2 \3 \4 \5/p' "$dir/plan.log")
    levels=$(wc -l <<<"$stats")
    read -r c t d s l < <(awk '{c+=$1; t+=$2; d+=$3; s+=$4; l+=$5} END {print c, t, d, s, l}' <<<"$stats")
    total=$((total + c))
    echo "| $name | $levels | $t | $d | $s | $c | $l |"
done
echo
echo "Collisions in all: $total"
[ "$total" -eq 0 ]
