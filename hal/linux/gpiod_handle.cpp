// libgpiod 1.6 handle: a line is found by offset or name on the configured chip (name, path or label).
#include "gpiod_handle.hpp"

#include <gpiod.h>
#include <poll.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gd::hal {
namespace {
const char* button_name(int i) { return i == 0 ? "go" : i == 1 ? "stop" : "select"; }
const char* output_name(int i) { return i == 0 ? "buzzer" : "vibration"; }
std::string line_text(const GpioLine& l) { return l.offset >= 0 ? "offset " + std::to_string(l.offset) : "name \"" + l.name + "\""; }
}  // namespace

gpiod_line* GpiodHandle::find(const GpioLine& l, const char* what) {
  gpiod_line* line = l.offset >= 0 ? gpiod_chip_get_line(chip_, static_cast<unsigned>(l.offset)) : gpiod_chip_find_line(chip_, l.name.c_str());
  if (!line) throw std::runtime_error("gpio: " + std::string(what) + ": no line with " + line_text(l) + " on " + chip_name_);
  return line;
}

gpiod_line* GpiodHandle::request(const GpioLine& l, const char* what, int request_type, const char* consumer) {
  gpiod_line* line = find(l, what);
  gpiod_line_request_config rc{};
  rc.consumer = consumer;
  rc.request_type = request_type;
  rc.flags = l.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  if (gpiod_line_request(line, &rc, 0) < 0)
    throw std::runtime_error("gpio: " + std::string(what) + " (" + line_text(l) + "): cannot request it " +
                             (request_type == GPIOD_LINE_REQUEST_DIRECTION_OUTPUT ? "as an output" : "for edge events") + " (" + std::strerror(errno) + ")");
  return line;
}

GpiodHandle::GpiodHandle(const DeviceConfig::Gpio& cfg, const char* consumer) {
  out_state_.fill(-1);
  chip_ = gpiod_chip_open_lookup(cfg.chip.c_str());
  if (!chip_) throw std::runtime_error("gpio: cannot open chip \"" + cfg.chip + "\" (" + std::strerror(errno) + ")");
  chip_name_ = gpiod_chip_name(chip_);
  try {
    for (int i = 0; i < kButtonCount; ++i) {
      gpiod_line* line = request(cfg.buttons[static_cast<std::size_t>(i)], button_name(i), GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES, consumer);
      buttons_[static_cast<std::size_t>(i)] = line;
      level_[static_cast<std::size_t>(i)] = gpiod_line_get_value(line) == 1;  // logical: active_low already applied
    }
    for (int i = 0; i < kOutputCount; ++i) {
      outputs_[static_cast<std::size_t>(i)] = request(cfg.outputs[static_cast<std::size_t>(i)], output_name(i), GPIOD_LINE_REQUEST_DIRECTION_OUTPUT, consumer);
      out_state_[static_cast<std::size_t>(i)] = 0;
    }
  } catch (...) {
    gpiod_chip_close(chip_);  // releases every line requested so far
    chip_ = nullptr;
    throw;
  }
}

GpiodHandle::~GpiodHandle() {
  if (!chip_) return;
  for (auto* o : outputs_)
    if (o) (void)gpiod_line_set_value(o, 0);  // a buzzer left on would keep sounding after we exit
  gpiod_chip_close(chip_);
}

bool GpiodHandle::button_level(Button b) {
  const auto i = static_cast<std::size_t>(b);
  gpiod_line* line = buttons_[i];
  const int fd = gpiod_line_event_get_fd(line);
  // With both edges requested, the kernel (v1 uAPI) reads the logical level at the edge: rising means
  // the button went down (active_low applied).
  for (int n = 0; n < 64; ++n) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) break;
    gpiod_line_event ev{};
    if (gpiod_line_event_read_fd(fd, &ev) < 0) {
      ++counters_.read_faults;
      break;
    }
    ++counters_.edges;
    level_[i] = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
  }
  return level_[i];
}

Status GpiodHandle::set_output(Output o, bool on) {
  const auto i = static_cast<std::size_t>(o);
  if (out_state_[i] == (on ? 1 : 0)) return Status::ok;  // the loop calls this every tick: only changes reach the chip
  if (gpiod_line_set_value(outputs_[i], on ? 1 : 0) < 0) {
    ++counters_.write_faults;
    out_state_[i] = -1;
    return Status::fault;
  }
  out_state_[i] = on ? 1 : 0;
  return Status::ok;
}

int GpiodHandle::offset_of(Button b) const { return static_cast<int>(gpiod_line_offset(buttons_[static_cast<std::size_t>(b)])); }
int GpiodHandle::offset_of(Output o) const { return static_cast<int>(gpiod_line_offset(outputs_[static_cast<std::size_t>(o)])); }

}  // namespace gd::hal
