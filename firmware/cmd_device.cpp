// Commissioning tools for the real devices, in every build: base-check (the Pioneer on a serial port),
// camera-check (a V4L2 camera), buttons-check (the handle's GPIO lines) and check-config.
#include <linux/videodev2.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "base_check.hpp"
#include "commands.hpp"
#include "hal/linux/device_config.hpp"
#include "hal/linux/gpiod_handle.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/serial_termios.hpp"
#include "hal/linux/v4l2_camera.hpp"
#include "mission/handle_ui.hpp"

namespace gd::firmware {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// --- base-check -------------------------------------------------------------------------------------------
struct BaseCheckArgs {
  std::string port;
  int baud = 9600;
  BaseCheckOptions o;
};

int base_check(const BaseCheckArgs& a) {
  hal::TermiosSerialPort port(a.port, a.baud);
  if (port.open() != hal::Status::ok) {
    std::fprintf(stderr, "base-check: cannot open %s at %d baud: %s\n", a.port.c_str(), a.baud,
                 port.last_errno() ? std::strerror(port.last_errno()) : "unsupported baud rate");
    return 1;
  }
  hal::MonotonicClock clock;
  const BaseCheckResult r = run_base_check(port, clock, a.o, stdout);
  return r.ok() ? 0 : 1;
}

// --- camera-check -----------------------------------------------------------------------------------------
struct CameraCheckArgs {
  std::string config;
  hal::DeviceConfig::Camera cam;
  std::string exposure = "auto";
  int frames = 10;
  std::string out = "camera-check.png";
  bool sweep = true;
  double survive_s = 0;  // wait this long for a lost camera to come back
};

void list_device(int fd) {
  v4l2_capability cap{};
  if (ioctl(fd, VIDIOC_QUERYCAP, &cap) == 0)
    std::printf("  driver %s, card %s, bus %s\n", reinterpret_cast<const char*>(cap.driver), reinterpret_cast<const char*>(cap.card),
                reinterpret_cast<const char*>(cap.bus_info));
  v4l2_input in{};
  for (in.index = 0; ioctl(fd, VIDIOC_ENUMINPUT, &in) == 0; ++in.index) std::printf("  input %u: %s\n", in.index, reinterpret_cast<const char*>(in.name));
  v4l2_fmtdesc fd_desc{};
  fd_desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  int shown = 0;
  for (fd_desc.index = 0; ioctl(fd, VIDIOC_ENUM_FMT, &fd_desc) == 0; ++fd_desc.index) {
    const std::uint32_t f = fd_desc.pixelformat;
    const char cc[5] = {static_cast<char>(f & 0xFF), static_cast<char>((f >> 8) & 0xFF), static_cast<char>((f >> 16) & 0xFF),
                        static_cast<char>((f >> 24) & 0xFF), 0};
    const bool ours = f == V4L2_PIX_FMT_RGB24 || f == V4L2_PIX_FMT_YUYV || f == V4L2_PIX_FMT_MJPEG || f == V4L2_PIX_FMT_JPEG;
    if (!ours && shown >= 12) continue;  // vivid offers 80-odd: list ours and a dozen others
    ++shown;
    std::printf("  format %s (%s)%s:", cc, reinterpret_cast<const char*>(fd_desc.description), ours ? " [usable]" : "");
    v4l2_frmsizeenum fs{};
    fs.pixel_format = f;
    for (fs.index = 0; ioctl(fd, VIDIOC_ENUM_FRAMESIZES, &fs) == 0 && fs.index < 12; ++fs.index) {
      if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) std::printf(" %ux%u", fs.discrete.width, fs.discrete.height);
      else { std::printf(" %ux%u..%ux%u", fs.stepwise.min_width, fs.stepwise.min_height, fs.stepwise.max_width, fs.stepwise.max_height); break; }
    }
    std::printf("\n");
  }
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (!(q.flags & V4L2_CTRL_FLAG_DISABLED) && q.type != V4L2_CTRL_TYPE_CTRL_CLASS && V4L2_CTRL_ID2WHICH(q.id) == V4L2_CTRL_CLASS_USER)
      std::printf("  control %-24s [%d..%d] default %d\n", reinterpret_cast<const char*>(q.name), q.minimum, q.maximum, q.default_value);
    if (!(q.flags & V4L2_CTRL_FLAG_DISABLED) && V4L2_CTRL_ID2WHICH(q.id) == V4L2_CTRL_CLASS_CAMERA)
      std::printf("  control %-24s [%d..%d] default %d (camera)\n", reinterpret_cast<const char*>(q.name), q.minimum, q.maximum, q.default_value);
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
}

// Mean intensity (eq 3.7, (R+G+B)/3) over the frame, sampled every 4th pixel.
double mean_intensity(const hal::FrameView& f) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < f.height_px; y += 4) {
    const std::uint8_t* row = f.rgb + static_cast<std::ptrdiff_t>(y) * f.stride_bytes;
    for (int x = 0; x < f.width_px; x += 4, ++n) sum += (row[3 * x] + row[3 * x + 1] + row[3 * x + 2]) / 3.0;
  }
  return n ? sum / static_cast<double>(n) : 0;
}

int camera_check(CameraCheckArgs a) {
  if (!a.config.empty()) a.cam = hal::load_device_config(a.config).camera;
  else if (a.exposure != "auto") {
    const std::string yaml = "guidedog_device: 1\ncamera: {exposure: " + a.exposure + "}\nbase: {}\ngpio: {buttons: {go: {offset: 0}, stop: {offset: 1}, select: {offset: 2}}, outputs: {buzzer: {offset: 3}, vibration: {offset: 4}}}\n";
    a.cam.exposure = hal::parse_device_config(yaml, "--exposure").camera.exposure;
  }
  std::printf("camera-check: %s\n", a.cam.device.c_str());
  {
    const int fd = ::open(a.cam.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      std::fprintf(stderr, "camera-check: cannot open %s: %s\n", a.cam.device.c_str(), std::strerror(errno));
      return 1;
    }
    list_device(fd);
    ::close(fd);
  }
  hal::V4l2Camera cam(a.cam);
  if (cam.start() != hal::Status::ok) {
    std::fprintf(stderr, "camera-check: FAIL %s\n", cam.last_error().c_str());
    return 1;
  }
  const auto range = cam.exposure_range();
  std::printf("  streaming %dx%d %s, exposure through %s, range %.2f..%.2f ms\n", cam.width_px(), cam.height_px(), cam.pixel_format(),
              hal::to_string(cam.exposure_control()), range.min_ms, range.max_ms);
  std::fflush(stdout);  // a supervising script waits for this line
  hal::FrameView f;
  hal::MonotonicClock wall;
  int got = 0;
  std::int64_t first_us = 0, last_us = 0, wall_first_us = 0, wall_last_us = 0;
  double last_mean = 0;
  std::int64_t lost_at_us = -1;
  int losses = 0;
  for (int i = 0; i < a.frames * 3 + 1000 && got < a.frames; ++i) {
    const hal::Status s = cam.acquire(f, 2000);
    if (s != hal::Status::ok) {
      // A camera that goes away: with --survive, wait for it to come back (the camera reopens it once a
      // second), as the firmware does; else it is a failure.
      if (a.survive_s > 0 && s == hal::Status::fault) {
        if (lost_at_us < 0) {
          lost_at_us = wall.now_us();
          ++losses;
          std::printf("  camera lost: %s\n", cam.last_error().c_str());
          std::fflush(stdout);
        }
        if (wall.now_us() - lost_at_us < static_cast<std::int64_t>(a.survive_s * 1e6)) {
          wall.sleep_until(wall.now_us() + 100000);
          continue;
        }
      }
      std::fprintf(stderr, "camera-check: FAIL no frame (%s) %s\n", hal::to_string(s), cam.last_error().c_str());
      return 1;
    }
    if (lost_at_us >= 0) {
      std::printf("  camera back after %.1f s (reopened %u times)\n", (wall.now_us() - lost_at_us) * 1e-6, cam.counters().reopens);
      std::fflush(stdout);
      lost_at_us = -1;
    }
    if (got == 0) { first_us = f.timestamp_us; wall_first_us = wall.now_us(); }
    last_us = f.timestamp_us;
    wall_last_us = wall.now_us();
    last_mean = mean_intensity(f);
    if (++got == a.frames && !a.out.empty()) {
      cv::Mat rgb(f.height_px, f.width_px, CV_8UC3, const_cast<std::uint8_t*>(f.rgb), static_cast<std::size_t>(f.stride_bytes)), bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      if (!cv::imwrite(a.out, bgr)) std::fprintf(stderr, "camera-check: cannot write %s\n", a.out.c_str());
    }
    cam.release(f);
  }
  const double fps = got > 1 && last_us > first_us ? (got - 1) * 1e6 / static_cast<double>(last_us - first_us) : 0;
  const double wall_fps = got > 1 && wall_last_us > wall_first_us ? (got - 1) * 1e6 / static_cast<double>(wall_last_us - wall_first_us) : 0;
  std::printf("  captured %d frames, %.1f fps by the device's timestamps, %.1f fps as received, mean intensity %.1f%s%s\n", got, fps, wall_fps,
              last_mean, a.out.empty() ? "" : ", saved ", a.out.c_str());
  if (losses) std::printf("  the camera was lost %d times and came back each time\n", losses);
  if (!a.sweep) return 0;
  // Sweep: set each exposure, then watch the frames until the picture settles; the frame where it moved
  // is the camera's exposure latency (what camera.exposure_latency_frames should say).
  std::printf("  exposure sweep (ms -> intensity, frames until it showed):\n");
  std::vector<double> means;
  int worst_latency = 0;
  for (int k = 0; k < 6; ++k) {
    const float ms = range.min_ms + (range.max_ms - range.min_ms) * static_cast<float>(k) / 5.0f;
    if (cam.set_exposure(ms) != hal::Status::ok) {
      std::fprintf(stderr, "camera-check: FAIL cannot set exposure %.2f ms\n", static_cast<double>(ms));
      return 1;
    }
    std::vector<double> seq;
    for (int i = 0; i < 8; ++i) {
      if (cam.acquire(f, 2000) != hal::Status::ok) {
        std::fprintf(stderr, "camera-check: FAIL no frame during the sweep: %s\n", cam.last_error().c_str());
        return 1;
      }
      seq.push_back(mean_intensity(f));
      cam.release(f);
    }
    const double before = means.empty() ? last_mean : means.back(), after = seq.back();
    int latency = 0;
    for (std::size_t i = 0; i < seq.size(); ++i)
      if (std::abs(seq[i] - before) >= 0.5 * std::abs(after - before)) { latency = static_cast<int>(i); break; }
    if (std::abs(after - before) > 2) worst_latency = std::max(worst_latency, latency);
    means.push_back(after);
    std::printf("    %7.2f ms -> %6.1f  (%d)\n", static_cast<double>(ms), after, latency);
  }
  bool rising = true;
  for (std::size_t i = 1; i < means.size(); ++i) rising = rising && means[i] + 1.0 >= means[i - 1];
  const double span = means.back() - means.front();
  std::printf("  intensity %s with exposure (%.1f -> %.1f); measured latency up to %d frames\n", rising ? "rises" : "does NOT rise",
              means.front(), means.back(), worst_latency);
  if (!rising || span < 10) {
    std::fprintf(stderr, "camera-check: FAIL the exposure control does not change the picture enough (%.1f)\n", span);
    return 1;
  }
  std::printf("camera-check: OK\n");
  return 0;
}

// --- buttons-check ----------------------------------------------------------------------------------------
struct ButtonsCheckArgs {
  std::string config = "/etc/guidedog/device.yaml";
  double seconds = 10;
  bool patterns = true;
};

int buttons_check(const ButtonsCheckArgs& a) {
  const hal::DeviceConfig cfg = hal::load_device_config(a.config);
  hal::GpiodHandle handle(cfg.gpio, "guidedog-buttons-check");
  std::printf("buttons-check: chip %s, go %d, stop %d, select %d, buzzer %d, vibration %d\n", handle.chip_name().c_str(),
              handle.offset_of(hal::Button::go), handle.offset_of(hal::Button::stop), handle.offset_of(hal::Button::select),
              handle.offset_of(hal::Output::buzzer), handle.offset_of(hal::Output::vibration));
  std::fflush(stdout);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  hal::MonotonicClock clock;
  const std::int64_t t0 = clock.now_us();
  auto ms = [&] { return (clock.now_us() - t0) / 1000; };
  mission::ButtonDebouncer deb;
  mission::FixedVector<mission::ButtonEdge, 16> edges;
  static constexpr const char* kButton[] = {"go", "stop", "select"};
  static constexpr const char* kEvent[] = {"press", "long_press", "down"};
  std::printf("  press the buttons (%.0f s)\n", a.seconds);
  std::fflush(stdout);
  std::int64_t next = clock.now_us();
  while (!g_stop && ms() < static_cast<std::int64_t>(a.seconds * 1000)) {
    std::array<bool, hal::kButtonCount> raw{};
    for (int b = 0; b < hal::kButtonCount; ++b) raw[static_cast<std::size_t>(b)] = handle.button_level(static_cast<hal::Button>(b));
    edges.clear();
    deb.sample(ms(), raw, edges);
    for (const auto& e : edges) {
      std::printf("  %6lld ms  %s %s\n", static_cast<long long>(e.t_ms), kButton[static_cast<int>(e.button)], kEvent[static_cast<int>(e.event)]);
      std::fflush(stdout);
    }
    next += 10000;
    clock.sleep_until(next);
  }
  std::printf("  %u edge events read\n", handle.counters().edges);
  if (!a.patterns) return 0;
  for (int c = 1; c < mission::kCueCount && !g_stop; ++c) {
    const auto cue = static_cast<mission::Cue>(c);
    const mission::Pattern p = mission::pattern_of(cue, 3);
    long total = 0;
    for (const auto& s : p) total += s.ms;
    std::printf("  pattern %-18s %5ld ms\n", mission::to_string(cue), total);
    std::fflush(stdout);
    mission::CuePlayer player;
    const std::int64_t start = ms();
    player.play(cue, start, 3);
    while (!g_stop && ms() < start + total) {
      bool bz = false, vib = false;
      player.update(ms(), bz, vib);
      if (handle.set_output(hal::Output::buzzer, bz) != hal::Status::ok || handle.set_output(hal::Output::vibration, vib) != hal::Status::ok) {
        std::fprintf(stderr, "buttons-check: FAIL cannot drive the outputs\n");
        return 1;
      }
      next = clock.now_us() + 5000;
      clock.sleep_until(next);
    }
    (void)handle.set_output(hal::Output::buzzer, false);
    (void)handle.set_output(hal::Output::vibration, false);
  }
  std::printf("buttons-check: done\n");
  return 0;
}

}  // namespace

void add_device_commands(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out) {
  {
    auto a = std::make_shared<BaseCheckArgs>();
    CLI::App* sub = app.add_subcommand("base-check", "Commissioning: connect to the Pioneer, print its identity, battery and CONFIG; --drive a slow 1 m / 90 deg / 1 m");
    sub->add_option("--port", a->port, "serial device of the base (e.g. /dev/ttyS0, /dev/ttyUSB0)")->required();
    sub->add_option("--baud", a->baud, "baud rate")->capture_default_str();
    sub->add_flag("--drive", a->o.drive, "drive 1 m forward, turn 90 deg left, drive 1 m back, and check the odometry (2 %)");
    sub->add_option("--speed", a->o.speed_m_s, "drive speed, m/s")->capture_default_str()->check(CLI::Range(0.05, 0.5));
    out.emplace_back(sub, [a] { return base_check(*a); });
  }
  {
    auto a = std::make_shared<CameraCheckArgs>();
    CLI::App* sub = app.add_subcommand("camera-check", "Commissioning: list a V4L2 camera's formats, sizes and controls, capture, save a PNG, sweep the exposure");
    sub->add_option("--device", a->cam.device, "video device")->capture_default_str();
    sub->add_option("--config", a->config, "take the camera settings from this device configuration instead");
    sub->add_option("--width", a->cam.width_px, "width, px")->capture_default_str();
    sub->add_option("--height", a->cam.height_px, "height, px")->capture_default_str();
    sub->add_option("--format", a->cam.pixel_format, "auto, RGB3, YUYV or MJPG")->capture_default_str();
    sub->add_option("--input", a->cam.input, "V4L2 input to select (-1: as is)")->capture_default_str();
    sub->add_option("--fps", a->cam.fps, "frame rate asked for")->capture_default_str();
    sub->add_option("--exposure", a->exposure, "auto, exposure_absolute, gain or brightness")->capture_default_str();
    sub->add_option("--frames", a->frames, "frames to capture")->capture_default_str();
    sub->add_option("--out", a->out, "PNG of the last frame (\"\": none)")->capture_default_str();
    sub->add_flag("!--no-sweep", a->sweep, "skip the exposure sweep");
    sub->add_option("--survive", a->survive_s, "a camera that goes away mid-capture may come back within this many seconds")->check(CLI::Range(0.0, 86400.0));
    out.emplace_back(sub, [a] { return camera_check(*a); });
  }
  {
    auto a = std::make_shared<ButtonsCheckArgs>();
    CLI::App* sub = app.add_subcommand("buttons-check", "Commissioning: show the handle's button edges, then play every buzzer and vibration pattern");
    sub->add_option("--config", a->config, "device configuration")->capture_default_str();
    sub->add_option("--seconds", a->seconds, "how long to show button edges")->capture_default_str()->check(CLI::Range(0.0, 86400.0));
    sub->add_flag("!--no-patterns", a->patterns, "do not play the patterns");
    out.emplace_back(sub, [a] { return buttons_check(*a); });
  }
  {
    auto path = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand("check-config", "Validate a device configuration file and print what it sets");
    sub->add_option("file", *path, "device configuration (YAML)")->required();
    out.emplace_back(sub, [path] {
      const hal::DeviceConfig c = hal::load_device_config(*path);
      std::printf("%s: OK\n  camera %s %dx%d %s, exposure %s\n  base %s at %d baud\n  gpio %s\n  state %s\n", path->c_str(), c.camera.device.c_str(),
                  c.camera.width_px, c.camera.height_px, c.camera.pixel_format.c_str(), hal::to_string(c.camera.exposure), c.base.port.c_str(),
                  c.base.baud, c.gpio.chip.c_str(), c.state_dir.c_str());
      return 0;
    });
  }
}

}  // namespace gd::firmware
