#!/usr/bin/env bash
# Builds and runs every test: the sanitizer build (ASan + UBSan, asserts on) and the Release build,
# warnings as errors in both. Usage: toolchain/test.sh   (from any directory)
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/install_deps.sh
jobs=$(nproc)

echo "== sanitizer build (ASan + UBSan) =="
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DGUIDEDOG_SANITIZE=ON -DGUIDEDOG_WERROR=ON -DGUIDEDOG_BENCH=OFF >/dev/null
cmake --build build/asan -j"$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest -j"$jobs" --output-on-failure --timeout 600)

echo "== release build =="
# The real-driver VM (kernel, vivid, gpio-sim built from linux-source): the vm tests skip, saying why, if
# this machine cannot prepare it.
./tests/vm/vm_prepare.sh --systemd || echo "test.sh: the VM could not be prepared: the vm tests will skip"

cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DGUIDEDOG_WERROR=ON >/dev/null
cmake --build build/release -j"$jobs"
(cd build/release && ctest -j"$jobs" --output-on-failure --timeout 600)

echo "== aarch64 cross build, unit tests under qemu-user =="
./toolchain/cross_test.sh
