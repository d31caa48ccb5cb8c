#!/usr/bin/env bash
# Builds and runs the benchmarks under bench/ and prints markdown tables.
#   scripts/bench.sh              every benchmark (bench/io compares the readers with PCL,
#                                 bench/plan times `floorscan plan` against a PCL pipeline)
#   scripts/bench.sh plan         only the named groups: readers, plan, other (the bench_* rest)
#   REPS=5 scripts/bench.sh       more repetitions (the median is reported)
# PCL is needed by bench/io and bench/plan only and is installed here, never by setup-deps.sh.
# FLOORSCAN_BENCH_POINTS / FLOORSCAN_BENCH_ASCII_POINTS change the generated file sizes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/bench"
reps=${REPS:-3}
groups=" ${*:-readers plan other} "
for g in $groups; do
    case $g in readers | plan | other) ;; *) echo "bench: unknown group $g" >&2; exit 2 ;; esac
done

missing=()
for pkg in libpcl-dev libbenchmark-dev python3; do
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    [ "$status" = "install ok installed" ] || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "bench: installing ${missing[*]} (PCL is large; this takes a while once)" >&2
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
"$root/scripts/setup-deps.sh"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFLOORSCAN_BENCH=ON \
    -DFLOORSCAN_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target benchmarks >/dev/null

out="$build/results"
mkdir -p "$out"
readers="$build/bench/bench_io_readers"
if [[ $groups == *" readers "* ]]; then
echo "bench: readers ($reps repetitions each; generating the input files on the first run)" >&2
"$readers" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/readers.json" --benchmark_out_format=json >&2
: >"$out/readers_rss.jsonl"
for case in $(python3 -c 'import json,sys
seen=[]
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    n="/".join(b["run_name"].split("/")[:2])
    if n not in seen: seen.append(n)
print(" ".join(seen))' "$out/readers.json"); do
    "$readers" --rss "$case" >>"$out/readers_rss.jsonl" || true
done

python3 - "$out/readers.json" "$out/readers_rss.jsonl" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))
rss = {}
for line in open(sys.argv[2]):
    r = json.loads(line)
    rss[r["case"]] = r
rows = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    reader, fmt = b["run_name"].split("/")[:2]
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    rows.setdefault(fmt, {})[reader] = {
        "wall": b["real_time"] * scale, "cpu": b["cpu_time"] * scale,
        "points": b.get("points", 0)}
ctx = data["context"]
print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz, load average "
      f"{', '.join('%.1f' % x for x in ctx.get('load_avg', []))} during the run; median of "
      f"{ctx.get('library_build_type', '')} Google Benchmark repetitions.")
print()
print("| input | points | floorscan CPU ms | PCL CPU ms | PCL / floorscan (CPU) | floorscan wall ms "
      "| PCL wall ms | floorscan M points/s per core | peak RSS floorscan / PCL MB | xyz float MB |")
print("|---|---|---|---|---|---|---|---|---|---|")
for fmt, r in rows.items():
    f, p = r.get("floorscan"), r.get("pcl")
    if not f:
        continue
    def mb(case):
        x = rss.get(case)
        return f"{x['peak_rss_kb'] / 1024:.0f}" if x and not x["error"] else "-"
    ratio = f"{p['cpu'] / f['cpu']:.1f}x" if p else "-"
    pcl_cpu = f"{p['cpu']:.0f}" if p else "-"
    pcl_wall = f"{p['wall']:.0f}" if p else "-"
    print(f"| {fmt} | {f['points'] / 1e6:.0f} M | {f['cpu']:.0f} | {pcl_cpu} | {ratio} | "
          f"{f['wall']:.0f} | {pcl_wall} | {f['points'] / f['cpu'] / 1e3:.1f} | "
          f"{mb('floorscan/' + fmt)} / {mb('pcl/' + fmt)} | {f['points'] * 12 / 2**20:.0f} |")
    t = r.get("floorscan_thp")
    if t:
        print(f"| {fmt}, huge-page sink | {t['points'] / 1e6:.0f} M | {t['cpu']:.0f} | {pcl_cpu} | "
              f"{p['cpu'] / t['cpu']:.1f}x | {t['wall']:.0f} | {pcl_wall} | "
              f"{t['points'] / t['cpu'] / 1e3:.1f} | {mb('floorscan_thp/' + fmt)} / {mb('pcl/' + fmt)} "
              f"| {t['points'] * 12 / 2**20:.0f} |")
EOF
fi

if [[ $groups == *" plan "* ]]; then
    echo "bench: plan speed ($reps repetitions each; bench/plan/run.sh)" >&2
    echo
    echo "### Plan speed"
    echo
    REPS="$reps" FLOORSCAN="$build/bin/floorscan" OUT="$out/plan" \
        BASELINE="$build/bench/pcl_dissertation_baseline" "$root/bench/plan/run.sh"
fi

[[ $groups == *" other "* ]] || exit 0
for exe in "$build"/bench/bench_*; do
    [ -x "$exe" ] && [ "$exe" != "$readers" ] || continue
    echo
    echo "### $(basename "$exe")"
    "$exe" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true 2>&1
done
