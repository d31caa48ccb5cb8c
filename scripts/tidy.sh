#!/usr/bin/env bash
# Runs clang-tidy-14 with the checks of .clang-tidy on the project's sources (src/ and apps/; not
# the tests or fuzz targets), JOBS at a time, with the compile commands of BUILD (a clang tree:
# make tidy uses the sanitizer tree's compile_commands.json). Warnings in the project's own
# headers count too; any warning fails the run.
#   scripts/tidy.sh BUILD [FILE...]
# TIDY_CHECKS, when set, replaces .clang-tidy's list of checks (its options still apply).
set -euo pipefail
build=$(cd "${1:?usage: scripts/tidy.sh BUILD [FILE...]}" && pwd)
shift
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${JOBS:-$(nproc)}
tidy=${CLANG_TIDY:-clang-tidy-14}
checks=${TIDY_CHECKS:-}
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json"; exit 1; }
cd "$root"
if [ $# -gt 0 ]; then
    files=("$@")
else
    mapfile -t files < <(find src apps -name '*.cpp' ! -name '*_test.cpp' | sort)
fi
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT

# One file: its diagnostics in LOGS/<n>.log, kept only when clang-tidy failed.
export tidy build root logs checks
tidy_one() {
    local log
    log="$logs/$(echo "$1" | tr / _).log"
    if "$tidy" -p "$build" --quiet --warnings-as-errors='*' ${checks:+--checks="$checks"} \
            --header-filter="^$root/(src|apps)/" "$root/$1" >"$log" 2>&1; then
        rm -f "$log"
    fi
}
export -f tidy_one
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} bash -c 'tidy_one "$1"' _ {}

failed=("$logs"/*.log)
if [ -e "${failed[0]}" ]; then
    # A header's warning appears once per file that includes it: each is shown once.
    grep -hE '(warning|error): ' "${failed[@]}" | grep -v 'warnings generated' | sort -u
    echo "tidy: $(grep -hE '(warning|error): ' "${failed[@]}" | sort -u | wc -l) warnings in" \
         "${#failed[@]} of ${#files[@]} files"
    exit 1
fi
echo "tidy: ${#files[@]} files clean"
