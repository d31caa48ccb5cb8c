#!/usr/bin/env bash
# The random accuracy suite: N scenes drawn from a master seed (suite.py generate) across the
# layout families, sensors, up directions, units, formats and densities; each simulated, planned
# and scored (scene.sh), J at a time; the report goes to BENCHMARKS.md under "## Random suite".
#
#   bench/accuracy/random_suite.sh [--scenes N] [--seed S] [--jobs J] [--bin FLOORSCAN]
#                                  [--out DIR] [--list FILE] [--no-write]
#
#   --scenes    scenes to draw (default 200)
#   --seed      master seed (default 1): the same seed draws the same scenes
#   --jobs      scenes run at once (default: the number of cores); each runs on one thread
#   --list      run the scenes of this list ("name | simulate arguments") instead of drawing
#   --out       working folder (default out/random-suite)
#   --no-write  leave BENCHMARKS.md alone (the report is OUT/random_suite.md)
#
# RoomPlan layouts in ../shared/data/roomplan-captures/ join the draw when `floorscan simulate
# --layout` reads them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${FLOORSCAN:-$root/build/release/bin/floorscan}
out=$root/out/random-suite
scenes=200
seed=1
jobs=$(nproc)
list=""
write=1
while [ $# -gt 0 ]; do
    case "$1" in
        --scenes) scenes=$2; shift 2 ;;
        --seed) seed=$2; shift 2 ;;
        --jobs) jobs=$2; shift 2 ;;
        --bin) bin=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --list) list=$2; shift 2 ;;
        --no-write) write=0; shift ;;
        -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "random_suite.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
[ -x "$bin" ] || { echo "random_suite.sh: no floorscan binary at $bin" >&2; exit 2; }
command -v python3 >/dev/null || { echo "random_suite.sh: python3 is needed" >&2; exit 2; }
mkdir -p "$out"
if [ -n "$list" ]; then
    cp "$list" "$out/scenes.txt"
else
    roomplan=()
    probe=$(mktemp -d "${TMPDIR:-/tmp}/floorscan-roomplan.XXXXXX")
    for f in "$root"/../shared/data/roomplan-captures/*.json; do
        [ -f "$f" ] || continue
        if "$bin" -q simulate --layout "$f" --points 2000 -o "$probe" >/dev/null 2>&1; then
            roomplan+=(--roomplan "$(realpath --relative-to="$root" "$f")")
        fi
    done
    rm -rf "$probe"
    [ ${#roomplan[@]} -gt 0 ] || echo "random_suite.sh: no RoomPlan layouts (simulate cannot read them)" >&2
    python3 "$here/suite.py" generate --scenes "$scenes" --seed "$seed" "${roomplan[@]}" \
        >"$out/scenes.txt"
fi
count=$(grep -cv '^[[:space:]]*\(#\|$\)' "$out/scenes.txt")
echo "random_suite.sh: $count scenes, $jobs at a time, into $out" >&2
start=$(date +%s)
# One scene a line: "name | arguments"; each job runs scene.sh on one thread.
grep -v '^[[:space:]]*\(#\|$\)' "$out/scenes.txt" | (cd "$root" && xargs -d '\n' -P "$jobs" -I{} \
    bash -c 'line="$1"; name=$(echo "${line%%|*}" | xargs); args=${line#*|};
             # shellcheck disable=SC2086
             "$0" --bin "$2" --out "$3/$name" --threads 1 --quiet $args;
             echo "random_suite.sh: $name: $(cat "$3/$name/status")" >&2' \
    "$here/scene.sh" {} "$bin" "$out")
elapsed=$(( $(date +%s) - start ))
revision=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
    revision="$revision with uncommitted changes"
fi
provenance="Measured $(date -u +%Y-%m-%d) at commit $revision on $(nproc) cores, $jobs scenes at"
provenance="$provenance a time on one thread each: $count scenes in $((elapsed / 60)) min $((elapsed % 60)) s."
command="make build && bench/accuracy/random_suite.sh --scenes $scenes --seed $seed"
[ -n "$list" ] && command="bench/accuracy/random_suite.sh --list $list"
python3 "$here/suite.py" report "$out" "$out/scenes.txt" --command "$command" \
    --provenance "$provenance" --markdown "$out/random_suite.md" --summary "$out/summary.json" \
    >/dev/null
echo "random_suite.sh: report in $out/random_suite.md" >&2
if [ "$write" = 1 ]; then
    python3 "$here/suite.py" update "$root/BENCHMARKS.md" "$out/random_suite.md"
    echo "random_suite.sh: wrote the \"## Random suite\" section of BENCHMARKS.md" >&2
fi
