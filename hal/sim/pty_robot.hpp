// The simulated Pioneer on the robot's end of a pseudo-terminal: the firmware opens the other end with termios.
#pragma once
#include <cstdint>
#include <string>

#include "hal/status.hpp"
#include "pioneer_sim.hpp"

namespace gd::sim {

class PtyRobot {
 public:
  explicit PtyRobot(PioneerSim& robot);
  ~PtyRobot();
  PtyRobot(const PtyRobot&) = delete;
  PtyRobot& operator=(const PtyRobot&) = delete;

  hal::Status open();                   // openpty(); the slave is left in raw mode for the host
  const std::string& device_path() const { return slave_path_; }
  // Moves bytes host->robot, advances the robot to now_us, moves replies and SIPs robot->host.
  void service(std::int64_t now_us);
  // Fault injection for tests: stop answering (a cut cable) or answer again.
  void set_unplugged(bool unplugged) { unplugged_ = unplugged; }
  // Fault injection: corrupt one byte of every n-th outgoing packet chunk (0 = off).
  void set_corrupt_every(int n) { corrupt_every_ = n; }

 private:
  PioneerSim& robot_;
  int master_fd_ = -1, slave_fd_ = -1;
  std::string slave_path_;
  bool unplugged_ = false;
  int corrupt_every_ = 0;
  std::uint32_t chunks_ = 0;
};

}  // namespace gd::sim
