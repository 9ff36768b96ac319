// Byte stream to the Pioneer base: a termios serial device (real UART or the simulator's pseudo-terminal).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/status.hpp"

namespace gd::hal {

class SerialPort {
 public:
  virtual ~SerialPort() = default;
  virtual Status open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Writes all bytes or returns a fault.
  virtual Status write(std::span<const std::uint8_t> bytes) = 0;
  // Non-blocking: copies what has arrived (up to out.size()) and sets n_read.
  virtual Status read(std::span<std::uint8_t> out, std::size_t& n_read) = 0;
};

}  // namespace gd::hal
