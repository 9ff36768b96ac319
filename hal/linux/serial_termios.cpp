// termios serial port: open O_NOCTTY, raw 8N1 at the requested baud, no flow control.
#include "serial_termios.hpp"

#include <cerrno>
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace gd::hal {
namespace {
speed_t to_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return 0;
  }
}
}  // namespace

TermiosSerialPort::TermiosSerialPort(std::string device_path, int baud) : path_(std::move(device_path)), baud_(baud) {}
TermiosSerialPort::~TermiosSerialPort() { close(); }

Status TermiosSerialPort::open() {
  if (fd_ >= 0) return Status::ok;
  const speed_t sp = to_speed(baud_);
  if (sp == 0) return Status::bad_arg;
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) { last_errno_ = errno; return Status::fault; }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) { last_errno_ = errno; ::close(fd); return Status::fault; }
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, sp);
  cfsetospeed(&tio, sp);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) { last_errno_ = errno; ::close(fd); return Status::fault; }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  return Status::ok;
}

void TermiosSerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status TermiosSerialPort::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return Status::closed;
  std::size_t done = 0;
  int spins = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) { done += static_cast<std::size_t>(n); continue; }
    if (n < 0 && (errno == EAGAIN || errno == EINTR) && ++spins < 1000) continue;  // output queue full: short spin
    last_errno_ = errno;
    return Status::fault;
  }
  return Status::ok;
}

Status TermiosSerialPort::read(std::span<std::uint8_t> out, std::size_t& n_read) {
  n_read = 0;
  if (fd_ < 0) return Status::closed;
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n > 0) { n_read = static_cast<std::size_t>(n); return Status::ok; }
  if (n == 0) return Status::would_block;
  if (errno == EAGAIN || errno == EINTR) return Status::would_block;
  last_errno_ = errno;
  return Status::fault;  // EIO: the device went away (USB adapter unplugged, pty master closed)
}

}  // namespace gd::hal
