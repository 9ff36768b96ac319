// The service manager's notification socket (systemd's sd_notify protocol, without libsystemd): READY=1
// once the firmware runs, WATCHDOG=1 from the loop (a hung loop stops the pings and systemd restarts the
// dog), STOPPING=1 on the way out, STATUS= lines. Does nothing when NOTIFY_SOCKET is not set.
#pragma once
#include <sys/socket.h>
#include <sys/un.h>

namespace gd::hal {

class ServiceNotifier {
 public:
  ServiceNotifier();  // reads NOTIFY_SOCKET once (start-up); the sends allocate nothing
  ~ServiceNotifier();
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  bool enabled() const { return fd_ >= 0; }
  // False when the send failed (counted); the firmware goes on: the service manager is not the dog.
  bool notify(const char* message);
  bool ready() { return notify("READY=1"); }
  bool watchdog() { return notify("WATCHDOG=1"); }
  bool stopping() { return notify("STOPPING=1"); }
  long failures() const { return failures_; }

 private:
  int fd_ = -1;
  sockaddr_un addr_{};
  socklen_t addr_len_ = 0;
  long failures_ = 0;
};

}  // namespace gd::hal
