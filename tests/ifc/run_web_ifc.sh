#!/usr/bin/env bash
# plan.ifc read by an independent reader: web-ifc (npm) loads the plan.ifc of the demo scene and
# of a two-storey scene and tests/ifc/check_ifc.js checks it against plan.json.
#   tests/ifc/run_web_ifc.sh FLOORSCAN BUILD_DIR
# web-ifc is installed once into BUILD_DIR/npm; without node, npm or the registry the test is
# skipped (exit 77) with a message.
set -euo pipefail
bin=$1
build=$2
here=$(cd "$(dirname "$0")" && pwd)
npm_dir="$build/npm"
version=0.0.81
if ! command -v node >/dev/null; then
    echo "skip: node is not installed (scripts/setup-deps.sh --test installs nodejs and npm)"
    exit 77
fi
if [ ! -f "$npm_dir/node_modules/web-ifc/package.json" ]; then
    if ! command -v npm >/dev/null; then
        echo "skip: npm is not installed (scripts/setup-deps.sh --test installs it)"
        exit 77
    fi
    mkdir -p "$npm_dir"
    if ! timeout 300 npm install --prefix "$npm_dir" --no-audit --no-fund --silent \
            "web-ifc@$version" >"$npm_dir/install.log" 2>&1; then
        echo "skip: npm cannot install web-ifc@$version (registry unreachable?), see $npm_dir/install.log"
        exit 77
    fi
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
