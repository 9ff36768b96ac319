// Simulator tools of the sim board: `render` (an omni-image of any scene at any pose) and `check-scene`.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "eval_perception.hpp"
#include "sim_mission.hpp"
#include "omni_optics.hpp"
#include "pioneer_sim.hpp"
#include "pty_robot.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "scene_variant.hpp"
#include "sim_dog.hpp"
#include "world.hpp"

namespace gd::firmware {
namespace {

struct RenderOptions {
  std::string scene = "default";
  std::vector<double> pose{0, 0, 0};  // x_m, y_m, heading_deg
  bool pose_given = false;
  int width_px = 1600;
  double mount_height_m = 0.90, slant_deg = 35.0;
  float exposure_ms = 8.0f;
  double time_s = 0;
  std::string out = "omni.png";
  std::string truth_out;
  std::uint64_t variant = 0;  // as run --variant
};

int render(const RenderOptions& o) {
  sim::Scene scene = sim::load_scene(sim::resolve_scene_path(o.scene));
  if (o.variant) sim::vary_scene(scene, o.variant);
  sim::World world(scene);
  const sim::OmniOptics optics(sim::camera_spec_for_width(o.width_px, o.mount_height_m, o.slant_deg));
  sim::Renderer renderer(optics, scene.seed);
  sim::Pose2 pose = scene.start_pose;
  if (o.pose_given) {
    if (o.pose.size() != 3) throw std::runtime_error("--pose takes x_m y_m heading_deg");
    pose = {o.pose[0], o.pose[1], o.pose[2] * M_PI / 180};
  }
  world.set_time(o.time_s);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(optics.spec().width_px) * optics.spec().height_px * 3, 0);
  sim::GroundTruth gt;
  renderer.render(world, pose, o.exposure_ms, 0, rgb, o.truth_out.empty() ? nullptr : &gt);
  cv::Mat img(optics.spec().height_px, optics.spec().width_px, CV_8UC3, rgb.data());
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(o.out, bgr)) throw std::runtime_error(o.out + ": cannot write");
  if (!o.truth_out.empty()) {
    // Object classes as a false-colour image: which mirror and which object each pixel sees.
    cv::Mat lab(optics.spec().height_px, optics.spec().width_px, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int i = 0; i < lab.rows * lab.cols; ++i) {
      if (gt.mirror[i] == 0) continue;
      const std::uint16_t id = gt.object[i];
      const int cls = id < world.objects().size() ? static_cast<int>(world.objects()[id].cls) : 16;
      lab.at<cv::Vec3b>(i / lab.cols, i % lab.cols) = cv::Vec3b(static_cast<std::uint8_t>((cls * 53) % 255), static_cast<std::uint8_t>((cls * 97) % 255),
                                                               static_cast<std::uint8_t>(gt.mirror[i] == 1 ? 230 : 120));
    }
    if (!cv::imwrite(o.truth_out, lab)) throw std::runtime_error(o.truth_out + ": cannot write");
  }
  std::printf("rendered %s at (%.2f, %.2f, %.1f deg), %dx%d, exposure %.2f ms -> %s\n", scene.name.c_str(), pose.x_m, pose.y_m,
              pose.heading_rad * 180 / M_PI, optics.spec().width_px, optics.spec().height_px, o.exposure_ms, o.out.c_str());
  return 0;
}

// The simulated Pioneer alone on a pseudo-terminal, in real time: a peer for base-check and for the VM
// test, where QEMU joins the guest's UART to this pty. The robot drives in an empty world.
struct SimBaseOptions {
  std::string scene = "default";  // for its odometry errors
  std::string link;               // write the pty's path here (a test waits for it)
  double seconds = 0;             // 0: until SIGTERM/SIGINT
  double odometry_scale = 1.0;
};

volatile std::sig_atomic_t g_sim_base_stop = 0;

int sim_base(const SimBaseOptions& o) {
  const sim::Scene scene = sim::load_scene(sim::resolve_scene_path(o.scene));
  sim::Odometry err = scene.odometry;
  err.wheel_diameter_ratio = 1.0 + (err.wheel_diameter_ratio - 1.0) * o.odometry_scale;
  err.wheelbase_ratio = 1.0 + (err.wheelbase_ratio - 1.0) * o.odometry_scale;
  err.slip_sigma_per_sqrt_m *= o.odometry_scale;
  sim::PioneerSim robot(nullptr, sim::BaseParams{}, err, scene.seed, sim::Pose2{});
  sim::PtyRobot pty(robot);
  if (pty.open() != hal::Status::ok) throw std::runtime_error("sim-base: cannot open a pseudo-terminal");
  std::printf("sim-base: Pioneer simulator on %s\n", pty.device_path().c_str());
  std::fflush(stdout);
  if (!o.link.empty()) {
    const std::string tmp = o.link + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw std::runtime_error(o.link + ": cannot write");
    std::fprintf(f, "%s\n", pty.device_path().c_str());
    std::fclose(f);
    std::rename(tmp.c_str(), o.link.c_str());
  }
  std::signal(SIGTERM, [](int) { g_sim_base_stop = 1; });
  std::signal(SIGINT, [](int) { g_sim_base_stop = 1; });
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const std::int64_t now_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
    if (g_sim_base_stop || (o.seconds > 0 && now_us > o.seconds * 1e6)) break;
    pty.service(now_us);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const sim::Pose2 t = robot.true_pose(), od = robot.odometry_pose();
  std::printf("sim-base: true pose x %.3f m, y %.3f m, heading %.1f deg; robot odometry x %.3f, y %.3f, %.1f deg; travelled %.3f m; "
              "%u commands, %u SIPs, %u bad packets\n",
              t.x_m, t.y_m, t.heading_rad * 180 / M_PI, od.x_m, od.y_m, od.heading_rad * 180 / M_PI, robot.distance_travelled_m(),
              robot.commands_handled(), robot.sips_sent(), robot.bad_packets());
  return 0;
}

}  // namespace

void add_board_tools(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out) {
  {
    auto opt = std::make_shared<EvalPerceptionOptions>();
    CLI::App* ev = app.add_subcommand("eval", "sim: evaluate the firmware against the simulator's ground truth");
    ev->require_subcommand(1);
    CLI::App* sub = ev->add_subcommand("perception", "every detector on rendered frames at many poses and lights; prints one JSON object");
    sub->add_option("--scene", opt->scene, "scene whose sidewalk, curb and landmark appearance to use")->capture_default_str();
    sub->add_option("--frames", opt->frames, "frames per detector with the object (as many again without)")->capture_default_str();
    sub->add_option("--seed", opt->seed, "random seed of poses and lights")->capture_default_str();
    sub->add_option("--calibration", opt->calibration, "pano calibration file (default: calibrate from the calibration site first)");
    sub->add_option("--only", opt->only, "one detector")->check(CLI::IsMember({"light_pole", "hydrant", "curb", "obstacle"}));
    sub->add_flag("--verbose", opt->verbose, "one line per frame on stderr");
    sub->add_flag("--obstacle-parallax,!--no-obstacle-parallax", opt->obstacle_parallax,
                  "the obstacle detector's parallax cue on or off (a low box's top edge; the default is the firmware's)");
    sub->add_flag("--obstacle-no-edges", opt->obstacle_no_edges, "the obstacle detector's vertical-edge cue off (on in the firmware)");
    sub->add_flag("--obstacle-standing-low,!--no-obstacle-standing-low", opt->obstacle_standing_low,
                  "the standing cue's low form on or off (a low coloured box by one vertical side; the default is the firmware's)");
    sub->add_flag("--obstacle-no-curb-colour", opt->obstacle_no_curb_colour, "the obstacle's hue growth may take the curb's learned colour (kept off it in the firmware)");
    sub->add_option("--curb-face-reach", opt->curb_face_reach, "a gray curb's face in shade taken when its lit top follows within this share of its distance (0: off; the default is the firmware's)")->capture_default_str();
    out.emplace_back(sub, [opt]() { return eval_perception(*opt); });
    add_mission_tools(app, ev, out);
  }
  {
    auto opt = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand("render", "sim: write the omni-image of a scene at a pose (PNG)");
    sub->add_option("--scene", opt->scene, "scene name or path")->capture_default_str();
    sub->add_option("--pose", opt->pose, "x_m y_m heading_deg in the GCS (default: the scene's start pose)")->expected(3)->each([opt](const std::string&) { opt->pose_given = true; });
    sub->add_option("--width", opt->width_px, "image width in pixels (height = 3/4)")->capture_default_str();
    sub->add_option("--mount-height", opt->mount_height_m, "height of Mirror A's focus above the ground, m")->capture_default_str();
    sub->add_option("--slant", opt->slant_deg, "slant of the optical axis, deg")->capture_default_str();
    sub->add_option("--exposure", opt->exposure_ms, "exposure in ms")->capture_default_str();
    sub->add_option("--time", opt->time_s, "scene time in s (clouds, pedestrians)")->capture_default_str();
    sub->add_option("--variant", opt->variant, "the seeded variation of the scene (as run --variant; 0: as written)")->capture_default_str();
    sub->add_option("--out", opt->out, "output PNG")->capture_default_str();
    sub->add_option("--truth", opt->truth_out, "also write a false-colour PNG of the ground-truth object classes");
    out.emplace_back(sub, [opt]() { return render(*opt); });
  }
  {
    auto opt = std::make_shared<SimBaseOptions>();
    CLI::App* sub = app.add_subcommand("sim-base", "sim: the simulated Pioneer alone on a pseudo-terminal, in real time (a peer for base-check)");
    sub->add_option("--scene", opt->scene, "scene whose odometry errors the robot has")->capture_default_str();
    sub->add_option("--link", opt->link, "write the pseudo-terminal's path to this file");
    sub->add_option("--seconds", opt->seconds, "stop after this long (0: at SIGTERM)")->capture_default_str();
    sub->add_option("--odometry-scale", opt->odometry_scale, "multiply the scene's odometry errors")->capture_default_str();
    out.emplace_back(sub, [opt]() { return sim_base(*opt); });
  }
  {
    auto path = std::make_shared<std::string>();
    auto variant = std::make_shared<std::uint64_t>(0);
    CLI::App* sub = app.add_subcommand("check-scene", "sim: validate a scene file and print what it holds");
    sub->add_option("scene", *path, "scene name or path")->required();
    sub->add_option("--variant", *variant, "the seeded variation of it (as run --variant): also list its boxes and landmarks");
    out.emplace_back(sub, [path, variant]() {
      sim::Scene s = sim::load_scene(sim::resolve_scene_path(*path));
      if (*variant) sim::vary_scene(s, *variant);
      const sim::World w(s);
      std::printf("light: sun azimuth %.1f deg, elevation %.1f deg, irradiance %.2f, sky %.2f; %zu clouds\n", s.light.sun_azimuth_deg,
                  s.light.sun_elevation_deg, s.light.sun_irradiance, s.light.sky_irradiance, s.light.clouds.size());
      for (const sim::Box& b : s.boxes)
        std::printf("box at (%.3f, %.3f) m, %.2f x %.2f m, %.2f m tall, yaw %.1f deg\n", b.pos_gcs.x, b.pos_gcs.y, b.length_m, b.width_m, b.height_m,
                    b.yaw_rad * 180 / M_PI);
      // Where the variant moved the landmarks (the truth a landmark fix is measured against).
      if (*variant) {
        for (const sim::Hydrant& h : s.hydrants) std::printf("hydrant at (%.3f, %.3f) m\n", h.pos_gcs.x, h.pos_gcs.y);
        for (const sim::LightPole& l : s.poles) std::printf("light pole at (%.3f, %.3f) m, %.2f m across\n", l.pos_gcs.x, l.pos_gcs.y, l.diameter_m);
      }
      std::printf("%s: ok: route %.1f m, %zu hydrants, %zu light poles, %zu sewer covers, %zu boxes, %zu bins, %zu pedestrians, "
                  "%zu trees, %zu walls, %zu markings, %zu markers, %zu clouds; %zu primitives\n",
                  s.source_path.c_str(), w.route_length_m(), s.hydrants.size(), s.poles.size(), s.sewers.size(), s.boxes.size(), s.bins.size(),
                  s.pedestrians.size(), s.trees.size(), s.walls.size(), s.markings.size(), s.markers.size(), s.light.clouds.size(), w.prims().size());
      return 0;
    });
  }
}

}  // namespace gd::firmware
