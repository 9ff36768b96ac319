# The guide dog's devices: read by `guidedog run` on the real dog (linux board) at start and refused whole
# when anything is wrong. Installed as /etc/guidedog/device.yaml by flash.sh; a changed copy is kept.
guidedog_device: 1
camera:
  device: /dev/video0
  width_px: 1600
  height_px: 1200
  pixel_format: auto          # auto (RGB3, else YUYV, else MJPG), RGB3, YUYV or MJPG
  fps: 10
  exposure: auto              # auto, exposure_absolute, gain or brightness
  exposure_latency_frames: 2
  buffers: 4
  mount_height_m: 0.90
  slant_deg: 35
base:
  port: /dev/ttyS0            # the Pioneer's serial port (a USB adapter is /dev/ttyUSB0)
  baud: 9600
  max_speed_m_s: 0.6
  max_turn_deg_s: 60
gpio:
  chip: gpiochip0
  buttons:                    # a line is an offset or a name; active_low for a button that pulls to ground
    go:     { offset: 17, active_low: true }
    stop:   { offset: 27, active_low: true }
    select: { offset: 22, active_low: true }
  outputs:
    buzzer:    { offset: 23 }
    vibration: { offset: 24 }
state_dir: /var/lib/guidedog
