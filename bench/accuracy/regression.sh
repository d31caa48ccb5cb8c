#!/usr/bin/env bash
# Regression guard for `make test`: runs the 3-scene subset of the accuracy benchmark with the
# given floorscan binary and exits non-zero when a figure falls on the wrong side of its threshold
# in thresholds.txt.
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
"$here/run.sh" --bin "$bin" --out "$out" --subset >/dev/null
python3 "$here/accuracy.py" check "$out/summary.json" "$here/thresholds.txt"
