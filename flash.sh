#!/usr/bin/env bash
# Installs the guide dog's firmware.
#   ./flash.sh sim             runs the firmware on the simulated dog (the embedded default): the main job
#   ./flash.sh --root DIR      installs into a staging root: the binary (GUIDEDOG_BIN, default the Release
#                              build), the systemd unit (enabled), its user and groups (sysusers.d), the GPIO
#                              udev rule, the default configuration, the scenes, the docs
#   TARGET=user@host ./flash.sh   the real dog over ssh: cross-builds for aarch64 (linux board), copies the
#                              binary, unit and default configuration, keeps the dog's maps, calibration and
#                              changed configuration, restarts the service, checks it came up, rolls back if not
#   GUIDEDOG_BIN=FILE          install this binary instead of building one
#   GUIDEDOG_SSH="ssh -p 2222" the ssh command (tests put a local stand-in here)
set -euo pipefail
cd "$(dirname "$0")"

install_tree() {  # $1: root, $2: the guidedog binary
  local root=$1 bin=$2
  install -D -m 0755 "$bin" "$root/usr/bin/guidedog"
  install -D -m 0644 hal/linux/systemd/guidedog.service "$root/lib/systemd/system/guidedog.service"
  install -d -m 0755 "$root/usr/share/guidedog/scenes"
  install -m 0644 hal/sim/scenes/*.yaml "$root/usr/share/guidedog/scenes/"
  install -D -m 0644 README.md "$root/usr/share/doc/guidedog/README.md"
  install -D -m 0644 hal/linux/config/device.yaml "$root/etc/guidedog/device.yaml"
  install -D -m 0644 hal/linux/systemd/guidedog.sysusers "$root/usr/lib/sysusers.d/guidedog.conf"
  install -D -m 0644 hal/linux/systemd/60-guidedog-gpio.rules "$root/usr/lib/udev/rules.d/60-guidedog-gpio.rules"
  # Enabled: the dog starts its firmware at boot (what `systemctl enable guidedog` makes).
  install -d "$root/etc/systemd/system/multi-user.target.wants"
  ln -sfn /lib/systemd/system/guidedog.service "$root/etc/systemd/system/multi-user.target.wants/guidedog.service"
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
    bin=${GUIDEDOG_BIN:-}
    if [ -z "$bin" ]; then
      # The dog's build: aarch64, the linux board linked in (never the simulated one).
      ./toolchain/aarch64_sysroot.sh
      cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
        -DGUIDEDOG_TESTS=OFF -DGUIDEDOG_BENCH=OFF >/dev/null
      cmake --build build/aarch64 -j"$(nproc)" --target guidedog
      bin=build/aarch64/firmware/guidedog
    fi
    ssh_cmd=${GUIDEDOG_SSH:-ssh}
    sudo=${GUIDEDOG_REMOTE_SUDO-sudo}
    stage=$(mktemp -d)
    trap 'rm -rf "$stage"' EXIT
    install_tree "$stage/root" "$bin"
    tar -C "$stage/root" -czf "$stage/guidedog.tgz" .
    echo "flash.sh: copying to $host"
    # A name of its own on the dog: two flashes at once (or two tests) must not overwrite each other's tree.
    remote_tgz=$($ssh_cmd "$host" "mktemp /tmp/guidedog-flash.XXXXXX") || { echo "flash.sh: cannot make a file on $host" >&2; exit 1; }
    $ssh_cmd "$host" "cat > $remote_tgz" < "$stage/guidedog.tgz"
    echo "flash.sh: installing and restarting guidedog on $host"
    if $ssh_cmd "$host" "$sudo sh -s -- $remote_tgz; rc=\$?; rm -f $remote_tgz; exit \$rc" < toolchain/remote_install.sh; then
      echo "flash.sh: $host runs the new firmware"
    else
      echo "flash.sh: the new firmware did not come up on $host (rolled back where it could)" >&2
      exit 1
    fi
    ;;
  *)
    echo "usage: ./flash.sh sim | ./flash.sh --root DIR | TARGET=user@host ./flash.sh" >&2
    exit 2
    ;;
esac
