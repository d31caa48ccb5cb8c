#!/usr/bin/env bash
# Fails when a C++ source of the checkout differs from what .clang-format makes of it (ctest
# "format"; `make format` rewrites them). Skips (exit 77) without clang-format-14 or outside a git
# checkout, so that a source tarball still tests.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
format=$(command -v clang-format-14 || true)
if [ -z "$format" ]; then
    echo "format: clang-format-14 not installed, skipped"
    exit 77
fi
if ! files=$(git -C "$root" ls-files '*.cpp' '*.h' 2>/dev/null) || [ -z "$files" ]; then
    echo "format: not a git checkout, skipped"
    exit 77
fi
cd "$root"
# One process for all files: the warnings name each file that differs.
# shellcheck disable=SC2086
if ! report=$("$format" --dry-run --Werror $files 2>&1); then
    echo "format: files differ from .clang-format (run make format):"
    grep -o '^[^:]*:[0-9]*' <<<"$report" | cut -d: -f1 | sort -u | sed 's/^/  /'
    exit 1
fi
echo "format: $(wc -w <<<"$files") files as .clang-format has them"
