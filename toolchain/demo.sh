#!/usr/bin/env bash
# The main job: builds guidedog (Release) and runs the firmware on the simulated guide dog along the default
# route; writes omni-images, the map drawing and the logs to out/run/. Extra arguments go to `guidedog run`.
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/install_deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc)" --target guidedog
./build/release/firmware/guidedog run --out out/run "$@"
echo "demo: open out/run/map.png (top-down map, true and odometry paths) and out/run/omni_*.png (what the camera saw)"
