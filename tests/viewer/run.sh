#!/usr/bin/env bash
# ctest "viewer_chromium": plan.html of the demo and of the two-storey scene in headless
# Chromium (chromium_check.js); the demo's page must stay under 2 MB. Exit 77 (skip) without
# node or chromium.
set -euo pipefail
floorscan=$1
here=$(cd "$(dirname "$0")" && pwd)
command -v node >/dev/null || { echo "viewer test: node not installed: skipped"; exit 77; }
command -v chromium >/dev/null || { echo "viewer test: chromium not installed: skipped"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/floorscan_viewer.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$floorscan" --quiet simulate --preset demo-apartment --seed 7 -o "$work/demo" >/dev/null
"$floorscan" --quiet plan "$work/demo/scan.ply" -o "$work/demo/plan" >/dev/null
node "$here/chromium_check.js" "$work/demo/plan/plan.html" "$work/demo/plan/plan.json" \
    --max-bytes 2000000
"$floorscan" --quiet simulate --preset two-storey --seed 1 -o "$work/two" >/dev/null
"$floorscan" --quiet plan "$work/two/scan.ply" -o "$work/two/plan" >/dev/null
node "$here/chromium_check.js" "$work/two/plan/plan.html" "$work/two/plan/plan.json"
