#!/usr/bin/env bash
# The guide dog's own build: cross-compiles the firmware (linux board) and the unit tests for aarch64 with
# the sysroot of toolchain/aarch64_sysroot.sh, and runs them under qemu-aarch64-static.
#   toolchain/cross_test.sh          (from any directory)
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/aarch64_sysroot.sh
cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DGUIDEDOG_WERROR=ON -DGUIDEDOG_BENCH=OFF >/dev/null
units=$(sed -n 's/^gd_test(\(unit_[a-z_0-9]*\).*/\1/p' tests/unit/CMakeLists.txt)
# shellcheck disable=SC2086
cmake --build build/aarch64 -j"$(nproc)" --target guidedog $units
(cd build/aarch64 && ctest -L unit -j"$(nproc)" --output-on-failure --timeout 600)
