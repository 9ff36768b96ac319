#!/usr/bin/env bash
# Installs the guide dog's firmware.
#   ./flash.sh sim             runs the firmware on the simulated dog (the embedded default): the main job
#   ./flash.sh --root DIR      installs into a staging root: the binary (GUIDEDOG_BIN, default the Release
#                              build), the systemd unit, the scenes, the docs
#   TARGET=user@host ./flash.sh   the real dog over ssh (needs the linux board and the aarch64 build: issue 6)
set -euo pipefail
cd "$(dirname "$0")"

install_tree() {  # $1: root, $2: the guidedog binary
  local root=$1 bin=$2
  install -D -m 0755 "$bin" "$root/usr/bin/guidedog"
  install -D -m 0644 hal/linux/systemd/guidedog.service "$root/lib/systemd/system/guidedog.service"
  install -d -m 0755 "$root/usr/share/guidedog/scenes"
  install -m 0644 hal/sim/scenes/*.yaml "$root/usr/share/guidedog/scenes/"
  install -D -m 0644 README.md "$root/usr/share/doc/guidedog/README.md"
  # The dog's maps and calibration live in /var/lib/guidedog (the unit's StateDirectory): never touched here.
}

case "${1:-}" in
  sim)
    shift
    exec ./toolchain/demo.sh "$@"
    ;;
  --root)
    root=${2:?usage: ./flash.sh --root DIR}
    bin=${GUIDEDOG_BIN:-build/release/firmware/guidedog}
    if [ ! -x "$bin" ]; then
      cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
      cmake --build build/release -j"$(nproc)" --target guidedog
    fi
    install_tree "$root" "$bin"
    echo "flash.sh: installed into $root"
    ;;
  "")
    host=${TARGET:-}
    if [ -z "$host" ]; then
      echo "usage: ./flash.sh sim | ./flash.sh --root DIR | TARGET=user@host ./flash.sh" >&2
      exit 2
    fi
    # The linux board (V4L2 camera, termios Pioneer, libgpiod handle) is issue 6: refuse rather than
    # install a firmware that would drive the simulated dog on the real one.
    if [ ! -f hal/linux/linux_board_factory.cpp ]; then
      echo "flash.sh: the real-device board (hal/linux) is not built yet (issue 6); nothing to flash" >&2
      exit 1
    fi
    echo "flash.sh: deployment to $host is issue 6" >&2
    exit 1
    ;;
  *)
    echo "usage: ./flash.sh sim | ./flash.sh --root DIR | TARGET=user@host ./flash.sh" >&2
    exit 2
    ;;
esac
