#!/bin/sh
# Runs on the guide dog (sent by flash.sh over ssh, as root): installs the staged tree, keeps the dog's maps,
# calibration and changed configuration, restarts the service, checks that it came up (active, its watchdog
# fed, nothing at error priority in the journal) and puts the previous binary back if it did not.
#   sh remote_install.sh TARBALL        (GUIDEDOG_ROOT: install below this root instead of /, for tests)
#   exit 0: the new firmware runs; 1: it did not come up and the previous one runs again; 2: bad use
set -u
TGZ=${1:?usage: remote_install.sh TARBALL}
ROOT=${GUIDEDOG_ROOT:-}
CHECK_S=${GUIDEDOG_CHECK_S:-15}
BIN="$ROOT/usr/bin/guidedog"
say() { echo "remote: $*"; }
stage=$(mktemp -d) || exit 2
trap 'rm -rf "$stage"' EXIT
tar -xzf "$TGZ" -C "$stage" || { say "cannot unpack $TGZ"; exit 2; }
[ -x "$stage/usr/bin/guidedog" ] || { say "the tarball has no usr/bin/guidedog"; exit 2; }

if [ -x "$BIN" ]; then cp -p "$BIN" "$BIN.prev"; fi
install -D -m 0755 "$stage/usr/bin/guidedog" "$BIN.new" && mv -f "$BIN.new" "$BIN"  # atomic replace
install -D -m 0644 "$stage/lib/systemd/system/guidedog.service" "$ROOT/lib/systemd/system/guidedog.service"
mkdir -p "$ROOT/usr/share/guidedog" "$ROOT/usr/share/doc/guidedog" "$ROOT/etc/guidedog"
cp -R "$stage/usr/share/guidedog/." "$ROOT/usr/share/guidedog/"
cp -R "$stage/usr/share/doc/guidedog/." "$ROOT/usr/share/doc/guidedog/"
# The configuration is the dog's own once it exists: the new default goes beside it.
if [ -f "$ROOT/etc/guidedog/device.yaml" ]; then
  install -m 0644 "$stage/etc/guidedog/device.yaml" "$ROOT/etc/guidedog/device.yaml.default"
else
  install -m 0644 "$stage/etc/guidedog/device.yaml" "$ROOT/etc/guidedog/device.yaml"
fi
install -D -m 0644 "$stage/usr/lib/sysusers.d/guidedog.conf" "$ROOT/usr/lib/sysusers.d/guidedog.conf"
install -D -m 0644 "$stage/usr/lib/udev/rules.d/60-guidedog-gpio.rules" "$ROOT/usr/lib/udev/rules.d/60-guidedog-gpio.rules"
# /var/lib/guidedog (routes, calibration) is never touched.
# The user and the GPIO group, and the chips' group applied now (not only at the next boot).
if [ -z "$ROOT" ] && command -v systemd-sysusers >/dev/null; then systemd-sysusers guidedog.conf; fi
if [ -z "$ROOT" ] && command -v udevadm >/dev/null; then udevadm control --reload && udevadm trigger --subsystem-match=gpio; fi

healthy() {  # the unit is active, its watchdog was fed after the start, no error lines since the start
  since=$1
  i=0
  while [ $i -lt "$CHECK_S" ]; do
    sleep 1
    i=$((i + 1))
    state=$(systemctl is-active guidedog 2>/dev/null)
    if [ "$state" != active ]; then
      # A dog without a route yet: the firmware started, found nothing to repeat and exited 6 cleanly.
      if [ "$(systemctl show guidedog -p ExecMainStatus --value 2>/dev/null)" = 6 ] &&
         [ -z "$(journalctl -u guidedog -p err -q --no-pager --since "@$since" 2>/dev/null)" ]; then
        NO_ROUTE=1
        return 0
      fi
      continue
    fi
    wd=$(systemctl show guidedog -p WatchdogTimestampMonotonic --value 2>/dev/null)
    st=$(systemctl show guidedog -p ExecMainStartTimestampMonotonic --value 2>/dev/null)
    [ -n "$wd" ] && [ -n "$st" ] && [ "$wd" -gt "$st" ] 2>/dev/null || continue
    [ -z "$(journalctl -u guidedog -p err -q --no-pager --since "@$since" 2>/dev/null)" ] || return 1
    return 0
  done
  return 1
}

systemctl daemon-reload
systemctl enable guidedog 2>/dev/null  # started at boot from now on
since=$(date +%s)
systemctl restart guidedog
NO_ROUTE=0
if healthy "$since"; then
  if [ "$NO_ROUTE" = 1 ]; then
    say "guidedog started and has no route yet (exit 6): teach one (guidedog teach), then systemctl restart guidedog"
  else
    say "guidedog is up: active, watchdog fed, no errors in the journal"
  fi
  exit 0
fi
say "guidedog did not come up; journal:"
journalctl -u guidedog -q --no-pager -n 20 --since "@$since" 2>/dev/null
if [ -x "$BIN.prev" ]; then
  say "rolling back to the previous binary"
  cp -p "$BIN.prev" "$BIN.new" && mv -f "$BIN.new" "$BIN"
  since=$(date +%s)
  systemctl restart guidedog
  if healthy "$since"; then say "the previous firmware runs again"; else say "the previous firmware does not come up either"; fi
else
  say "no previous binary to roll back to"
  systemctl stop guidedog
fi
exit 1
