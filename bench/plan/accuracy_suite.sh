#!/usr/bin/env bash
# Runs `floorscan plan` + `floorscan eval` over the plan accuracy suite (simulated scenes with
# exact ground truth) and prints a markdown table per scene and in total.
#   bench/plan/accuracy_suite.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
build=${1:-build}
work=${2:-/tmp/floorscan-plan-suite}
bin="$build/bin/floorscan"
mkdir -p "$work"

# name | simulate arguments
scenes=(
  "room-small|--preset room-small"
  "room-medium|--preset room-medium"
  "room-large|--preset room-large"
  "room-rotated|--preset room-rotated"
  "l-shape|--preset l-shape"
  "oblique-45|--preset oblique-45"
  "cluttered-room|--preset cluttered-room"
  "apartment-2|--preset apartment-2"
  "apartment-3|--preset apartment-3"
  "apartment-4|--preset apartment-4"
  "apartment-6|--preset apartment-6"
  "corridor|--preset corridor"
  "sloped-ceiling|--preset sloped-ceiling"
  "two-storey|--preset two-storey"
  "demo-apartment|--preset demo-apartment"
  "room-medium-d435-r17|--preset room-medium --sensor realsense_d435 --rotate 17"
  "l-shape-kv2-r63|--preset l-shape --sensor kinect_v2 --rotate 63"
  "apartment-3-drift|--preset apartment-3 --drift 1"
  "room-large-phone|--preset room-large --sensor phone_lidar --rotate -35"
  "random-3-s1|--random-apartment --rooms 3 --seed 1"
  "random-4-s2-tls|--random-apartment --rooms 4 --seed 2 --sensor tls"
  "random-5-s3-drift|--random-apartment --rooms 5 --seed 3 --drift 1"
)

for entry in "${scenes[@]}"; do
  name=${entry%%|*}
  args=${entry#*|}
  dir="$work/$name"
  [ -f "$dir/scan.ply" ] || "$bin" -q simulate $args -o "$dir" >/dev/null
  start=$(date +%s.%N)
  if "$bin" -q plan "$dir/scan.ply" -o "$dir/out" >"$dir/plan.log" 2>&1; then
    end=$(date +%s.%N)
    "$bin" -q eval "$dir/out/plan.json" "$dir/gt.json" -o "$dir/eval.json" >/dev/null 2>&1 || true
    echo "$name $(echo "$end - $start" | bc)" >>"$work/times.txt"
  else
    echo "{\"failed\": true}" >"$dir/eval.json"
    echo "$name: plan failed: $(tail -1 "$dir/plan.log")" >&2
  fi
done

python3 - "$work" "${scenes[@]}" <<'PY'
import json, sys, os
work = sys.argv[1]
names = [s.split('|')[0] for s in sys.argv[2:]]
rows, tot = [], {}
def add(k, v):
    tot.setdefault(k, []).append(v)
print("| scene | rooms P/R | width err mean/max % | length err mean/max % | corner F1@10cm | doors R | windows R | spurious short walls |")
print("|---|---|---|---|---|---|---|---|")
for n in names:
    d = json.load(open(os.path.join(work, n, "eval.json")))
    if d.get("failed"):
        print(f"| {n} | failed | | | | | | |"); add("rooms_f1", 0); continue
    o = d["overall"]
    c10 = [c for c in o["corners"] if abs(c["tolerance_m"] - 0.10) < 1e-6][0]
    we, le = o["width_error"], o["length_error"]
    print(f"| {n} | {o['rooms']['precision']:.2f}/{o['rooms']['recall']:.2f} | {100*we['mean']:.2f}/{100*we['max']:.2f} | "
          f"{100*le['mean']:.2f}/{100*le['max']:.2f} | {c10['f1']:.2f} | {o['doors']['recall']:.2f} ({o['doors']['tp']}/{o['doors']['ground_truth']}) | "
          f"{o['windows']['recall']:.2f} | {o['walls']['spurious_short']} |")
    add("rooms_f1", o["rooms"]["f1"]); add("corner_f1", c10["f1"])
    for m in o.get("room_matches", []):
        pass
    if we["count"]: add("w_mean", (we["mean"], we["count"])); add("w_max", we["max"])
    if le["count"]: add("l_mean", (le["mean"], le["count"])); add("l_max", le["max"])
    add("door_tp", o["doors"]["tp"]); add("door_gt", o["doors"]["ground_truth"])
    add("spurious", o["walls"]["spurious_short"])
def wmean(k):
    v = tot.get(k, []); n = sum(c for _, c in v)
    return sum(m * c for m, c in v) / n if n else float('nan')
print()
print(f"**Total ({len(names)} scenes):** room F1 mean {sum(tot['rooms_f1'])/len(tot['rooms_f1']):.3f}; "
      f"width error mean {100*wmean('w_mean'):.2f} % (max {100*max(tot.get('w_max',[0])):.2f} %); "
      f"length error mean {100*wmean('l_mean'):.2f} % (max {100*max(tot.get('l_max',[0])):.2f} %); "
      f"corner F1@10cm mean {sum(tot.get('corner_f1',[0]))/max(1,len(tot.get('corner_f1',[]))):.3f}; "
      f"door recall {sum(tot.get('door_tp',[0]))}/{sum(tot.get('door_gt',[0]))}; spurious short walls {sum(tot.get('spurious',[0]))}")
PY
