#!/usr/bin/env bash
# Installs npm packages used as test oracles into PREFIX (a folder under build/), once:
#   tests/support/install-npm-oracle.sh PREFIX PACKAGE@VERSION...
# Prints a message and exits 0 without them when node/npm or the registry is unreachable; the
# tests that need them then skip.
set -uo pipefail
prefix=$1
shift
command -v npm >/dev/null && command -v node >/dev/null || {
    echo "npm oracle: node or npm is not installed: skipping $*"
    exit 0
}
missing=()
for spec in "$@"; do
    name=${spec%@*}
    [ -f "$prefix/node_modules/$name/package.json" ] || missing+=("$spec")
done
[ ${#missing[@]} -eq 0 ] && exit 0
mkdir -p "$prefix"
if ! timeout 180 npm install --prefix "$prefix" --no-audit --no-fund --silent "${missing[@]}" \
        >"$prefix/install.log" 2>&1; then
    echo "npm oracle: cannot install ${missing[*]} (npm unreachable?): see $prefix/install.log"
fi
exit 0
