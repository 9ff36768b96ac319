#!/usr/bin/env bash
# The main job on the simulated guide dog: the trainer calibrates the camera at the calibration site,
# teaches the default route from its teach plan (a clear day: no box, no pedestrians), then the dog
# repeats it for a blind user (odometry drift, clouds, a pedestrian crossing and a box on the path), and
# the report compares the repeat with the truth. Output in out/ (see the README). Extra arguments go to
# both `guidedog teach` and `guidedog run` (e.g. --scene stress).
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/install_deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc)" --target guidedog
G=./build/release/firmware/guidedog
scene=default
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do [[ "${args[$i]}" == "--scene" ]] && scene="${args[$((i + 1))]}"; done
rm -rf out/teach out/repeat out/state
mkdir -p out
echo "== calibration (the trainer's session at the calibration site)"
$G sim-calibrate --state-dir out/state
echo "== teaching the route '$scene' (plan: out/teach.plan)"
$G teach-plan --scene "$scene" > out/teach.plan
$G teach --no-dynamic --plan out/teach.plan --state-dir out/state --out out/teach "$@"
echo "== repeating it"
$G run --auto-go --route "$scene" --state-dir out/state --out out/repeat "$@"
echo "== what happened (against the simulator's truth)"
$G report --scene "$scene" --teach out/teach --repeat out/repeat --out out
echo "demo: out/map.png (the map), out/summary.json, out/repeat/mission.json (the firmware's log), out/state/routes/ (the taught route)"
