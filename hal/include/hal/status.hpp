// Status codes that HAL calls return for hardware and link faults (programming errors assert instead).
#pragma once
#include <cstdint>

namespace gd::hal {

enum class Status : std::uint8_t {
  ok,
  timeout,      // nothing arrived in the allowed time; not yet a fault
  would_block,  // non-blocking call with nothing to do
  fault,        // device reported an error or disappeared
  bad_arg,      // value outside what the device accepts
  closed,       // device not open
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::timeout: return "timeout";
    case Status::would_block: return "would_block";
    case Status::fault: return "fault";
    case Status::bad_arg: return "bad_arg";
    case Status::closed: return "closed";
  }
  return "?";
}

}  // namespace gd::hal
