#!/usr/bin/env bash
# plan.ifc read by an independent reader: web-ifc (npm) loads the plan.ifc of the demo scene and
# of a two-storey scene and tests/ifc/check_ifc.js checks it against plan.json.
#   tests/ifc/run_web_ifc.sh FLOORSCAN BUILD_DIR
# web-ifc is installed once into BUILD_DIR/npm by scripts/npm-oracles.sh; without node, npm or the
# registry the test is skipped (exit 77) with a message.
set -euo pipefail
bin=$1
build=$2
here=$(cd "$(dirname "$0")" && pwd)
npm_dir="$build/npm"
version=0.0.81
# The one npm oracle installer of the tests; it exits 77 with a message when node, npm or the
# registry cannot be reached.
rc=0
"$here/../../scripts/npm-oracles.sh" "$npm_dir" "web-ifc@$version" || rc=$?
if [ "$rc" -ne 0 ]; then
    echo "skip: web-ifc@$version is not installed (scripts/npm-oracles.sh exit $rc)"
    exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for scene in demo-apartment two-storey; do
    "$bin" --quiet simulate --preset "$scene" --seed 7 -o "$work/$scene" >/dev/null
    "$bin" --quiet plan "$work/$scene/scan.ply" -o "$work/$scene/plan" >/dev/null
    NODE_PATH="$npm_dir/node_modules" node "$here/check_ifc.js" "$work/$scene/plan/plan.ifc" \
        "$work/$scene/plan/plan.json" || status=1
done
exit $status
