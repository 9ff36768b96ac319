#!/usr/bin/env bash
# The stretch of the real-driver test: a debootstrapped Debian 12 with systemd (vm_prepare.sh --systemd)
# into which `flash.sh --root` installs the linux board's firmware, its unit (enabled), user, groups and
# udev rule; the VM boots it with vivid, gpio-sim and the guest's ttyS1 on the host's simulated base, and
# the unit must start the firmware at boot under its hardening (User=guidedog, DevicePolicy=closed...):
# active, the watchdog fed, no error in the journal; then the stop button pressed through gpio-sim must
# bring the firmware to its safe stop with the fault pattern on the buzzer line.
#   vm_systemd.sh --firmware LINUX_GUIDEDOG --sim SIM_GUIDEDOG [--out DIR]
# Exit 0 pass, 1 fail, 77 cannot run here (no qemu, no prepared image).
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
CACHE=${GUIDEDOG_VM_CACHE:-/var/cache/guidedog-vm}
FW="" SIM="" OUT="" TIMEOUT=${GUIDEDOG_VM_TIMEOUT:-480}
while [ $# -gt 0 ]; do
  case "$1" in
    --firmware) FW=$2; shift 2 ;;
    --sim) SIM=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    *) echo "vm_systemd: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$FW" ] && [ -x "$SIM" ] || { echo "vm_systemd: --firmware and --sim must be executables" >&2; exit 2; }
skip() { echo "vm_systemd: SKIP: $*"; exit 77; }
command -v mkfs.ext4 >/dev/null || skip "mkfs.ext4 is not installed"
# shellcheck source=vm_common.sh
. "$HERE/vm_common.sh"
vm_cache
[ -e "$W/sdroot/.ok" ] || skip "no systemd image in $W (tests/vm/vm_prepare.sh --systemd)"
OUT=${OUT:-$(mktemp -d /tmp/guidedog-vmsd.XXXXXX)}
rm -rf "$OUT" && mkdir -p "$OUT"
R="$OUT/root"

echo "vm_systemd: copying the image and installing the firmware with flash.sh --root"
cp -a "$W/sdroot" "$R"
GUIDEDOG_BIN="$FW" "$SRC/flash.sh" --root "$R" || { echo "vm_systemd: flash.sh --root failed"; exit 1; }
# The dog's state, made by the trainer on the simulated dog: a 640x480 calibration and the short route.
S="$OUT/state"
# (Teaching may end with 5, a landmark it could not learn at this size: the route is saved all the same.)
"$SIM" sim-calibrate --state-dir "$S" --width 640 > "$OUT/state.log" 2>&1 && "$SIM" teach-plan --scene short > "$OUT/short.plan"
"$SIM" teach --scene short --width 640 --no-dynamic --plan "$OUT/short.plan" --state-dir "$S" --out "$OUT/teach" --quiet >> "$OUT/state.log" 2>&1
[ -s "$S/calibration.json" ] && [ -s "$S/routes/short.route.json" ] ||
  { echo "vm_systemd: could not make the dog's state:"; tail "$OUT/state.log"; exit 1; }
mkdir -p "$R/var/lib/guidedog"
cp -a "$S/." "$R/var/lib/guidedog/"
# This dog's devices: vivid's webcam input, the guest's second UART, the gpio-sim chip's named lines.
cat > "$R/etc/guidedog/device.yaml" <<'YAML'
guidedog_device: 1
camera: {device: /dev/video0, width_px: 640, height_px: 480, pixel_format: YUYV, input: 0, fps: 25, exposure: brightness}
base: {port: /dev/ttyS1}
gpio:
  chip: guidedog-handle
  buttons: {go: {name: go}, stop: {name: stop}, select: {name: select}}
  outputs: {buzzer: {name: buzzer}, vibration: {name: vibration}}
state_dir: /var/lib/guidedog
YAML
# The VM's own scaffolding (not the dog's): drivers, the gpio-sim chip before the firmware, the verdict.
echo "vm" > "$R/etc/hostname"
printf 'configfs\nvivid\ngpio-sim\n' > "$R/etc/modules-load.d/guidedog-vm.conf"
echo 'options vivid n_devs=1' > "$R/etc/modprobe.d/vivid.conf"
install -D -m755 "$HERE/vm_systemd_guest.sh" "$R/usr/local/bin/guidedog-vm-verdict"
U="$R/etc/systemd/system"
cat > "$U/guidedog-vm-gpio.service" <<'UNIT'
[Unit]
Description=VM: the handle's gpio-sim chip
After=systemd-modules-load.service sys-kernel-config.mount
Requires=sys-kernel-config.mount
Before=guidedog.service
[Service]
Type=oneshot
RemainAfterExit=yes
ExecStart=/bin/sh -ec 'G=/sys/kernel/config/gpio-sim/handle; mkdir -p $G/bank0; echo 8 > $G/bank0/num_lines; echo guidedog-handle > $G/bank0/label; i=0; for n in go stop select buzzer vibration; do mkdir -p $G/bank0/line$i; echo $n > $G/bank0/line$i/name; i=$((i + 1)); done; echo 1 > $G/live; echo /sys/devices/platform/$(cat $G/dev_name)/$(cat $G/bank0/chip_name) > /run/gpiosim_dir'
[Install]
WantedBy=multi-user.target
UNIT
mkdir -p "$U/guidedog.service.d"
cat > "$U/guidedog.service.d/vm.conf" <<'UNIT'
# VM: the firmware after the simulated devices exist (on the dog, udev has them before multi-user).
[Unit]
After=guidedog-vm-gpio.service dev-video0.device dev-ttyS1.device
Wants=guidedog-vm-gpio.service
UNIT
cat > "$U/guidedog-vm-verdict.service" <<'UNIT'
[Unit]
Description=VM: judge the guidedog service and power off
After=guidedog.service
[Service]
Type=oneshot
StandardOutput=tty
StandardError=tty
TTYPath=/dev/ttyS0
ExecStart=/usr/local/bin/guidedog-vm-verdict
[Install]
WantedBy=multi-user.target
UNIT
mkdir -p "$U/multi-user.target.wants"
ln -sfn ../guidedog-vm-gpio.service "$U/multi-user.target.wants/guidedog-vm-gpio.service"
ln -sfn ../guidedog-vm-verdict.service "$U/multi-user.target.wants/guidedog-vm-verdict.service"
for u in serial-getty@ttyS0.service getty@tty1.service getty-static.service e2scrub_reap.service apt-daily.timer \
         apt-daily-upgrade.timer dpkg-db-backup.timer e2scrub_all.timer fstrim.timer systemd-tmpfiles-clean.timer; do
  ln -sfn /dev/null "$U/$u"
done
mkfs.ext4 -q -F -L root -d "$R" "$OUT/root.img" 2G || { echo "vm_systemd: mkfs.ext4 failed"; exit 1; }
rm -rf "$R"

start_sim_base "$SIM" "$OUT" "$TIMEOUT"
echo "vm_systemd: booting (kernel $KV, base on $PTS)"
boot_vm "$OUT" "$PTS" "gd.root=/dev/vda systemd.show_status=0" -drive file="$OUT/root.img",format=raw,if=virtio,cache=unsafe
echo "vm_systemd: qemu exit $QRC after $WALL s"
if tr -d '\r' < "$OUT/serial.log" | grep -q "^GD_RESULT=0"; then echo "vm_systemd: PASS"; exit 0; fi
echo "vm_systemd: FAIL"
exit 1
