#!/usr/bin/env bash
# Plan speed (issue #4): `floorscan plan` with all outputs against the dissertation's 3D stage
# rebuilt with PCL (pcl_dissertation_baseline.cpp), on one generated 10 M-point binary PLY.
# Both run REPS times in the same run, alternating; /usr/bin/time gives wall, CPU and peak RSS.
# Prints the markdown for BENCHMARKS.md ("## Plan speed") on stdout, progress on stderr.
#
#   bench/plan/run.sh                     binaries of build/bench (scripts/bench.sh builds them)
#   FLOORSCAN=path/to/floorscan bench/plan/run.sh    another floorscan (e.g. after a merge)
#   BASELINE=path/to/pcl_dissertation_baseline       another baseline binary
#   REPS=5 POINTS=2000000 bench/plan/run.sh          more repetitions / another size
#   OUT=dir                                          results (default build/bench/results/plan)
#   KEEP_INPUT=1                                     reuse OUT's scan if it was made the same way
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
floorscan=${FLOORSCAN:-$root/build/bench/bin/floorscan}
baseline=${BASELINE:-$root/build/bench/bench/pcl_dissertation_baseline}
reps=${REPS:-3}
points=${POINTS:-10000000}
out=${OUT:-$root/build/bench/results/plan}
wall_limit_s=5
rss_limit_mb=2048

for exe in "$floorscan" "$baseline" /usr/bin/time; do
    [ -x "$exe" ] && continue
    echo "plan bench: $exe not found (build with scripts/bench.sh)" >&2
    exit 1
done
mkdir -p "$out"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date -u '+%Y-%m-%d %H:%M UTC')

scan_dir="$out/input"
sim_cmd=("$floorscan" simulate --preset demo-apartment --seed 7 --points "$points" --format ply
         -o "$scan_dir")
stamp="${sim_cmd[*]:1}"
if [ "${KEEP_INPUT:-0}" = 1 ] && [ -f "$scan_dir/scan.ply" ] && [ -f "$out/input.stamp" ] &&
    [ "$(cat "$out/input.stamp")" = "$stamp" ]; then
    echo "plan bench: reusing $scan_dir/scan.ply" >&2
else
    echo "plan bench: ${sim_cmd[*]}" >&2
    rm -rf "$scan_dir" "$out/input.stamp"
    "${sim_cmd[@]}" >"$out/simulate.log"
    echo "$stamp" >"$out/input.stamp"
fi
scan="$scan_dir/scan.ply"
header=$(sed -n '/^end_header/q;p' "$scan")
[[ $header == *$'\nformat binary_little_endian '* ]] ||
    { echo "plan bench: $scan is not a binary PLY" >&2; exit 1; }
scan_points=$(sed -n 's/^element vertex //p' <<<"$header")
scan_mb=$(( $(stat -c %s "$scan") / 1048576 ))
# Both programs read the file warm.
cat "$scan" >/dev/null

# One timed run: name, rep, command... ; appends "name rep wall_s user_s sys_s max_rss_kb".
: >"$out/runs.txt"
timed() {
    local name=$1 rep=$2
    shift 2
    local dir="$out/$name-$rep"
    rm -rf "$dir"
    mkdir -p "$dir"
    if ! /usr/bin/time -f '%e %U %S %M' -o "$dir/time.txt" "$@" >"$dir/log.txt" 2>&1; then
        echo "plan bench: $name failed, see $dir/log.txt" >&2
        exit 1
    fi
    echo "$name $rep $(tail -1 "$dir/time.txt")" >>"$out/runs.txt"
    echo "plan bench: $name run $rep: $(tail -1 "$dir/time.txt") (wall s, user s, sys s, KB)" >&2
}
for rep in $(seq 1 "$reps"); do
    echo "plan bench: repetition $rep of $reps" >&2
    timed floorscan "$rep" "$floorscan" --quiet plan "$scan" -o "$out/floorscan-$rep/plan"
    timed pcl "$rep" "$baseline" "$scan" "$out/pcl-$rep/slices"
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
for f in plan.json plan.png plan.svg plan.pdf plan.dxf; do
    [ -s "$out/floorscan-1/plan/$f" ] || { echo "plan bench: floorscan wrote no $f" >&2; exit 1; }
done

# The commit of the tree that holds the floorscan binary (a build directory inside a checkout).
commit=$(git -C "$(dirname "$floorscan")" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(git -C "$(dirname "$floorscan")" status --porcelain --untracked-files=no 2>/dev/null)" ]
then
    commit="$commit with uncommitted changes"
fi
summary=$(head -1 "$out/floorscan-1/log.txt")
export OUT_DIR="$out" REPS_DONE="$reps" STARTED="$started" LOAD_START="$load_start"
export LOAD_END="$load_end" COMMIT="$commit" SCAN_POINTS="$scan_points" SCAN_MB="$scan_mb"
export SUMMARY="$summary" WALL_LIMIT_S="$wall_limit_s" RSS_LIMIT_MB="$rss_limit_mb" CORES="$(nproc)"
export CPU_MODEL="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
python3 - <<'EOF' | tee "$out/table.md"
import os, re, statistics
e = os.environ
out, reps = e["OUT_DIR"], int(e["REPS_DONE"])
wall_limit, rss_limit = float(e["WALL_LIMIT_S"]), float(e["RSS_LIMIT_MB"])
runs = {}
for line in open(out + "/runs.txt"):
    name, _, wall, user, sys_, rss = line.split()
    runs.setdefault(name, []).append(
        {"wall": float(wall), "cpu": float(user) + float(sys_), "rss": int(rss) / 1024})


def med(name, key):
    return statistics.median(r[key] for r in runs[name])


def peak(name):
    return max(r["rss"] for r in runs[name])


f_wall, p_wall = med("floorscan", "wall"), med("pcl", "wall")
f_cpu, p_cpu = med("floorscan", "cpu"), med("pcl", "cpu")
print(f"Run on {e['STARTED']}, {e['CORES']} cores ({e['CPU_MODEL']}), floorscan at commit "
      f"{e['COMMIT']}, input {int(e['SCAN_POINTS']) / 1e6:.1f} M points ({e['SCAN_MB']} MB binary "
      f"PLY). Load average (1, 5, 15 min) {e['LOAD_START']} at the start, {e['LOAD_END']} at the "
      f"end. Median of {reps} runs each, alternating; peak RSS is the largest of the runs.")
print()
print("| program | wall s | CPU s (user+sys) | CPU / wall | peak RSS MB |")
print("|---|---|---|---|---|")
for name, label in (("floorscan", "`floorscan plan` (all outputs)"),
                    ("pcl", "PCL baseline (3D stage to slice images)")):
    w, c = med(name, "wall"), med(name, "cpu")
    print(f"| {label} | {w:.2f} | {c:.2f} | {c / w:.2f} | {peak(name):.0f} |")
print(f"| **PCL / floorscan** | **{p_wall / f_wall:.1f}x** | **{p_cpu / f_cpu:.1f}x** | | |")
print()

steps = {}
for rep in range(1, reps + 1):
    for line in open(f"{out}/pcl-{rep}/log.txt"):
        m = re.match(r"step (\S+)\s+wall_ms\s+(\S+)\s+cpu_ms\s+(\S+)(?:\s+points\s+(\d+))?", line)
        if m:
            steps.setdefault(m[1], []).append((float(m[2]), float(m[3]), m[4]))
print(f"floorscan's plan (run 1): {e['SUMMARY']}")
print()
print("PCL baseline per step (its own timers; median ms, points after the step in run 1):")
print()
print("| step | wall ms | CPU ms | points |")
print("|---|---|---|---|")
for name, v in steps.items():
    wall = statistics.median(x[0] for x in v)
    cpu = statistics.median(x[1] for x in v)
    points = f"{int(v[0][2]):,}" if v[0][2] else ""
    print(f"| {name} | {wall:.0f} | {cpu:.0f} | {points} |")
print()


def ok(b):
    return "yes" if b else "**no**"


print("Checks of issue #4:")
print()
print(f"- `floorscan plan` wall <= {wall_limit:g} s: {ok(f_wall <= wall_limit)} "
      f"({f_wall:.2f} s median)")
print(f"- `floorscan plan` peak RSS <= {rss_limit:g} MB: {ok(peak('floorscan') <= rss_limit)} "
      f"({peak('floorscan'):.0f} MB)")
print(f"- at least 5x faster than the PCL baseline: wall {ok(p_wall / f_wall >= 5)} "
      f"({p_wall / f_wall:.1f}x), CPU {ok(p_cpu / f_cpu >= 5)} ({p_cpu / f_cpu:.1f}x)")
EOF
