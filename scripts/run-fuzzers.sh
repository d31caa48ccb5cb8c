#!/usr/bin/env bash
# Runs every libFuzzer target in DIR for SECONDS each, seeded from fuzz/corpus/<target>/.
# A crash, leak or sanitizer report fails the run; the reproducer is left in build/fuzz/crashes/.
set -euo pipefail
dir=$1
seconds=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
crashes="$dir/../crashes"
mkdir -p "$crashes"
status=0
count=0
for target in "$dir"/*_fuzz; do
    [ -x "$target" ] || continue
    name=$(basename "$target")
    corpus=$(mktemp -d)
    [ -d "$root/fuzz/corpus/$name" ] && cp -r "$root/fuzz/corpus/$name/." "$corpus/"
    echo "fuzz: $name for ${seconds}s ($(ls "$corpus" | wc -l) seeds)"
    if ! "$target" "$corpus" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
            -timeout=10 -artifact_prefix="$crashes/$name-" -print_final_stats=0 >"$dir/$name.log" 2>&1; then
        echo "fuzz: $name FAILED, see $dir/$name.log"
        tail -40 "$dir/$name.log"
        status=1
    fi
    rm -rf "$corpus"
    count=$((count + 1))
done
echo "fuzz: $count targets run"
exit $status
