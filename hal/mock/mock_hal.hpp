// Mocked HAL backends for component tests: a clock the test moves, a serial port, a camera and a handle
// whose faults the test injects. Fixed storage, no threads; what the firmware did is recorded.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/handle.hpp"
#include "hal/serial_port.hpp"

namespace gd::hal::mock {

class MockClock final : public Clock {
 public:
  std::int64_t now_us() const override { return now_; }
  void sleep_until(std::int64_t deadline_us) override {
    if (deadline_us > now_) now_ = deadline_us;
  }
  void advance_us(std::int64_t d) { now_ += d; }

 private:
  std::int64_t now_ = 0;
};

// A port whose far end is the test: bytes written are kept, bytes to read are queued by the test.
// Faults: open fails, writes fail, reads fail (a USB adapter pulled out).
class MockSerialPort final : public SerialPort {
 public:
  bool fail_open = false, fail_write = false, fail_read = false;
  Status open() override {
    if (fail_open) return Status::fault;
    open_ = true;
    return Status::ok;
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  Status write(std::span<const std::uint8_t> b) override {
    if (!open_) return Status::closed;
    if (fail_write) { ++write_faults; return Status::fault; }
    written.insert(written.end(), b.begin(), b.end());
    return Status::ok;
  }
  Status read(std::span<std::uint8_t> out, std::size_t& n) override {
    n = 0;
    if (!open_) return Status::closed;
    if (fail_read) return Status::fault;
    while (n < out.size() && pos_ < incoming.size()) out[n++] = incoming[pos_++];
    return Status::ok;
  }
  void queue(std::span<const std::uint8_t> b) { incoming.insert(incoming.end(), b.begin(), b.end()); }
  std::vector<std::uint8_t> written, incoming;
  long write_faults = 0;

 private:
  bool open_ = false;
  std::size_t pos_ = 0;
};

// A camera with one fixed frame: it can stop delivering (timeouts), fail (a device gone), and shows a new
// exposure `latency` frames after it was asked for.
class MockCamera final : public Camera {
 public:
  static constexpr int kW = 64, kH = 48;
  bool stalled = false, failed = false;
  int latency = 2;
  explicit MockCamera(const Clock& clock) : clock_(clock) { rgb_.fill(100); }
  Status start() override { streaming_ = !failed; return failed ? Status::fault : Status::ok; }
  void stop() override { streaming_ = false; }
  Status acquire(FrameView& out, int) override {
    if (failed) return Status::fault;
    if (!streaming_) return Status::closed;
    if (stalled) return Status::timeout;
    if (held_) return Status::would_block;  // one buffer: give the last one back first
    held_ = true;
    out = {rgb_.data(), kW, kH, kW * 3, ++seq_, clock_.now_us(), pipe_[0], 0};
    for (int i = 0; i + 1 < kPipe; ++i) pipe_[i] = pipe_[i + 1];
    return Status::ok;
  }
  void release(const FrameView&) override { held_ = false; }
  Status set_exposure(float ms) override {
    if (ms < 0.05f || ms > 100.0f) return Status::bad_arg;
    for (int i = latency; i < kPipe; ++i) pipe_[i] = ms;
    return Status::ok;
  }
  ExposureRange exposure_range() const override { return {0.05f, 100.0f, latency}; }
  int width_px() const override { return kW; }
  int height_px() const override { return kH; }

 private:
  static constexpr int kPipe = 8;
  const Clock& clock_;
  std::array<std::uint8_t, kW * kH * 3> rgb_{};
  std::array<float, kPipe> pipe_{8, 8, 8, 8, 8, 8, 8, 8};
  std::uint32_t seq_ = 0;
  bool streaming_ = false, held_ = false;
};

// A handle whose button levels the test sets; output changes recorded with the clock's time.
class MockHandle final : public Handle {
 public:
  struct Change { std::int64_t t_us; Output output; bool on; };
  explicit MockHandle(const Clock& clock) : clock_(clock) { changes.reserve(4096); }
  std::array<bool, kButtonCount> level{};
  bool button_level(Button b) override { return level[static_cast<int>(b)]; }
  Status set_output(Output o, bool on) override {
    bool& cur = out_[static_cast<int>(o)];
    if (cur != on && changes.size() < changes.capacity()) changes.push_back({clock_.now_us(), o, on});
    cur = on;
    return Status::ok;
  }
  std::vector<Change> changes;

 private:
  const Clock& clock_;
  std::array<bool, kOutputCount> out_{};
};

}  // namespace gd::hal::mock
