// `guidedog run`: the firmware on the linked board. For now it drives a scripted plan over the Pioneer link,
// saves omni-images at the plan's snapshots and has the board write its report (teach and repeat: issue 5).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "drive_plan.hpp"
#include "hal/board.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "vision/calibration_file.hpp"
#include "vision/pano_tables.hpp"

namespace gd::firmware {
namespace {

struct RunOptions {
  hal::BoardOptions board;
  std::string plan = std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/default.plan.yaml";
  std::string out_dir = "out/run";
  double tick_hz = 20;
  double max_time_s = 600;
  std::string calibration;  // pano calibration file; the vision tables are built from it at start-up
};

bool save_frame(const hal::FrameView& f, const std::string& path) {
  cv::Mat rgb(f.height_px, f.width_px, CV_8UC3, const_cast<std::uint8_t*>(f.rgb), static_cast<std::size_t>(f.stride_bytes));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return cv::imwrite(path, bgr);
}

int run(const RunOptions& o) {
  namespace fs = std::filesystem;
  const DrivePlan plan = load_drive_plan(o.plan);
  // Start-up: the calibration and the per-pixel table, once, before the loop (9.6 MB, never reallocated).
  std::unique_ptr<vision::InversePanoTable> pano_table;
  if (!o.calibration.empty()) {
    vision::PanoCalibration cal;
    const vision::FileStatus st = vision::load_calibration_or_previous(o.calibration, cal);
    if (!st.ok) throw std::runtime_error("no usable calibration: " + st.reason);
    if (!st.reason.empty()) std::fprintf(stderr, "guidedog: %s\n", st.reason.c_str());
    if (cal.width_px > vision::kMaxImageWidth || cal.height_px > vision::kMaxImageHeight)
      throw std::runtime_error(o.calibration + ": calibrated for " + std::to_string(cal.width_px) + "x" + std::to_string(cal.height_px) +
                               ", larger than the tables hold");
    pano_table = std::make_unique<vision::InversePanoTable>();
    pano_table->build(cal);
    std::printf("guidedog run: calibration %s (%dx%d, centre %.2f, %.2f), per-pixel table built\n", o.calibration.c_str(), cal.width_px,
                cal.height_px, cal.center_col_px, cal.center_row_px);
  }
  std::unique_ptr<hal::Board> board = hal::Board::create(o.board);
  fs::create_directories(o.out_dir);
  hal::Clock& clock = board->clock();
  hal::Camera& camera = board->camera();
  if (pano_table && (pano_table->width_px != camera.width_px() || pano_table->height_px != camera.height_px()))
    throw std::runtime_error(o.calibration + ": calibrated for " + std::to_string(pano_table->width_px) + "x" + std::to_string(pano_table->height_px) +
                             " but the camera gives " + std::to_string(camera.width_px()) + "x" + std::to_string(camera.height_px()));
  hal::ArcosBaseLink link(board->base_serial());
  if (camera.start() != hal::Status::ok) throw std::runtime_error("camera failed to start");

  std::vector<hal::TrackPoint> track;
  track.reserve(static_cast<std::size_t>(o.max_time_s * o.tick_hz) + 16);
  PlanExecutor exec(plan);
  const std::int64_t period_us = static_cast<std::int64_t>(1e6 / o.tick_hz);
  std::int64_t deadline = clock.now_us();
  const std::int64_t t_end = deadline + static_cast<std::int64_t>(o.max_time_s * 1e6);
  int snapshots = 0;
  bool done = false;
  std::int64_t connected_at = -1;
  std::printf("guidedog run: board %s, plan %s (%zu steps), output %s\n", board->name(), o.plan.c_str(), plan.steps.size(), o.out_dir.c_str());
  while (!done && clock.now_us() < t_end) {
    deadline += period_us;
    clock.sleep_until(deadline);
    const std::int64_t now = clock.now_us();
    link.poll(now);
    const hal::BaseState& st = link.state();
    if (!st.connected) {
      link.set_velocity(0, 0);
      continue;
    }
    if (connected_at < 0) {
      connected_at = now;
      std::printf("  %7.2f s  base connected (%u SIPs so far)\n", now * 1e-6, st.sips);
    }
    track.push_back({now, st.odometry});
    const DriveCommand cmd = exec.update(now, st.odometry);
    link.set_velocity(cmd.v_m_s, cmd.w_rad_s);
    if (cmd.snapshot) {
      link.set_velocity(0, 0);
      hal::FrameView f;
      if (camera.acquire(f, 1000) == hal::Status::ok) {
        const std::string path = (fs::path(o.out_dir) / (std::string(cmd.snapshot_name) + ".png")).string();
        if (!save_frame(f, path)) std::fprintf(stderr, "guidedog: cannot write %s\n", path.c_str());
        std::printf("  %7.2f s  snapshot %-12s odometry (%.2f, %.2f, %.1f deg) exposure %.1f ms\n", now * 1e-6, cmd.snapshot_name,
                    st.odometry.x_m, st.odometry.y_m, st.odometry.heading_rad * 180 / M_PI, f.exposure_ms);
        camera.release(f);
        ++snapshots;
      } else {
        std::fprintf(stderr, "guidedog: camera gave no frame for snapshot %s\n", cmd.snapshot_name);
      }
      deadline = clock.now_us();
    }
    done = cmd.done;
  }
  // Safe stop on every exit path: stop, then close the link, and let the robot see it.
  link.stop();
  for (int i = 0; i < 10; ++i) {
    deadline += period_us;
    clock.sleep_until(deadline);
    link.poll(clock.now_us());
  }
  link.disconnect();
  clock.sleep_until(clock.now_us() + 200000);
  board->write_report(o.out_dir, track);
  {
    // The firmware's own log: what it believed (odometry from the SIPs).
    std::ofstream f(fs::path(o.out_dir) / "track.csv");
    f << "t_s,odo_x_m,odo_y_m,odo_heading_rad\n";
    for (const auto& p : track) f << p.t_us * 1e-6 << ',' << p.odometry.x_m << ',' << p.odometry.y_m << ',' << p.odometry.heading_rad << '\n';
    if (!f) std::fprintf(stderr, "guidedog: cannot write %s/track.csv\n", o.out_dir.c_str());
  }
  const auto& c = link.counters();
  std::printf("guidedog run: %s after %.1f s, %d snapshots, %u SIPs, %u bad packets, %u link losses\n",
              done ? "plan finished" : "TIME LIMIT", clock.now_us() * 1e-6, snapshots, link.state().sips, c.bad_packets, c.link_losses);
  std::printf("guidedog run: wrote %s/map.png, truth.csv, track.csv and the snapshots\n", o.out_dir.c_str());
  return done ? 0 : 3;
}

}  // namespace

CommandFn add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run the firmware on the board (default: the simulated guide dog)");
  sub->add_option("--scene", opt->board.scene, "sim: scene name (default, calibration, stress) or path")->capture_default_str();
  sub->add_option("--plan", opt->plan, "scripted drive plan (YAML)")->capture_default_str();
  sub->add_option("--out", opt->out_dir, "output folder for images, map and logs")->capture_default_str();
  sub->add_option("--width", opt->board.width_px, "camera width in pixels (height = 3/4)")->capture_default_str();
  sub->add_option("--mount-height", opt->board.mount_height_m, "sim: height of Mirror A's focus above the ground, m")->capture_default_str();
  sub->add_option("--slant", opt->board.slant_deg, "sim: slant of the optical axis, deg")->capture_default_str();
  sub->add_option("--exposure-latency", opt->board.exposure_latency_frames, "sim: frames until a new exposure shows")->capture_default_str();
  sub->add_option("--seed", opt->board.seed, "sim: random seed (0 = the scene's)")->capture_default_str();
  sub->add_option("--max-time", opt->max_time_s, "stop after this many seconds")->capture_default_str();
  sub->add_option("--calibration", opt->calibration, "pano calibration file to load at start-up (falls back to FILE.prev)");
  sub->add_flag("--realtime", opt->board.realtime, "sim: run on the wall clock instead of the stepped clock");
  return [opt]() { return run(*opt); };
}

}  // namespace gd::firmware
