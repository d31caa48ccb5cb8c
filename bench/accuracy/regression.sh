#!/usr/bin/env bash
# Regression guard (the accuracy_regression ctest): the 3-scene subset of the accuracy benchmark
# and the hard scenes of hard_scenes.txt, simulated, planned and scored with the given binary,
# two scenes at a time. Fails when
#   - a pooled figure of the subset crosses its limit in thresholds.txt, or
#   - any per-scene check of scene_checks.txt fails (doors or windows missed, room count,
#     coverage, overlap, up direction, room sizes: scene by scene, never pooled)
# except the checks listed in known_failures.txt, which are reported (and a listed check that
# passes is reported so that its line can go).
#
#   bench/accuracy/regression.sh BIN [OUTDIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 1 ]; then
    echo "usage: bench/accuracy/regression.sh FLOORSCAN_BINARY [OUTDIR]" >&2
    exit 2
fi
bin=$1
if [ $# -ge 2 ]; then
    out=$2
else
    out=$(mktemp -d "${TMPDIR:-/tmp}/floorscan-accuracy.XXXXXX")
    trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out/subset" "$out/hard"
"$here/run.sh" --bin "$bin" --out "$out/subset" --subset >/dev/null &
subset=$!
grep -v '^[[:space:]]*\(#\|$\)' "$here/hard_scenes.txt" | xargs -d '\n' -P 2 -I{} \
    bash -c 'line="$1"; name=$(echo "${line%%|*}" | xargs); args=${line#*|};
             # shellcheck disable=SC2086
             "$0" --bin "$2" --out "$3/$name" --threads 1 --quiet $args' \
    "$here/scene.sh" {} "$bin" "$out/hard"
wait "$subset"
status=0
python3 "$here/accuracy.py" check "$out/subset/summary.json" "$here/thresholds.txt" || status=1
python3 "$here/suite.py" check "$here/scene_checks.txt" "$here/known_failures.txt" \
    "$out/subset" "$here/scenes.txt" "$out/hard" "$here/hard_scenes.txt" || status=1
exit $status
