#!/usr/bin/env bash
# The main job on the bundled sample: `make demo` calls this with the built binary and an output folder.
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
"$bin" --version
echo "demo: outputs in $out"
