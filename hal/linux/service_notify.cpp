// sd_notify over the datagram socket systemd names in NOTIFY_SOCKET (a path, or @name for the abstract namespace).
#include "service_notify.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace gd::hal {

ServiceNotifier::ServiceNotifier() {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (!path || !*path) return;
  const std::size_t n = std::strlen(path);
  if (n >= sizeof(addr_.sun_path)) return;
  addr_.sun_family = AF_UNIX;
  std::memcpy(addr_.sun_path, path, n);
  if (path[0] == '@') addr_.sun_path[0] = '\0';  // abstract socket
  addr_len_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + n);
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

bool ServiceNotifier::notify(const char* message) {
  if (fd_ < 0) return false;
  const ssize_t n = ::sendto(fd_, message, std::strlen(message), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr_), addr_len_);
  if (n < 0) {
    ++failures_;
    return false;
  }
  return true;
}

}  // namespace gd::hal
