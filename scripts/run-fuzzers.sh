#!/usr/bin/env bash
# Runs every libFuzzer target in DIR, seeded from fuzz/corpus/<target>/, as many at once as there
# are cores (a target runs on one), within about TOTAL seconds of wall time for the whole set:
# each target gets TOTAL x jobs / targets seconds (at least 5). A crash, leak or sanitizer report
# fails the run; the reproducer is left in DIR/../crashes/.
#   scripts/run-fuzzers.sh DIR [TOTAL]        e.g. TOTAL=3600 for a longer hunt
set -euo pipefail
dir=$1
total=${2:-60}
jobs=${FUZZ_JOBS:-$(nproc)}
root=$(cd "$(dirname "$0")/.." && pwd)
crashes="$dir/../crashes"
mkdir -p "$crashes"

# One target: its log in DIR/<target>.log, its status in DIR/<target>.status.
run_one() {
    local target=$1 name corpus
    name=$(basename "$target")
    corpus=$(mktemp -d)
    [ -d "$root/fuzz/corpus/$name" ] && cp -r "$root/fuzz/corpus/$name/." "$corpus/"
    # fuzz/corpus/<target>.shared lists seeds in ../shared/data (third-party files stay there).
    if [ -f "$root/fuzz/corpus/$name.shared" ]; then
        local pattern file
        while read -r pattern; do
            [[ -z $pattern || $pattern == \#* ]] && continue
            for file in "$root"/../shared/data/$pattern; do
                [ -f "$file" ] && cp "$file" "$corpus/"
            done
        done <"$root/fuzz/corpus/$name.shared"
    fi
    echo "fuzz: $name for ${seconds}s ($(ls "$corpus" | wc -l) seeds)"
    if "$target" "$corpus" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
            -timeout=10 -artifact_prefix="$crashes/$name-" -print_final_stats=0 \
            >"$dir/$name.log" 2>&1; then
        echo 0 >"$dir/$name.status"
    else
        echo 1 >"$dir/$name.status"
    fi
    rm -rf "$corpus"
}

targets=()
for target in "$dir"/*_fuzz; do
    [ -x "$target" ] && targets+=("$target")
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no *_fuzz target in $dir"; exit 1; }
seconds=$((total * jobs / ${#targets[@]}))
[ "$seconds" -ge 5 ] || seconds=5
for target in "${targets[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    rm -f "$dir/$(basename "$target").status"
    run_one "$target" &
done
wait

status=0
for target in "${targets[@]}"; do
    name=$(basename "$target")
    if [ "$(cat "$dir/$name.status" 2>/dev/null || echo 1)" != 0 ]; then
        echo "fuzz: $name FAILED, see $dir/$name.log"
        tail -40 "$dir/$name.log"
        status=1
    fi
done
echo "fuzz: ${#targets[@]} targets run, $jobs at a time"
exit $status
