// The simulated guide dog: world, Pioneer on a pty, omni-camera and handle, all stepped by one clock.
#pragma once
#include <memory>
#include <vector>

#include "hal/board.hpp"
#include "hal/linux/serial_termios.hpp"
#include "omni_optics.hpp"
#include "pioneer_sim.hpp"
#include "pty_robot.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_camera.hpp"
#include "sim_clock.hpp"
#include "sim_handle.hpp"
#include "world.hpp"

namespace gd::sim {

struct TruthSample {
  std::int64_t t_us = 0;
  Pose2 true_pose;
  Pose2 robot_odometry;  // what the robot's own odometry said at that time
  std::uint32_t collisions = 0;
};

// One contact of the body with an obstacle: when, where and what (the truth's object and its index in
// the scene's list of that class).
struct CollisionRecord {
  std::int64_t t_us = 0;
  Pose2 true_pose;
  ObjectInfo what;
};

// Camera spec for an image width and mount; throws std::runtime_error on values the dog cannot have.
OmniCameraSpec camera_spec_for_width(int width_px, double mount_height_m = 0.90, double slant_deg = 35.0);

// "stop@20.5,go@31:800": button, press time in s, optional hold in ms. Throws with the item on an error.
std::vector<ButtonPress> parse_presses(const std::string& spec);

// A device pulled out at from_us and put back at to_us (the serial cable: the robot hears and says nothing).
struct Unplug {
  enum class Device { camera, serial } device = Device::camera;
  std::int64_t from_us = 0, to_us = 0;
};
// "camera@30:5,serial@60:4": device, time pulled in s, time away in s. Throws with the item on an error.
std::vector<Unplug> parse_unplugs(const std::string& spec);

class SimDog final : public hal::Board {
 public:
  explicit SimDog(const hal::BoardOptions& opt);
  const char* name() const override { return "sim"; }
  hal::Clock& clock() override { return *clock_; }
  hal::Camera& camera() override { return camera_; }
  hal::SerialPort& base_serial() override { return serial_; }
  hal::Handle& handle() override { return handle_; }
  void write_report(const std::string& out_dir, std::span<const hal::TrackPoint> track) override;
  std::int64_t simulation_host_us() const override { return camera_.render_host_us(); }

  // Simulator-only access, for tests and reports.
  World& world() { return world_; }
  PioneerSim& base() { return base_; }
  PtyRobot& pty() { return pty_; }
  SimCamera& sim_camera() { return camera_; }
  SimHandle& sim_handle() { return handle_; }
  const OmniOptics& optics() const { return optics_; }
  const std::vector<TruthSample>& truth() const { return truth_; }
  const std::vector<CollisionRecord>& collisions() const { return collisions_; }

 private:
  static void step_hook(void* self, std::int64_t now_us);
  void step(std::int64_t now_us);

  Scene scene_;
  World world_;
  OmniOptics optics_;
  Renderer renderer_;
  PioneerSim base_;
  PtyRobot pty_;
  SteppedClock stepped_;
  RealtimeClock realtime_;
  hal::Clock* clock_;
  SimCamera camera_;
  SimHandle handle_;
  hal::TermiosSerialPort serial_;
  std::vector<TruthSample> truth_;
  std::vector<CollisionRecord> collisions_;  // reserved at start: no allocation in the loop
  std::uint32_t collisions_seen_ = 0;
  std::int64_t next_truth_us_ = 0;
  std::vector<Unplug> unplugs_;
};

}  // namespace gd::sim
