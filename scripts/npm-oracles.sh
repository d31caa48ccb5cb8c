#!/usr/bin/env bash
# Installs the npm packages the tests use as independent oracles into DIR, a folder under the
# build tree (never the repository): laz-perf, a LASzip decoder compiled to WASM (Apache-2.0).
#   scripts/npm-oracles.sh DIR
# Exits 0 when they are installed, 77 when node, npm or the registry cannot be reached (the tests
# that use them then skip with that message). Concurrent callers wait for one install.
set -uo pipefail
dir=$1
packages=(laz-perf@0.0.7)
have() { [ -f "$dir/node_modules/laz-perf/package.json" ]; }
have && exit 0
for tool in node npm flock timeout; do
    command -v "$tool" >/dev/null || { echo "npm-oracles: $tool is not installed" >&2; exit 77; }
done
mkdir -p "$dir"
exec 9>"$dir/.install.lock"
flock 9
have && exit 0
if timeout 300 npm install --no-audit --no-fund --no-save --prefix "$dir" "${packages[@]}" \
        >"$dir/npm-install.log" 2>&1 && have; then
    exit 0
fi
echo "npm-oracles: npm install ${packages[*]} failed (registry unreachable?); see" \
     "$dir/npm-install.log" >&2
exit 77
