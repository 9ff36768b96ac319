// V4L2 capture: open → QUERYCAP → S_INPUT → S_FMT → S_PARM → REQBUFS/mmap → QBUF all → STREAMON, then
// poll + DQBUF per frame and QBUF on release. Nothing is allocated after start-up.
#include "v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <opencv2/imgproc.hpp>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace gd::hal {
namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do r = ioctl(fd, req, arg);
  while (r < 0 && errno == EINTR);
  return r;
}

void fourcc_text(std::uint32_t f, char out[5]) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((f >> (8 * i)) & 0xFF);
  out[4] = 0;
}

// The nominal exposure scale a fallback control (gain, brightness) is driven on: the exposure algorithm
// works in milliseconds and needs only a monotone response, so the control's range is mapped linearly.
constexpr float kFallbackMinMs = 0.1f, kFallbackMaxMs = 30.0f;

std::uint8_t clamp_u8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); }

}  // namespace

void yuyv_to_rgb24(const std::uint8_t* yuyv, int bytes_per_line, int width_px, int height_px, std::uint8_t* rgb) {
  // BT.601 limited range in 8.8 fixed point: R = 1.164(Y-16) + 1.596 V', G = .. - 0.391 U' - 0.813 V', B = .. + 2.018 U'.
  for (int y = 0; y < height_px; ++y) {
    const std::uint8_t* s = yuyv + static_cast<std::ptrdiff_t>(y) * bytes_per_line;
    std::uint8_t* d = rgb + static_cast<std::ptrdiff_t>(y) * width_px * 3;
    for (int x = 0; x + 1 < width_px; x += 2, s += 4, d += 6) {
      const int u = s[1] - 128, v = s[3] - 128;
      const int ru = 409 * v, gu = -100 * u - 208 * v, bu = 516 * u;
      const int y0 = 298 * (s[0] - 16) + 128, y1 = 298 * (s[2] - 16) + 128;
      d[0] = clamp_u8((y0 + ru) >> 8); d[1] = clamp_u8((y0 + gu) >> 8); d[2] = clamp_u8((y0 + bu) >> 8);
      d[3] = clamp_u8((y1 + ru) >> 8); d[4] = clamp_u8((y1 + gu) >> 8); d[5] = clamp_u8((y1 + bu) >> 8);
    }
  }
}

V4l2Camera::V4l2Camera(DeviceConfig::Camera cfg) : cfg_(std::move(cfg)) {
  cfg_.buffers = std::clamp(cfg_.buffers, 2, kMaxBuffers);
  rgb_.resize(static_cast<std::size_t>(cfg_.width_px) * static_cast<std::size_t>(cfg_.height_px) * 3);
  range_ = {kFallbackMinMs, kFallbackMaxMs, cfg_.exposure_latency_frames};
}

V4l2Camera::~V4l2Camera() { stop(); }

std::int64_t V4l2Camera::now_us() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

Status V4l2Camera::fail(const std::string& what) {
  error_ = cfg_.device + ": " + what + (errno ? std::string(" (") + std::strerror(errno) + ")" : std::string());
  close_device();
  return Status::fault;
}

Status V4l2Camera::start() {
  streaming_wanted_ = true;
  return open_and_stream();
}

Status V4l2Camera::open_and_stream() {
  close_device();
  errno = 0;
  fd_ = ::open(cfg_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("cannot open");
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) return fail("not a V4L2 device (QUERYCAP)");
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  errno = 0;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) return fail("not a capture device");
  if (!(caps & V4L2_CAP_STREAMING)) return fail("does not stream (no mmap I/O)");
  if (cfg_.input >= 0) {
    int input = cfg_.input;
    if (xioctl(fd_, VIDIOC_S_INPUT, &input) < 0) return fail("cannot select input " + std::to_string(cfg_.input));
  }

  // Which of our formats the device offers: RGB24 needs no conversion, YUYV is converted once per frame.
  bool has_rgb = false, has_yuyv = false, has_mjpeg = false;
  v4l2_fmtdesc fd{};
  fd.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (fd.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &fd) == 0; ++fd.index) {
    has_rgb = has_rgb || fd.pixelformat == V4L2_PIX_FMT_RGB24;
    has_yuyv = has_yuyv || fd.pixelformat == V4L2_PIX_FMT_YUYV;
    has_mjpeg = has_mjpeg || fd.pixelformat == V4L2_PIX_FMT_MJPEG || fd.pixelformat == V4L2_PIX_FMT_JPEG;
  }
  errno = 0;
  std::uint32_t want = 0;
  if (cfg_.pixel_format == "RGB3") want = has_rgb ? V4L2_PIX_FMT_RGB24 : 0;
  else if (cfg_.pixel_format == "YUYV") want = has_yuyv ? V4L2_PIX_FMT_YUYV : 0;
  else if (cfg_.pixel_format == "MJPG") want = has_mjpeg ? V4L2_PIX_FMT_MJPEG : 0;
  else want = has_rgb ? V4L2_PIX_FMT_RGB24 : has_yuyv ? V4L2_PIX_FMT_YUYV : has_mjpeg ? V4L2_PIX_FMT_MJPEG : 0;
  if (want == 0) return fail("offers none of RGB3, YUYV, MJPG" + std::string(cfg_.pixel_format == "auto" ? "" : " as configured (" + cfg_.pixel_format + ")"));

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(cfg_.width_px);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(cfg_.height_px);
  fmt.fmt.pix.pixelformat = want;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) return fail("S_FMT refused");
  errno = 0;
  // The calibration tables are for one size: a driver that rounds it is a fault, not something to adapt to.
  if (static_cast<int>(fmt.fmt.pix.width) != cfg_.width_px || static_cast<int>(fmt.fmt.pix.height) != cfg_.height_px)
    return fail("gives " + std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height) + ", the configuration asks for " +
                std::to_string(cfg_.width_px) + "x" + std::to_string(cfg_.height_px));
  if (fmt.fmt.pix.pixelformat != want && !(want == V4L2_PIX_FMT_MJPEG && fmt.fmt.pix.pixelformat == V4L2_PIX_FMT_JPEG))
    return fail("changed the pixel format");
  pixfmt_ = fmt.fmt.pix.pixelformat;
  fourcc_text(pixfmt_, fourcc_);
  const bool compressed = pixfmt_ == V4L2_PIX_FMT_MJPEG || pixfmt_ == V4L2_PIX_FMT_JPEG;
  const int min_bpl = compressed ? 0 : cfg_.width_px * (pixfmt_ == V4L2_PIX_FMT_RGB24 ? 3 : 2);
  bytes_per_line_ = std::max(min_bpl, static_cast<int>(fmt.fmt.pix.bytesperline));

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(cfg_.fps * 1000.0));
  (void)xioctl(fd_, VIDIOC_S_PARM, &parm);  // optional: some sensors have one rate

  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(cfg_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) return fail("REQBUFS (mmap) refused");
  if (req.count < 2) { errno = 0; return fail("gave fewer than 2 buffers"); }
  n_buffers_ = std::min(static_cast<int>(req.count), kMaxBuffers);
  for (int i = 0; i < n_buffers_; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(i);
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return fail("QUERYBUF");
    void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail("mmap");
    buf_[static_cast<std::size_t>(i)] = {p, b.length};
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return fail("QBUF");
  }
  if (setup_exposure() != Status::ok) return Status::fault;
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) return fail("STREAMON");
  error_.clear();
  return Status::ok;
}

Status V4l2Camera::setup_exposure() {
  auto query = [&](std::uint32_t id, v4l2_queryctrl& q) {
    q = {};
    q.id = id;
    return xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED);
  };
  auto set = [&](std::uint32_t id, std::int32_t v) {
    v4l2_control c{id, v};
    return xioctl(fd_, VIDIOC_S_CTRL, &c) == 0;
  };
  v4l2_queryctrl q{};
  const ExposureControl want = cfg_.exposure;
  control_ = ExposureControl::automatic;
  if ((want == ExposureControl::automatic || want == ExposureControl::exposure_absolute) && query(V4L2_CID_EXPOSURE_ABSOLUTE, q)) {
    v4l2_queryctrl qa{};
    if (query(V4L2_CID_EXPOSURE_AUTO, qa)) (void)set(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL);
    control_ = ExposureControl::exposure_absolute;
    control_id_ = V4L2_CID_EXPOSURE_ABSOLUTE;
  } else if ((want == ExposureControl::automatic || want == ExposureControl::gain) && query(V4L2_CID_GAIN, q)) {
    v4l2_queryctrl qa{};
    if (query(V4L2_CID_AUTOGAIN, qa)) (void)set(V4L2_CID_AUTOGAIN, 0);  // gain is inactive while auto
    control_ = ExposureControl::gain;
    control_id_ = V4L2_CID_GAIN;
  } else if ((want == ExposureControl::automatic || want == ExposureControl::brightness) && query(V4L2_CID_BRIGHTNESS, q)) {
    control_ = ExposureControl::brightness;
    control_id_ = V4L2_CID_BRIGHTNESS;
  } else {
    errno = 0;
    return fail(std::string("has no exposure control") + (want == ExposureControl::automatic ? " (nor gain nor brightness)" : std::string(" of the configured kind (") + to_string(want) + ")"));
  }
  ctrl_min_ = q.minimum;
  ctrl_max_ = q.maximum;
  if (control_ == ExposureControl::exposure_absolute)  // 100 us units
    range_ = {std::max(0.01f, static_cast<float>(ctrl_min_) * 0.1f), static_cast<float>(ctrl_max_) * 0.1f, cfg_.exposure_latency_frames};
  else
    range_ = {kFallbackMinMs, kFallbackMaxMs, cfg_.exposure_latency_frames};
  // Keep what was asked before a reopen; otherwise the middle of the range.
  const float ms = exposure_ms_ > 0 ? exposure_ms_ : 0.5f * (range_.min_ms + range_.max_ms);
  exposure_ms_ = 0;
  return set_exposure(ms) == Status::ok ? Status::ok : fail("cannot set " + std::string(to_string(control_)));
}

Status V4l2Camera::set_exposure(float exposure_ms) {
  if (fd_ < 0) return Status::closed;
  if (!(exposure_ms >= range_.min_ms && exposure_ms <= range_.max_ms)) return Status::bad_arg;
  std::int32_t v;
  if (control_ == ExposureControl::exposure_absolute) {
    v = static_cast<std::int32_t>(std::lround(exposure_ms * 10.0f));
  } else {
    const double f = (exposure_ms - range_.min_ms) / (range_.max_ms - range_.min_ms);
    v = ctrl_min_ + static_cast<std::int32_t>(std::lround(f * (ctrl_max_ - ctrl_min_)));
  }
  v = std::clamp(v, ctrl_min_, ctrl_max_);
  v4l2_control c{control_id_, v};
  if (xioctl(fd_, VIDIOC_S_CTRL, &c) < 0) return Status::fault;
  if (exposure_ms_ <= 0) exposure_ms_ = exposure_ms;  // the first value holds from the first frame
  pending_ms_ = exposure_ms;
  pending_from_seq_ = last_seq_ + 1 + static_cast<std::uint32_t>(cfg_.exposure_latency_frames);
  return Status::ok;
}

Status V4l2Camera::acquire(FrameView& out, int timeout_ms) {
  if (fd_ < 0) {
    if (!streaming_wanted_) return Status::closed;
    // The device vanished: try it again once a second; it comes back under the same path (udev).
    const std::int64_t t = now_us();
    if (t < next_retry_us_) return Status::fault;
    next_retry_us_ = t + 1000000;
    if (open_and_stream() != Status::ok) return Status::fault;
    ++counters_.reopens;
  }
  assert(held_ < 0 && "release() the previous frame first");
  pollfd p{fd_, POLLIN, 0};
  int r;
  do r = poll(&p, 1, timeout_ms);
  while (r < 0 && errno == EINTR);
  if (r == 0) return Status::timeout;
  if (r < 0 || (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
    ++counters_.faults;
    return fail("stopped (poll)");
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
    if (errno == EAGAIN) return Status::timeout;
    ++counters_.faults;
    return fail("stopped (DQBUF)");
  }
  const bool compressed = pixfmt_ == V4L2_PIX_FMT_MJPEG || pixfmt_ == V4L2_PIX_FMT_JPEG;
  const auto need = compressed ? 4u : static_cast<std::uint32_t>(bytes_per_line_ * cfg_.height_px);
  if ((b.flags & V4L2_BUF_FLAG_ERROR) || b.bytesused < need) {
    ++counters_.short_frames;
    (void)xioctl(fd_, VIDIOC_QBUF, &b);
    return Status::timeout;
  }
  last_seq_ = b.sequence;
  if (pending_ms_ > 0 && b.sequence >= pending_from_seq_) exposure_ms_ = pending_ms_;
  const auto* data = static_cast<const std::uint8_t*>(buf_[b.index].data);
  out.width_px = cfg_.width_px;
  out.height_px = cfg_.height_px;
  if (pixfmt_ == V4L2_PIX_FMT_RGB24) {
    out.rgb = data;
    out.stride_bytes = bytes_per_line_;
    held_ = static_cast<int>(b.index);  // lent out until release()
  } else {
    if (compressed) {
      if (!jpeg_.decode(data, b.bytesused, cfg_.width_px, cfg_.height_px, rgb_.data())) {
        ++counters_.bad_jpeg;
        (void)xioctl(fd_, VIDIOC_QBUF, &b);
        return Status::timeout;  // a damaged frame is dropped; a camera that only sends damage stalls
      }
    } else {
      // OpenCV's SIMD conversion into our buffer (no allocation: the destination has the size and type);
      // yuyv_to_rgb24 below is the scalar reference it is tested against (4x slower: bench_camera_convert).
      const cv::Mat src(cfg_.height_px, cfg_.width_px, CV_8UC2, const_cast<std::uint8_t*>(data), static_cast<std::size_t>(bytes_per_line_));
      cv::Mat dst(cfg_.height_px, cfg_.width_px, CV_8UC3, rgb_.data());
      cv::cvtColor(src, dst, cv::COLOR_YUV2RGB_YUYV);
    }
    out.rgb = rgb_.data();
    out.stride_bytes = cfg_.width_px * 3;
    (void)xioctl(fd_, VIDIOC_QBUF, &b);  // converted: the driver may refill it now
    held_ = static_cast<int>(b.index) + kMaxBuffers;  // marks "our copy lent", no device buffer
  }
  out.sequence = b.sequence;
  out.timestamp_us = static_cast<std::int64_t>(b.timestamp.tv_sec) * 1000000 + b.timestamp.tv_usec;  // CLOCK_MONOTONIC
  if (out.timestamp_us == 0 || (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC)
    out.timestamp_us = now_us();  // a driver without monotonic timestamps: the time we got it is close enough
  out.exposure_ms = exposure_ms_;
  out.buffer_index = held_;
  ++counters_.frames;
  return Status::ok;
}

void V4l2Camera::release(const FrameView& frame) {
  assert(frame.buffer_index == held_ && "release() of a frame that was not lent");
  (void)frame;
  const int idx = held_;
  held_ = -1;
  if (idx < 0 || idx >= kMaxBuffers || fd_ < 0) return;
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = static_cast<std::uint32_t>(idx);
  if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) {
    ++counters_.faults;
    (void)fail("QBUF on release");
  }
}

void V4l2Camera::stop() {
  streaming_wanted_ = false;
  close_device();
}

void V4l2Camera::close_device() {
  if (fd_ >= 0) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  for (int i = 0; i < n_buffers_; ++i) {
    auto& m = buf_[static_cast<std::size_t>(i)];
    if (m.data) munmap(m.data, m.length);
    m = {};
  }
  n_buffers_ = 0;
  held_ = -1;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace gd::hal
