// Wires the simulated guide dog together and records the ground truth of a run.
#include "sim_dog.hpp"
#include "scene_variant.hpp"

#include <cstdio>
#include <stdexcept>

#include "map_report.hpp"

namespace gd::sim {

OmniCameraSpec camera_spec_for_width(int width_px, double mount_height_m, double slant_deg) {
  if (width_px < 160 || width_px > 3200 || width_px % 4 != 0) {
    throw std::runtime_error("camera width " + std::to_string(width_px) + " px must be a multiple of 4 in [160, 3200]");
  }
  if (!(mount_height_m >= 0.4 && mount_height_m <= 1.6)) {
    throw std::runtime_error("mount height " + std::to_string(mount_height_m) + " m must be in [0.4, 1.6] (above the 0.27 m body)");
  }
  if (!(slant_deg >= 0.0 && slant_deg <= 45.0)) {
    throw std::runtime_error("slant " + std::to_string(slant_deg) + " deg must be in [0, 45]: beyond 46 deg Mirror A sees no ground");
  }
  OmniCameraSpec s;
  s.width_px = width_px;
  s.height_px = width_px * 3 / 4;
  s.height_m = mount_height_m;
  s.slant_rad = slant_deg * 3.14159265358979323846 / 180.0;
  return s;
}

namespace {
Scene load_checked(const hal::BoardOptions& opt) {
  Scene s = load_scene(resolve_scene_path(opt.scene));
  vary_scene(s, opt.variant);
  if (opt.no_dynamic) remove_dynamic(s);
  if (!(opt.odometry_error_scale >= 0 && opt.odometry_error_scale <= 100)) throw std::runtime_error("--odometry-scale must be in [0, 100]");
  scale_odometry_errors(s, opt.odometry_error_scale);
  if (!(opt.wheel_scale >= 0.9 && opt.wheel_scale <= 1.1)) throw std::runtime_error("--wheel-scale must be in [0.9, 1.1]");
  s.odometry.mean_diameter_ratio *= opt.wheel_scale;
  if (opt.seed != 0) s.seed = opt.seed;
  return s;
}
SimCameraConfig camera_config(const hal::BoardOptions& opt) {
  if (opt.exposure_latency_frames < 0 || opt.exposure_latency_frames > 30)
    throw std::runtime_error("exposure latency " + std::to_string(opt.exposure_latency_frames) + " frames must be in [0, 30]");
  SimCameraConfig c;
  c.exposure_latency_frames = opt.exposure_latency_frames;
  return c;
}

// The non-empty items of a comma-separated list.
std::vector<std::string> list_items(const std::string& spec) {
  std::vector<std::string> items;
  std::size_t i = 0;
  while (i < spec.size()) {
    const std::size_t j = std::min(spec.find(',', i), spec.size());
    if (j > i) items.push_back(spec.substr(i, j - i));
    i = j + 1;
  }
  return items;
}
}  // namespace

std::vector<ButtonPress> parse_presses(const std::string& spec) {
  std::vector<ButtonPress> out;
  for (const std::string& item : list_items(spec)) {
    const std::size_t at = item.find('@');
    if (at == std::string::npos) throw std::runtime_error("--press " + item + ": expected BUTTON@SECONDS[:HOLD_MS]");
    const std::string name = item.substr(0, at);
    ButtonPress p;
    if (name == "go") p.button = hal::Button::go;
    else if (name == "stop") p.button = hal::Button::stop;
    else if (name == "select") p.button = hal::Button::select;
    else throw std::runtime_error("--press " + item + ": unknown button '" + name + "' (go, stop, select)");
    const std::string rest = item.substr(at + 1);
    const std::size_t colon = rest.find(':');
    double at_s = 0;
    try {
      at_s = std::stod(rest.substr(0, colon));
      if (colon != std::string::npos) p.hold_ms = std::stoi(rest.substr(colon + 1));
    } catch (const std::exception&) {
      throw std::runtime_error("--press " + item + ": bad time");
    }
    // Bounded before the cast (a double out of int64's range cast is undefined): 10^6 s is 11 days.
    if (!(at_s >= 0 && at_s <= 1e6) || p.hold_ms <= 0) throw std::runtime_error("--press " + item + ": times must be positive (at most 1e6 s)");
    p.at_ms = static_cast<std::int64_t>(at_s * 1000.0);
    p.bounce_ms = 10;  // a real contact bounces
    out.push_back(p);
  }
  return out;
}

std::vector<Unplug> parse_unplugs(const std::string& spec) {
  std::vector<Unplug> out;
  for (const std::string& item : list_items(spec)) {
    const std::size_t at = item.find('@');
    const std::size_t colon = item.find(':', at == std::string::npos ? 0 : at);
    if (at == std::string::npos || colon == std::string::npos) throw std::runtime_error("--unplug " + item + ": expected DEVICE@SECONDS:AWAY_SECONDS");
    const std::string name = item.substr(0, at);
    Unplug u;
    if (name == "camera") u.device = Unplug::Device::camera;
    else if (name == "serial") u.device = Unplug::Device::serial;
    else throw std::runtime_error("--unplug " + item + ": unknown device '" + name + "' (camera, serial)");
    double from_s = 0, away_s = 0;
    try {
      from_s = std::stod(item.substr(at + 1, colon - at - 1));
      away_s = std::stod(item.substr(colon + 1));
    } catch (const std::exception&) {
      throw std::runtime_error("--unplug " + item + ": bad time");
    }
    if (!(from_s >= 0 && from_s <= 1e6) || !(away_s > 0 && away_s <= 1e6)) throw std::runtime_error("--unplug " + item + ": times must be positive (at most 1e6 s)");
    u.from_us = static_cast<std::int64_t>(from_s * 1e6);
    u.to_us = u.from_us + static_cast<std::int64_t>(away_s * 1e6);
    out.push_back(u);
  }
  return out;
}

SimDog::SimDog(const hal::BoardOptions& opt)
    : scene_(load_checked(opt)),
      world_(scene_),
      optics_(camera_spec_for_width(opt.width_px, opt.mount_height_m, opt.slant_deg)),
      renderer_(optics_, scene_.seed),
      base_(&world_, BaseParams{}, scene_.odometry, scene_.seed, scene_.start_pose),
      pty_(base_),
      clock_(opt.realtime ? static_cast<hal::Clock*>(&realtime_) : static_cast<hal::Clock*>(&stepped_)),
      camera_(renderer_, world_, base_, *clock_, camera_config(opt)),
      handle_(*clock_),
      serial_("", 9600) {
  if (pty_.open() != hal::Status::ok) throw std::runtime_error("cannot open a pseudo-terminal for the simulated Pioneer");
  serial_.set_device_path(pty_.device_path());
  stepped_.set_step_hook(&SimDog::step_hook, this);
  realtime_.set_step_hook(&SimDog::step_hook, this);
  truth_.reserve(1 << 16);
  collisions_.reserve(256);
  handle_.script(parse_presses(opt.presses));
  unplugs_ = parse_unplugs(opt.unplug);
}

void SimDog::step_hook(void* self, std::int64_t now_us) { static_cast<SimDog*>(self)->step(now_us); }

void SimDog::step(std::int64_t now_us) {
  // A device is away while any of its pulls covers now (pulls may overlap).
  bool camera_away = false, serial_away = false;
  for (const Unplug& u : unplugs_) {
    if (now_us < u.from_us || now_us >= u.to_us) continue;
    (u.device == Unplug::Device::camera ? camera_away : serial_away) = true;
  }
  if (!unplugs_.empty()) {
    camera_.set_stalled(camera_away);
    pty_.set_unplugged(serial_away);
  }
  pty_.service(now_us);
  if (base_.collisions() != collisions_seen_) {
    collisions_seen_ = base_.collisions();
    if (collisions_.size() < collisions_.capacity())
      collisions_.push_back({now_us, base_.true_pose(), world_.object_info(base_.last_collision_object())});
  }
  if (now_us >= next_truth_us_ && truth_.size() < truth_.capacity()) {
    truth_.push_back({now_us, base_.true_pose(), base_.odometry_pose(), base_.collisions()});
    next_truth_us_ = now_us + 100000;
  }
}

void SimDog::write_report(const std::string& out_dir, std::span<const hal::TrackPoint> track) {
  write_map_report(out_dir, world_, truth_, track);
  // What the body touched, from the truth (an empty file: nothing).
  if (std::FILE* f = std::fopen((out_dir + "/collisions.csv").c_str(), "w")) {
    std::fprintf(f, "t_s,true_x_m,true_y_m,true_heading_rad,object,index\n");
    for (const CollisionRecord& c : collisions_) {
      std::fprintf(f, "%.3f,%.4f,%.4f,%.4f,%s,%d\n", c.t_us * 1e-6, c.true_pose.x_m, c.true_pose.y_m, c.true_pose.heading_rad, to_string(c.what.cls), c.what.index);
      std::printf("sim truth: collision at %.2f s at (%.2f, %.2f) m with %s %d\n", c.t_us * 1e-6, c.true_pose.x_m, c.true_pose.y_m, to_string(c.what.cls), c.what.index);
    }
    std::fclose(f);
  }
  // What the user heard and felt: every change of the buzzer and vibration lines (the handle's truth).
  const std::string path = out_dir + "/outputs.csv";
  if (std::FILE* f = std::fopen(path.c_str(), "w")) {
    std::fprintf(f, "t_s,output,on\n");
    for (const OutputEvent& e : handle_.recorded())
      std::fprintf(f, "%.3f,%s,%d\n", e.t_us * 1e-6, e.output == hal::Output::buzzer ? "buzzer" : "vibration", e.on ? 1 : 0);
    if (std::fclose(f) != 0) std::fprintf(stderr, "guidedog: cannot write %s\n", path.c_str());
  } else {
    std::fprintf(stderr, "guidedog: cannot write %s\n", path.c_str());
  }
}

}  // namespace gd::sim
