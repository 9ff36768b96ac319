#!/bin/sh
# Runs inside the VM: the linux board's guidedog against the real vivid (V4L2), gpio-sim (GPIO chardev)
# and the guest's 8250 UART, which QEMU joins to the simulated Pioneer on the host. Prints one
# "GD_PART <name> ok|FAIL" per part; the exit code is the number of parts that failed.
GD="/host/lib/ld-linux-x86-64.so.2 --library-path /host/lib /host/guidedog"
OUT=/host/out
mkdir -p $OUT
up() { cut -d' ' -f1 /proc/uptime; }
fails=0
part() {  # part NAME RC
  if [ "$2" -eq 0 ]; then echo "GD_PART $1 ok"; else echo "GD_PART $1 FAIL"; fails=$((fails + 1)); fi
}
has() { grep -q "$2" "$1" || { echo "  missing in $1: $2"; return 1; }; }

# --- camera: V4L2 capture and the exposure fallback at two sizes -------------------------------------------
t0=$(up); rc=0
if [ -e /dev/video0 ]; then
  $GD camera-check --device /dev/video0 --width 640 --height 480 --format YUYV --fps 25 --exposure brightness \
      --frames 10 --out $OUT/camera_640x480_yuyv.png > $OUT/camera_640.log 2>&1 || rc=1
  # 1600x1200 is not a webcam size of vivid: its HDMI input (3) with the DMT 1600x1200 timing gives it.
  idx=$(v4l2-ctl -d /dev/video0 -i 3 --list-dv-timings 2>/dev/null |
        awk '/Index:/{i=$2} /Active width:/{w=$3} /Active height:/{if (w==1600 && $3==1200) {print i; exit}}')
  v4l2-ctl -d /dev/video0 -i 3 --set-dv-bt-timings index=${idx:-67} > /dev/null 2>&1 || rc=1
  $GD camera-check --device /dev/video0 --input 3 --width 1600 --height 1200 --format RGB3 --exposure brightness \
      --frames 5 --out $OUT/camera_1600x1200_rgb.png > $OUT/camera_1600.log 2>&1 || rc=1
  has $OUT/camera_1600.log "streaming 1600x1200 RGB3" || rc=1
  has $OUT/camera_640.log "intensity rises with exposure" || rc=1
  v4l2-ctl -d /dev/video0 -i 0 > /dev/null 2>&1
  # The camera pulled in the middle of a capture (the driver unbound, as a USB camera unplugged), then back.
  $GD camera-check --device /dev/video0 --width 640 --height 480 --format YUYV --fps 25 --exposure brightness \
      --frames 100 --no-sweep --survive 20 --out "" > $OUT/camera_pull.log 2>&1 &
  pid=$!
  k=0; while ! grep -q "streaming" $OUT/camera_pull.log 2>/dev/null && [ $k -lt 300 ]; do usleep 100000; k=$((k + 1)); done
  sleep 1
  echo vivid.0 > /sys/bus/platform/drivers/vivid/unbind
  sleep 2
  echo vivid.0 > /sys/bus/platform/drivers/vivid/bind
  wait $pid || rc=1
  grep -v "format \|control " $OUT/camera_pull.log | sed 's/^/  camera-pull| /'
  has $OUT/camera_pull.log "camera lost" || rc=1
  has $OUT/camera_pull.log "camera back after" || rc=1
else
  echo "  no /dev/video0"; rc=1
fi
cat $OUT/camera_640.log $OUT/camera_1600.log 2>/dev/null | grep -v "format \|control " | sed 's/^/  camera| /'
echo "GD_TIME camera $(awk "BEGIN{print $(up) - $t0}") s"
part camera $rc

# --- handle: button edges through gpio-sim's pull, a bouncing contact, patterns on the output lines ---------
t0=$(up); rc=0
cat > /tmp/device.yaml <<'YAML'
guidedog_device: 1
camera: {device: /dev/video0, width_px: 640, height_px: 480}
base: {port: /dev/ttyS1}
gpio:
  chip: guidedog-handle
  buttons: {go: {name: go}, stop: {name: stop}, select: {name: select}}
  outputs: {buzzer: {name: buzzer}, vibration: {name: vibration}}
state_dir: /tmp/state
YAML
if [ -n "$GPIOSIM_DIR" ]; then
  $GD buttons-check --config /tmp/device.yaml --seconds 6 > $OUT/buttons.log 2>&1 &
  pid=$!
  pull() { echo pull-$2 > $GPIOSIM_DIR/sim_gpio$1/pull; }
  waitfor() { k=0; while ! grep -q "$1" $OUT/buttons.log 2>/dev/null && [ $k -lt 600 ]; do usleep 100000; k=$((k + 1)); done; }
  waitfor "press the buttons"   # loading the firmware from the 9p share takes seconds under TCG
  sleep 0.3
  pull 0 up; sleep 0.3; pull 0 down                      # go: a short press
  sleep 0.4
  for k in 1 2 3 4; do pull 1 up; usleep 3000; pull 1 down; usleep 3000; done
  pull 1 up; sleep 0.3; pull 1 down                      # stop: a bouncing contact, then held
  sleep 0.4
  pull 2 up; sleep 2.4; pull 2 down                      # select held past the long press
  # The patterns follow the 6 s of edges: sample the buzzer and vibration lines as the chip sees them.
  waitfor "pattern acknowledged"
  bz=0; vb=0; lb=0; lv=0; n=0
  while [ $n -lt 400 ] && kill -0 $pid 2>/dev/null; do
    b=$(cat $GPIOSIM_DIR/sim_gpio3/value); v=$(cat $GPIOSIM_DIR/sim_gpio4/value)
    [ "$b" != "$lb" ] && bz=$((bz + 1)); [ "$v" != "$lv" ] && vb=$((vb + 1)); lb=$b; lv=$v
    n=$((n + 1)); usleep 20000
  done
  wait $pid || rc=1
  cat $OUT/buttons.log | sed 's/^/  buttons| /'
  echo "  buzzer line changed $bz times, vibration line $vb times while the patterns played"
  has $OUT/buttons.log "go press" || rc=1
  has $OUT/buttons.log "stop down" || rc=1
  has $OUT/buttons.log "select long_press" || rc=1
  [ "$(grep -c 'stop down' $OUT/buttons.log)" -eq 1 ] || { echo "  the bouncing stop made more than one press"; rc=1; }
  [ "$(grep -c 'go press' $OUT/buttons.log)" -eq 1 ] || { echo "  go: not exactly one press"; rc=1; }
  [ $bz -ge 10 ] && [ $vb -ge 10 ] || { echo "  the output lines did not play the patterns"; rc=1; }
  [ "$(cat $GPIOSIM_DIR/sim_gpio3/value)" = 0 ] || { echo "  the buzzer was left on"; rc=1; }
else
  echo "  no gpio-sim chip"; rc=1
fi
echo "GD_TIME handle $(awk "BEGIN{print $(up) - $t0}") s"
part handle $rc

# --- base: the Pioneer protocol across the guest's 8250 UART to the host's simulated base ------------------
t0=$(up); rc=0
$GD base-check --port /dev/ttyS1 --drive > $OUT/base.log 2>&1 || rc=1
sed 's/^/  base| /' $OUT/base.log
echo "GD_TIME base $(awk "BEGIN{print $(up) - $t0}") s"
part uart $rc

exit $fails
