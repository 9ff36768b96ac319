// The board: every device of one guide dog, created once by the backend linked in (sim or linux).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "hal/base_link.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/handle.hpp"
#include "hal/serial_port.hpp"

namespace gd::hal {

struct BoardOptions {
  std::string scene = "default";  // sim: scene name or path
  int width_px = 1600;            // camera width; height is 3/4 of it
  double mount_height_m = 0.90;   // sim: height of Mirror A's focus above the ground (thesis H)
  double slant_deg = 35.0;        // sim: optical axis slanted up (thesis gamma)
  int exposure_latency_frames = 2;  // sim: frames until a new exposure shows
  bool realtime = false;          // sim: wall-clock time instead of the stepped clock
  std::uint64_t seed = 0;         // sim: 0 = the scene's seed
  std::string config_path;        // linux: device configuration file
  std::string presses;            // sim: the user's button presses, "stop@20.5,go@31:800" (s, optional hold ms)
  std::uint64_t variant = 0;      // sim: a seeded variation of the scene's world (0: as written)
  bool no_dynamic = false;        // sim: without pedestrians and boxes (teaching on a clear day)
  double odometry_error_scale = 1.0;  // sim: the scene's (or variant's) odometry errors times this
  double wheel_scale = 1.0;       // sim: both wheels' true diameter over the nominal (a tyre's pressure or load on the day)
  std::string unplug;             // sim: devices pulled and put back, "camera@30:5,serial@60:4" (at s, away s)
};

// One point of the firmware's own track, for reports (odometry as the firmware believes it).
struct TrackPoint {
  std::int64_t t_us = 0;
  OdometryPose odometry;
};

// What the board's configuration limits (the real dog's device file; the sim sets none: 0 is no limit).
struct DeviceLimits {
  double max_speed_m_s = 0;
  double max_turn_rad_s = 0;
};

class Board {
 public:
  virtual ~Board() = default;
  virtual const char* name() const = 0;
  virtual Clock& clock() = 0;
  virtual Camera& camera() = 0;
  virtual SerialPort& base_serial() = 0;
  virtual Handle& handle() = 0;
  // Called once at shutdown: the sim writes its ground truth and the drawing of the run; linux does nothing.
  virtual void write_report(const std::string& out_dir, std::span<const TrackPoint> track) = 0;
  // Host time spent simulating the world (rendering camera frames) so far, microseconds: the loop takes it
  // out of its task times, which are the firmware's own work. A real board spends none.
  virtual std::int64_t simulation_host_us() const { return 0; }
  // Speed limits from the board's configuration, applied to the guidance and to the base link.
  virtual DeviceLimits limits() const { return {}; }

  // Defined by the backend chosen at link time (hal/sim or hal/linux). Throws std::runtime_error with a
  // clear message when a device or file is missing or invalid.
  static std::unique_ptr<Board> create(const BoardOptions& options);
  // The state directory when the command line names none (linux: the configuration's state_dir; sim:
  // "state"). Throws like create() on a bad configuration.
  static std::string default_state_dir(const BoardOptions& options);
};

}  // namespace gd::hal
