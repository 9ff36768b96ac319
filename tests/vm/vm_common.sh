# Shared by vm_run.sh and vm_systemd.sh (sourced): the prepared cache, the simulated base on a host pty,
# and the QEMU command line both boot with. Each script defines skip() before sourcing this.

# vm_cache: sets KV and W from the prepared cache, rebuilding a cached initramfs whose /init is another
# version's (another checkout of the project may have built it).
vm_cache() {
  command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 is not installed (tests/vm/vm_prepare.sh installs it)"
  [ -s "$CACHE/ready" ] || skip "the VM is not prepared in $CACHE (run tests/vm/vm_prepare.sh as root with Debian's mirrors)"
  KV=$(cat "$CACHE/ready"); W="$CACHE/$KV"
  local sum
  sum=$( (cat "$HERE/vm_init.sh"; sed -n 's/^MODS="\(.*\)"$/\1/p' "$HERE/vm_prepare.sh") | sha256sum | cut -c1-16)
  if [ "$(cat "$W/initramfs.sum" 2>/dev/null)" != "$sum" ]; then
    echo "vm: the cached initramfs is another version's: rebuilding it (vm_prepare.sh)"
    "$HERE/vm_prepare.sh" > /dev/null 2>&1 || skip "vm_prepare.sh could not rebuild the initramfs"
  fi
  [ -s "$W/vmlinux" ] && [ -s "$W/initramfs.gz" ] || skip "incomplete VM cache in $W"
}

# start_sim_base SIM OUT SECONDS: the simulated Pioneer on a host pty; sets SIM_PID and PTS.
start_sim_base() {
  "$1" sim-base --link "$2/base.link" --seconds "$3" > "$2/sim_base.log" 2>&1 &
  SIM_PID=$!
  trap 'kill $SIM_PID 2>/dev/null' EXIT
  for _ in $(seq 50); do [ -s "$2/base.link" ] && break; sleep 0.1; done
  [ -s "$2/base.link" ] || { echo "vm: sim-base did not start:"; cat "$2/sim_base.log"; exit 1; }
  PTS=$(cat "$2/base.link")
}

# boot_vm OUT BASE_SERIAL APPEND QEMU_ARGS...: one TCG vCPU, the console on serial.log, the base on
# ttyS1; sets QRC (QEMU's exit) and WALL (seconds), stops sim-base and prints both logs.
boot_vm() {
  local out=$1 base=$2 append=$3 start
  shift 3
  start=$(date +%s.%N)
  timeout "$TIMEOUT" qemu-system-x86_64 -accel tcg,thread=multi -smp 1 -m 1536 -cpu max \
    -nodefaults -no-user-config -display none -no-reboot -monitor none \
    -serial stdio -serial "$base" -kernel "$W/vmlinux" -initrd "$W/initramfs.gz" \
    -append "console=ttyS0 panic=-1 quiet loglevel=4 rdinit=/init $append" \
    -device isa-debug-exit,iobase=0xf4,iosize=0x04 "$@" < /dev/null > "$out/serial.log" 2>&1
  QRC=$?
  WALL=$(awk "BEGIN{printf \"%.1f\", $(date +%s.%N) - $start}")
  kill -TERM $SIM_PID 2>/dev/null; wait $SIM_PID 2>/dev/null
  tr -d '\r' < "$out/serial.log" | sed 's/^/  vm| /'
  sed 's/^/  host| /' "$out/sim_base.log"
}
