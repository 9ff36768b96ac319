#!/usr/bin/env bash
# Cross-builds guidedog for the real dog (aarch64, linux board) and installs it on the dog over ssh.
# Usage: ./flash.sh user@dog-host
set -euo pipefail
cd "$(dirname "$0")"
host=${1:-}
if [ -z "$host" ]; then
  echo "usage: ./flash.sh user@dog-host" >&2
  exit 2
fi
# The linux board (V4L2 camera, termios Pioneer, libgpiod handle) and the systemd unit are issue 6.
if [ ! -f hal/linux/linux_board_factory.cpp ]; then
  echo "flash.sh: the real-device board (hal/linux) is not built yet (issue 6); nothing to flash" >&2
  exit 1
fi
cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DGUIDEDOG_BOARD=linux -DGUIDEDOG_TESTS=OFF -DGUIDEDOG_BENCH=OFF
cmake --build build/aarch64 -j"$(nproc)" --target guidedog
scp build/aarch64/firmware/guidedog "$host:/tmp/guidedog.new"
ssh "$host" 'sudo install -m 0755 /tmp/guidedog.new /usr/local/bin/guidedog && sudo systemctl restart guidedog'
