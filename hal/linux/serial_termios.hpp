// termios serial port: 8N1 raw, non-blocking reads; works for a real UART and for a pseudo-terminal.
#pragma once
#include <string>

#include "hal/serial_port.hpp"

namespace gd::hal {

class TermiosSerialPort final : public SerialPort {
 public:
  TermiosSerialPort(std::string device_path, int baud);
  ~TermiosSerialPort() override;
  TermiosSerialPort(const TermiosSerialPort&) = delete;
  TermiosSerialPort& operator=(const TermiosSerialPort&) = delete;

  Status open() override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  Status write(std::span<const std::uint8_t> bytes) override;
  Status read(std::span<std::uint8_t> out, std::size_t& n_read) override;
  const std::string& device_path() const { return path_; }
  void set_device_path(std::string path) { close(); path_ = std::move(path); }
  int last_errno() const { return last_errno_; }

 private:
  std::string path_;
  int baud_;
  int fd_ = -1;
  int last_errno_ = 0;
};

}  // namespace gd::hal
