#!/usr/bin/env bash
# Peak memory of `floorscan plan` over the inputs of the test suite and the fuzz corpora:
#   scripts/plan-peak-memory.sh BIN [LIMIT_MB]
# Runs plan on every seed of fuzz/corpus/{ply,pcd,obj,xyz,las}_fuzz, on the real scans the tests
# read from ../shared/data (when present), and on the simulated scenes the tests make (the
# accuracy subset, the CLI tests' presets, a far-outlier room, the 2 M-point apartment), each
# under a 6 GB address-space cap, and prints one line per input (exit code, seconds, peak MB) and
# the maximum. Fails when any run peaks above LIMIT_MB (2048) or ends by a signal or an internal
# error.
set -uo pipefail
bin=$(realpath "$1")
limit=${2:-2048}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

inputs=()
for target in ply pcd obj xyz las; do
    for f in "$root/fuzz/corpus/${target}_fuzz"/*; do [ -f "$f" ] && inputs+=("$f"); done
done
for f in pcl-room-scans/room_scan1.pcd pcl-room-scans/room_scan2.pcd \
         3dtk-corridor-scans/scan000.3d; do
    [ -f "$root/../shared/data/$f" ] && inputs+=("$root/../shared/data/$f")
done

simulate() {  # name, simulate arguments...
    local name=$1
    shift
    "$bin" -q simulate "$@" -o "$work/sim/$name" >/dev/null 2>&1 &&
        inputs+=("$(ls "$work/sim/$name"/scan.*)")
}
simulate room-small --preset room-small --points 300000
simulate room-rotated --preset room-rotated --points 300000 --rotate 37
simulate apartment-3 --preset apartment-3 --points 2000000
simulate room-utm --preset room-small --points 200000 --offset 500000,5000000,200
simulate room-mm-xyz --preset room-medium --units mm --up +y --points 300000 --format xyz
simulate l-shape --preset l-shape --sensor phone_lidar --rotate 63 --points 1500000
simulate apartment-4 --preset apartment-4 --sensor kinect_v1 --drift 1 --outliers 0.02 \
    --points 1500000
simulate random-3 --random-apartment --rooms 3 --seed 11 --points 30000 --sensor realsense_d435
simulate mesh --preset room-small --format obj-mesh
if [ -f "$work/sim/room-small/scan.ply" ]; then
    # The far-outlier room: 4 clusters of 30 points a kilometre away.
    "$bin" -q simulate --preset room-small --points 300000 --format xyz -o "$work/sim/far" \
        >/dev/null 2>&1
    for c in "1000 0" "-1000 2" "3 1000" "700 -700"; do
        set -- $c
        for i in $(seq 0 29); do echo "$(($1)).$i $(($2)).$i 1.$i 128 128 128"; done
    done >>"$work/sim/far/scan.xyz"
    inputs+=("$work/sim/far/scan.xyz")
fi
printf 'v 0 0 0\nv 1000000 0 0\nv 0 1000000 1000000\nf 1 2 3\n' >"$work/triangle.obj"
inputs+=("$work/triangle.obj")

max=0
max_input=""
failed=0
printf '%-60s %5s %8s %9s\n' input exit seconds peak_MB
for f in "${inputs[@]}"; do
    out="$work/out"
    rm -rf "$out"
    (
        ulimit -v 6291456
        /usr/bin/time -f '%M %e' -o "$work/time" "$bin" -q plan "$f" -o "$out" \
            >"$work/log" 2>&1
    )
    code=$?
    # /usr/bin/time adds "Command exited with non-zero status N" or "Command terminated by
    # signal N" before its own line, which is the last.
    read -r kb seconds < <(tail -1 "$work/time" 2>/dev/null) || { kb=0; seconds=0; }
    grep -q "terminated by signal" "$work/time" && code=signal
    mb=$((kb / 1024))
    printf '%-60s %5s %8s %9s\n' "${f#"$root/"}" "$code" "$seconds" "$mb"
    if [ "$mb" -gt "$max" ]; then max=$mb; max_input=$f; fi
    if [ "$code" = signal ] || grep -q "internal error" "$work/log"; then
        echo "  -> $(head -c 300 "$work/log")"
        failed=1
    fi
done
echo "maximum peak: $max MB (${max_input#"$root/"}), limit $limit MB, ${#inputs[@]} inputs"
[ "$max" -le "$limit" ] && [ "$failed" -eq 0 ]
