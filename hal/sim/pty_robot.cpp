// Pseudo-terminal transport for the simulated Pioneer (openpty; raw mode; non-blocking master).
#include "pty_robot.hpp"

#include <array>
#include <cerrno>
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

namespace gd::sim {

PtyRobot::PtyRobot(PioneerSim& robot) : robot_(robot) {}

PtyRobot::~PtyRobot() {
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_fd_ >= 0) ::close(slave_fd_);
}

hal::Status PtyRobot::open() {
  std::array<char, 128> name{};
  termios tio{};
  cfmakeraw(&tio);
  if (openpty(&master_fd_, &slave_fd_, name.data(), &tio, nullptr) != 0) return hal::Status::fault;
  // Keep our slave fd open so that the master never sees a hang-up while the host reconnects.
  fcntl(master_fd_, F_SETFL, fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  fcntl(master_fd_, F_SETFD, FD_CLOEXEC);
  fcntl(slave_fd_, F_SETFD, FD_CLOEXEC);
  slave_path_ = name.data();
  return hal::Status::ok;
}

void PtyRobot::service(std::int64_t now_us) {
  std::array<std::uint8_t, 512> buf{};
  for (;;) {
    const ssize_t n = ::read(master_fd_, buf.data(), buf.size());
    if (n <= 0) break;
    if (!unplugged_) robot_.receive({buf.data(), static_cast<std::size_t>(n)}, now_us);
  }
  robot_.step_to(now_us);
  for (;;) {
    const std::size_t n = robot_.take_output(buf);
    if (n == 0) break;
    if (unplugged_) continue;
    if (corrupt_every_ > 0 && (++chunks_ % static_cast<std::uint32_t>(corrupt_every_)) == 0) buf[n / 2] ^= 0x5A;
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(master_fd_, buf.data() + done, n - done);
      if (w <= 0) break;  // host not reading and the pty queue is full: bytes are lost, as on a UART
      done += static_cast<std::size_t>(w);
    }
  }
}

}  // namespace gd::sim
