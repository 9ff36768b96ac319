#!/bin/sh
# PID 1 of the real-driver VM: mounts, loads vivid and gpio-sim, makes the handle's GPIO chip, runs the
# test from the 9p share (/host/guest_test.sh), reports GD_RESULT=<rc> on the console and powers off.
# gd.break=camera|gpio on the kernel command line leaves that driver out (to show the test notices).
export PATH=/bin:/sbin
mount -t proc proc /proc; mount -t sysfs sysfs /sys; mount -t devtmpfs devtmpfs /dev; mount -t tmpfs tmpfs /tmp
BREAK=$(sed -n 's/.*gd\.break=\([a-z]*\).*/\1/p' /proc/cmdline)
# gd.root=/dev/vda: stage 1 of the systemd image (vm_systemd.sh): mount it and hand over to its systemd.
ROOT=$(sed -n 's/.*gd\.root=\([^ ]*\).*/\1/p' /proc/cmdline)
if [ -n "$ROOT" ]; then
  modprobe virtio_pci; modprobe virtio_blk; modprobe crc32c_generic; modprobe ext4
  mkdir -p /newroot
  mount -t ext4 -o rw "$ROOT" /newroot || { echo "GD: cannot mount $ROOT"; poweroff -f; }
  umount /tmp; mount --move /dev /newroot/dev; umount /sys /proc
  exec switch_root /newroot /sbin/init
fi
modprobe configfs && mount -t configfs configfs /sys/kernel/config
modprobe virtio_pci; modprobe 9pnet_virtio; modprobe 9p
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 host /host || echo "GD: no 9p share"
[ "$BREAK" = camera ] || modprobe vivid n_devs=1 || echo "GD: vivid failed"
if [ "$BREAK" != gpio ] && modprobe gpio-sim; then
  # The handle: go, stop, select (buttons), buzzer, vibration, named lines on a chip labelled guidedog-handle.
  G=/sys/kernel/config/gpio-sim/handle
  mkdir $G $G/bank0
  echo 8 > $G/bank0/num_lines; echo guidedog-handle > $G/bank0/label
  i=0
  for n in go stop select buzzer vibration; do mkdir $G/bank0/line$i; echo $n > $G/bank0/line$i/name; i=$((i + 1)); done
  echo 1 > $G/live
  export GPIOSIM_DIR=/sys/devices/platform/$(cat $G/dev_name)/$(cat $G/bank0/chip_name)
fi
echo "GD: drivers ready at uptime $(cut -d' ' -f1 /proc/uptime) s (break: ${BREAK:-none})"
/bin/sh /host/guest_test.sh; rc=$?
echo "GD_RESULT=$rc"
sync; umount /host 2>/dev/null
printf "\\$(printf %o $((rc & 127)))" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null  # isa-debug-exit
poweroff -f
