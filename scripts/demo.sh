#!/usr/bin/env bash
# The main job on the bundled sample: `make demo` calls this with the built binary and an output
# folder. The sample is an apartment made by the project's own simulator (fixed seed, so always
# the same file), and the plan is scored against the simulator's exact ground truth.
set -euo pipefail
bin=$1
out=$2
sample="$out/sample"
plan="$out/plan"
mkdir -p "$out"
if [ ! -s "$sample/gt.json" ]; then
    "$bin" simulate --preset demo-apartment --seed 7 -o "$sample"
fi
"$bin" info "$sample/scan.ply"
"$bin" plan "$sample/scan.ply" -o "$plan"
"$bin" eval "$plan/plan.json" "$sample/gt.json" -o "$out/eval.json"
echo
echo "demo: floor plan in $plan/ (plan.png, plan.svg, plan.pdf, plan.dxf, plan.ifc, plan.json, options.json)"
echo "demo: the sample scan and its ground truth in $sample/, the score in $out/eval.json"
