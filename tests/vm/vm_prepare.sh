#!/usr/bin/env bash
# Prepares the VM for the real-driver test (tests/vm/vm_run.sh): Debian's own kernel and its vivid module,
# gpio-sim built out of tree from Debian's linux-source (Debian does not build it), and a busybox initramfs
# whose /init loads the drivers, makes the handle's GPIO chip and runs the test from the 9p share.
# Idempotent; everything goes under $GUIDEDOG_VM_CACHE (default /var/cache/guidedog-vm), keyed on the kernel
# ABI that linux-image-amd64 points to now. Needs root for apt; exits non-zero with the reason otherwise.
#   vm_prepare.sh [--systemd]   --systemd: also debootstrap the Debian with systemd of vm_systemd.sh
set -euo pipefail
SYSTEMD=0
[ "${1:-}" = --systemd ] && SYSTEMD=1
HERE=$(cd "$(dirname "$0")" && pwd)
CACHE=${GUIDEDOG_VM_CACHE:-/var/cache/guidedog-vm}
APT="apt-get -o DPkg::Lock::Timeout=600 -o Acquire::Retries=3 -qq"
export DEBIAN_FRONTEND=noninteractive
log() { printf 'vm_prepare: %s\n' "$*" >&2; }

HOST_PKGS=(qemu-system-x86 busybox-static v4l-utils gpiod kmod cpio xz-utils)
[ $SYSTEMD = 1 ] && HOST_PKGS+=(debootstrap e2fsprogs)
missing=()
for p in "${HOST_PKGS[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || { log "needs root to install ${missing[*]}"; exit 1; }
  log "installing ${missing[*]}"
  $APT update
  $APT install -y --no-install-recommends "${missing[@]}" >/dev/null
fi

KV=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/.*Depends: linux-image-\(.*\)$/\1/p' | grep -v unsigned | head -1)
[ -n "$KV" ] || { log "cannot find the kernel ABI (apt-cache depends linux-image-amd64)"; exit 1; }
W="$CACHE/$KV"
mkdir -p "$W"
cd "$W"
log "kernel $KV in $W"

# 1. The kernel package, unpacked (not installed: no bootloader or initramfs hooks on the host).
if [ ! -e "$W/kpkg/boot/config-$KV" ]; then
  rm -rf kpkg ./linux-image-*.deb
  $APT download "linux-image-$KV"
  dpkg-deb -x linux-image-"$KV"_*.deb kpkg
  rm -f linux-image-"$KV"_*.deb
fi
# PVH boot of the uncompressed ELF skips the real-mode setup and the in-guest XZ (slow under TCG).
if [ ! -s vmlinux ]; then
  bz="kpkg/boot/vmlinuz-$KV"
  off=$(LC_ALL=C grep -abo $'\xfd7zXZ' "$bz" | head -1 | cut -d: -f1)
  tail -c +$((off + 1)) "$bz" | xz -dc > vmlinux.tmp 2>/dev/null || true  # trailing data makes xz complain
  head -c 4 vmlinux.tmp | grep -q ELF || { log "vmlinux extraction failed"; rm -f vmlinux.tmp; exit 1; }
  mv vmlinux.tmp vmlinux
fi

# 2. gpio-sim and irq_sim out of tree (irq_to_desc is not exported: generic_handle_irq does the same here).
if ! grep -q '^CONFIG_GPIO_SIM=m' "kpkg/boot/config-$KV" && [ ! -e oot/gpio-sim.ko ]; then
  log "building gpio-sim against linux-headers-$KV"
  [ -d "/lib/modules/$KV/build" ] || { [ "$(id -u)" -eq 0 ] || { log "needs root for linux-headers-$KV"; exit 1; }; $APT install -y --no-install-recommends "linux-headers-$KV" >/dev/null; }
  command -v make >/dev/null && command -v gcc >/dev/null || { log "needs make and gcc"; exit 1; }
  SRC=linux-source-$(echo "$KV" | cut -d. -f1-2)
  rm -rf oot ksrc ./"$SRC"_*.deb && mkdir -p oot ksrc
  $APT download "$SRC"
  dpkg-deb --fsys-tarfile "$SRC"_*.deb | tar -xO "./usr/src/$SRC.tar.xz" |
    tar -xJ -C ksrc --strip-components=1 "$SRC/drivers/gpio/gpio-sim.c" "$SRC/drivers/gpio/gpiolib.h" "$SRC/kernel/irq/irq_sim.c"
  rm -f "$SRC"_*.deb
  cp ksrc/drivers/gpio/gpio-sim.c ksrc/drivers/gpio/gpiolib.h ksrc/kernel/irq/irq_sim.c oot/
  sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' oot/irq_sim.c
  grep -q 'generic_handle_irq(irqnum)' oot/irq_sim.c || { log "irq_sim.c patch did not apply"; exit 1; }
  sed -i 's|#include <linux/irq.h>|#include <linux/module.h>\n#include <linux/irq.h>|' oot/irq_sim.c
  printf 'MODULE_LICENSE("GPL");\nMODULE_DESCRIPTION("irq_sim, out of tree for gpio-sim");\n' >> oot/irq_sim.c
  echo 'obj-m += irq_sim.o gpio-sim.o' > oot/Kbuild
  make -s -C "/lib/modules/$KV/build" M="$W/oot" modules 2>&1 | grep -v 'Skipping BTF' || true
  [ -e oot/gpio-sim.ko ] || { log "gpio-sim build failed"; exit 1; }
  strip --strip-debug oot/irq_sim.ko oot/gpio-sim.ko
  rm -rf ksrc
fi

# 3. The initramfs: busybox, the module subset, Debian's v4l2-ctl and gpio tools, and our /init. Rebuilt
# when /init changes.
MODS="vivid configfs 9p 9pnet_virtio virtio_pci virtio_blk ext4 crc32c_generic"
INIT_SUM=$( (cat "$HERE/vm_init.sh"; echo "$MODS") | sha256sum | cut -c1-16)
if [ ! -s initramfs.gz ] || [ "$(cat initramfs.sum 2>/dev/null)" != "$INIT_SUM" ]; then
  R="$W/rootfs"
  rm -rf "$R" && mkdir -p "$R"/{bin,etc,proc,sys,dev,tmp,run,host,root,usr,lib/modules/"$KV"}
  ln -s bin "$R/sbin"; ln -s ../bin "$R/usr/bin"; ln -s ../bin "$R/usr/sbin"  # the kernel calls /sbin/modprobe
  cp /bin/busybox "$R/bin/busybox"
  for a in $(/bin/busybox --list); do [ -e "$R/bin/$a" ] || ln -s busybox "$R/bin/$a"; done
  KM="$W/kpkg/lib/modules/$KV"
  [ -e "$KM/modules.dep" ] || depmod -b "$W/kpkg" "$KV"
  for m in $MODS; do
    modprobe -d "$W/kpkg" -S "$KV" --show-depends "$m" | awk '$1=="insmod"{print $2}'
  done | sort -u | while read -r ko; do install -D -m644 "$ko" "$R/lib/modules/$KV/${ko#"$KM"/}"; done
  cp "$KM"/modules.order "$KM"/modules.builtin "$KM"/modules.builtin.modinfo "$R/lib/modules/$KV/"
  if [ -e oot/gpio-sim.ko ]; then
    install -D -m644 oot/irq_sim.ko "$R/lib/modules/$KV/extra/irq_sim.ko"
    install -D -m644 oot/gpio-sim.ko "$R/lib/modules/$KV/extra/gpio-sim.ko"
  fi
  depmod -b "$R" "$KV"
  for b in /usr/bin/v4l2-ctl /usr/bin/gpiodetect /usr/bin/gpioinfo; do
    install -D -m755 "$b" "$R/bin/$(basename "$b")"
    ldd "$b" | grep -o '/[^ ]*' | while read -r lib; do [ -e "$R$lib" ] || install -D -m755 "$(readlink -f "$lib")" "$R$lib"; done
  done
  install -m755 "$HERE/vm_init.sh" "$R/init"
  (cd "$R" && find . -print0 | cpio --null -o -H newc --quiet) | gzip -1 > initramfs.gz.tmp
  mv initramfs.gz.tmp initramfs.gz
  echo "$INIT_SUM" > initramfs.sum
  rm -rf "$R"
  log "initramfs $(du -h initramfs.gz | cut -f1)"
fi
# The initramfs VM is ready now (vm_run.sh); the systemd image below is only for vm_systemd.sh.
echo "$KV" > "$CACHE/ready"
# 4. (--systemd) Debian 12 with systemd and the firmware's runtime libraries, debootstrapped once; each
# run copies it and lets flash.sh install the firmware into the copy.
if [ $SYSTEMD = 1 ] && [ ! -e sdroot/.ok ]; then
  [ "$(id -u)" -eq 0 ] || { log "debootstrap needs root"; exit 1; }
  log "debootstrap bookworm (minbase, systemd, the firmware's libraries): a few minutes"
  rm -rf sdroot
  debootstrap --variant=minbase \
    --include=systemd,systemd-sysv,udev,kmod,libgpiod2,libyaml-cpp0.7,libopencv-core406,libopencv-imgproc406,libopencv-imgcodecs406,libopencv-calib3d406 \
    bookworm sdroot http://deb.debian.org/debian > debootstrap.log 2>&1 || { log "debootstrap failed (debootstrap.log)"; exit 1; }
  rm -rf sdroot/var/cache/apt/archives/*.deb sdroot/var/lib/apt/lists/*
  # The kernel modules of the VM (vivid and what it needs, configfs, gpio-sim) inside the image.
  KM="$W/kpkg/lib/modules/$KV"
  mkdir -p "sdroot/lib/modules/$KV"
  for m in vivid configfs; do modprobe -d "$W/kpkg" -S "$KV" --show-depends "$m" | awk '$1=="insmod"{print $2}'; done | sort -u |
    while read -r ko; do install -D -m644 "$ko" "sdroot/lib/modules/$KV/${ko#"$KM"/}"; done
  cp "$KM"/modules.order "$KM"/modules.builtin "$KM"/modules.builtin.modinfo "sdroot/lib/modules/$KV/"
  [ -e oot/gpio-sim.ko ] && install -D -m644 oot/irq_sim.ko "sdroot/lib/modules/$KV/extra/irq_sim.ko" &&
    install -D -m644 oot/gpio-sim.ko "sdroot/lib/modules/$KV/extra/gpio-sim.ko"
  depmod -b sdroot "$KV"
  touch sdroot/.ok
  log "sdroot $(du -sh sdroot | cut -f1)"
fi
log "ready"
