#!/usr/bin/env bash
# Regenerates the README's pictures in docs/images/ with a built floorscan: the demo's plan.png and
# plan-over-scan.png (made as `make demo` makes them) and the plans of the real scans of
# ../shared/data the README shows (skipped, with a message, when the data is not there).
#   scripts/readme-pictures.sh [path/to/floorscan]    default build/release/bin/floorscan
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build/release/bin/floorscan}
out=${OUT:-$root/out/readme}
images=$root/docs/images
shared=$root/../shared/data
mkdir -p "$out" "$images"
"$root/scripts/demo.sh" "$bin" "$out/demo" >/dev/null
cp "$out/demo/plan/plan.png" "$images/demo-plan.png"
cp "$out/demo/plan/plan-over-scan.png" "$images/demo-plan-over-scan.png"
for entry in pcl-room-scans/room_scan1.pcd:pcl-room-scan1 pcl-room-scans/room_scan2.pcd:pcl-room-scan2 \
             3dtk-corridor-scans/scan000.3d:3dtk-corridor-scan000 \
             hololens2-apartment/world_mesh_zup.ply:hololens2-apartment \
             kaarta-two-storey-laz/indoor.laz:kaarta-two-storey; do
    scan=${entry%%:*}
    name=${entry#*:}
    if [ ! -f "$shared/$scan" ]; then
        echo "readme pictures: $shared/$scan not found; $name-plan.png left as it is" >&2
        continue
    fi
    "$bin" --quiet plan "$shared/$scan" -o "$out/$name" >/dev/null
    cp "$out/$name/plan.png" "$images/$name-plan.png"
done
echo "readme pictures: written to $images"
