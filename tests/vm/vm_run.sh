#!/usr/bin/env bash
# The real-driver test: boots Debian's kernel in QEMU (TCG, no KVM needed) and runs the linux board's
# guidedog in it against vivid, gpio-sim and the guest's 8250 UART, which QEMU joins to the simulated
# Pioneer (`guidedog sim-base`) on a host pseudo-terminal.
#   vm_run.sh --firmware LINUX_GUIDEDOG --sim SIM_GUIDEDOG [--out DIR] [--break camera|gpio|uart]
# Exit 0: every part passed (with --break X: X failed and the other parts passed, i.e. the test notices).
# Exit 77: this machine cannot run it (no qemu, VM not prepared by vm_prepare.sh, no pseudo-terminals).
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
CACHE=${GUIDEDOG_VM_CACHE:-/var/cache/guidedog-vm}
FW="" SIM="" OUT="" BREAK="" TIMEOUT=${GUIDEDOG_VM_TIMEOUT:-420}
while [ $# -gt 0 ]; do
  case "$1" in
    --firmware) FW=$2; shift 2 ;;
    --sim) SIM=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --break) BREAK=$2; shift 2 ;;
    *) echo "vm_run: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$FW" ] && [ -x "$SIM" ] || { echo "vm_run: --firmware and --sim must be executables" >&2; exit 2; }
case "$BREAK" in ""|camera|gpio|uart) ;; *) echo "vm_run: --break camera|gpio|uart" >&2; exit 2 ;; esac
skip() { echo "vm_run: SKIP: $*"; exit 77; }
# shellcheck source=vm_common.sh
. "$HERE/vm_common.sh"
vm_cache
[ -c /dev/ptmx ] || skip "no pseudo-terminals"
OUT=${OUT:-$(mktemp -d /tmp/guidedog-vm.XXXXXX)}
rm -rf "$OUT" && mkdir -p "$OUT/share/lib"
SHARE="$OUT/share"

# The firmware and the libraries it links, by value (the guest has no Debian userland): run through the
# host's own dynamic loader with --library-path.
cp -L "$FW" "$SHARE/guidedog"
ldd "$FW" | grep -o '/[^ ]*' | sort -u | while read -r lib; do cp -L "$lib" "$SHARE/lib/$(basename "$lib")"; done
[ -e "$SHARE/lib/ld-linux-x86-64.so.2" ] || { echo "vm_run: no x86-64 loader among the libraries" >&2; exit 2; }
install -m755 "${GUIDEDOG_GUEST_TEST:-$HERE/guest_test.sh}" "$SHARE/guest_test.sh"  # override: experiments

# The simulated Pioneer on a host pty, joined to the guest's second UART (ttyS1).
start_sim_base "$SIM" "$OUT" "$TIMEOUT"
BASE_SERIAL="$PTS"
[ "$BREAK" = uart ] && BASE_SERIAL=null  # the guest's ttyS1 exists but leads nowhere

echo "vm_run: kernel $KV, base simulator on $PTS, break: ${BREAK:-none}"
boot_vm "$OUT" "$BASE_SERIAL" "${BREAK:+gd.break=$BREAK}" \
  -virtfs local,path="$SHARE",mount_tag=host,security_model=none,id=host
echo "vm_run: qemu exit $QRC after $WALL s"
grep -q "GD_RESULT=" "$OUT/serial.log" || { echo "vm_run: FAIL no result from the guest (crash or timeout)"; exit 1; }

status() { tr -d '\r' < "$OUT/serial.log" | sed -n "s/^GD_PART $1 \([a-zA-Z]*\).*/\1/p" | tail -1; }
ok=1
for p in camera handle uart; do
  s=$(status $p)
  want=ok
  { [ "$p" = "$BREAK" ] || { [ "$BREAK" = gpio ] && [ "$p" = handle ]; }; } && want=FAIL
  if [ "$s" != "$want" ]; then echo "vm_run: part $p is '${s:-missing}', expected $want"; ok=0; fi
done
# The host's ground truth of the drive base-check made across the UART: forward 1 m, left 90 deg, 1 m back
# ends at (1, -1) facing +y; the odometry errors of the default scene are inside these bounds.
if [ -z "$BREAK" ] || [ "$BREAK" != uart ]; then
  read -r tx ty th < <(sed -n 's/.*true pose x \([-0-9.]*\) m, y \([-0-9.]*\) m, heading \([-0-9.]*\) deg.*/\1 \2 \3/p' "$OUT/sim_base.log")
  if ! awk -v x="${tx:-99}" -v y="${ty:-99}" -v h="${th:-999}" 'BEGIN{exit !((x-1)^2 < 0.05^2 && (y+1)^2 < 0.05^2 && (h-90)^2 < 3^2)}'; then
    echo "vm_run: the simulated base did not end at (1, -1, 90 deg): (${tx:-?}, ${ty:-?}, ${th:-?})"; ok=0
  fi
fi
[ $ok = 1 ] && echo "vm_run: PASS${BREAK:+ (the broken $BREAK was noticed, the rest passed)}" || echo "vm_run: FAIL"
[ $ok = 1 ]
