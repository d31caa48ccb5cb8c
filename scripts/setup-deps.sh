#!/usr/bin/env bash
# Installs the Debian packages floorscan needs, only when one is missing (a second run is instant).
#   scripts/setup-deps.sh          build + run dependencies
#   scripts/setup-deps.sh --test   also what the tests, fuzzers and sanitizer build need
set -euo pipefail

build=(cmake g++ make pkg-config libeigen3-dev libnanoflann-dev libopencv-core-dev
       libopencv-imgproc-dev libcairo2-dev fonts-dejavu-core nlohmann-json3-dev libcli11-dev
       liblzf-dev liblz4-dev zlib1g-dev libpng-dev libfreenect-dev libpugixml-dev libassimp-dev
       libjs-three)
test=(python3 librecad libgtest-dev libbenchmark-dev clang libclang-rt-14-dev libomp-dev
      clang-format-14 clang-tidy-14 libfreenect-bin chromium)

want=("${build[@]}")
[ "${1:-}" = "--test" ] && want+=("${test[@]}")
# Node.js runs the independent readers the tests compare against (npm's web-e57, laz-perf,
# web-ifc); a machine that has node and npm from elsewhere keeps them.
if [ "${1:-}" = "--test" ] && ! { command -v node && command -v npm; } >/dev/null 2>&1; then
    want+=(nodejs npm)
fi

missing=()
for pkg in "${want[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    [ "$status" = "install ok installed" ] || missing+=("$pkg")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
