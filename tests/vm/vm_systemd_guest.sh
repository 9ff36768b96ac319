#!/bin/sh
# The verdict inside the systemd VM (a oneshot after guidedog.service): the firmware started at boot by
# its unit, running as its own user, the watchdog fed, nothing at error priority; then the stop button
# pressed through gpio-sim: the firmware's safe stop and the fault pattern on the buzzer line.
up() { cut -d' ' -f1 /proc/uptime; }
fails=0
part() { if [ "$2" -eq 0 ]; then echo "GD_PART $1 ok"; else echo "GD_PART $1 FAIL"; fails=$((fails + 1)); fi; }
echo "GD: verdict at uptime $(up) s"
sleep 10  # a few seconds of the firmware's loop
rc=0
state=$(systemctl is-active guidedog)
pid=$(systemctl show guidedog -p MainPID --value)
start=$(systemctl show guidedog -p ExecMainStartTimestampMonotonic --value)
wd=$(systemctl show guidedog -p WatchdogTimestampMonotonic --value)
restarts=$(systemctl show guidedog -p NRestarts --value)
user=$(stat -c %U /proc/$pid 2>/dev/null)
echo "  guidedog.service: $state, pid $pid, user ${user:-?}, started at $start us, watchdog at $wd us, restarts $restarts"
[ "$state" = active ] || rc=1
[ "$user" = guidedog ] || { echo "  not running as guidedog"; rc=1; }
[ -n "$wd" ] && [ "$wd" -gt "$start" ] 2>/dev/null || { echo "  the watchdog was not fed"; rc=1; }
[ "$restarts" = 0 ] || { echo "  restarted"; rc=1; }
errs=$(journalctl -b -u guidedog -p err -q --no-pager -o cat)
[ -z "$errs" ] || { echo "  errors in the journal:"; echo "$errs" | sed 's/^/    /'; rc=1; }
echo "  the firmware's journal:"
journalctl -b -u guidedog --no-pager -o cat | tail -25 | sed 's/^/    /'
part service $rc

rc=0
D=$(cat /run/gpiosim_dir 2>/dev/null)
if [ -n "$D" ] && [ "$state" = active ]; then
  echo pull-up > $D/sim_gpio1/pull; sleep 0.4; echo pull-down > $D/sim_gpio1/pull   # the stop button
  n=0; changes=0; last=0
  while [ $n -lt 150 ]; do
    v=$(cat $D/sim_gpio3/value); [ "$v" != "$last" ] && changes=$((changes + 1)); last=$v
    n=$((n + 1)); sleep 0.02
  done
  echo "  after the stop press the buzzer line changed $changes times in 3 s"
  [ $changes -ge 8 ] || { echo "  no fault pattern on the buzzer"; rc=1; }
  journalctl -b -u guidedog --no-pager -o cat | grep -q "SAFE STOP: stop button" || { echo "  no safe stop in the journal"; rc=1; }
  journalctl -b -u guidedog --no-pager -o cat | grep "SAFE STOP" | sed 's/^/    /'
else
  echo "  no gpio-sim chip or the firmware is not running"; rc=1
fi
part stop_button $rc
echo "GD_RESULT=$fails"
printf "\\$(printf %o $((fails & 127)))" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null
systemctl poweroff --force
