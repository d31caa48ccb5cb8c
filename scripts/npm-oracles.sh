#!/usr/bin/env bash
# Installs npm packages the tests use as independent oracles (laz-perf, web-e57, web-ifc) into
# DIR, a folder under the build tree (never the repository):
#   scripts/npm-oracles.sh DIR PACKAGE@VERSION...
# Exits 0 when they are installed, 77 when node, npm or the registry cannot be reached (the tests
# that use them then skip with that message). Concurrent callers wait for one install.
set -uo pipefail
dir=$1
shift
have() {
    for spec in "$@"; do
        [ -f "$dir/node_modules/${spec%@*}/package.json" ] || return 1
    done
}
have "$@" && exit 0
for tool in node npm flock timeout; do
    command -v "$tool" >/dev/null || { echo "npm-oracles: $tool is not installed" >&2; exit 77; }
done
mkdir -p "$dir"
exec 9>"$dir/.install.lock"
flock 9
have "$@" && exit 0
if timeout 300 npm install --no-audit --no-fund --no-save --prefix "$dir" "$@" \
        >>"$dir/npm-install.log" 2>&1 && have "$@"; then
    exit 0
fi
echo "npm-oracles: npm install $* failed (registry unreachable?); see $dir/npm-install.log" >&2
exit 77
