// `guidedog run`: the firmware on the linked board: the task-table loop, the state machine with its parent's
// fault handling, the handle's buttons and cues. Navigate still drives a scripted plan over the Pioneer link
// (teach and repeat: issue 5), saving omni-images at the plan's snapshots; the board writes its report.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <chrono>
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
#include "mission/handle_ui.hpp"
#include "mission/state_machine.hpp"
#include "task_loop.hpp"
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

std::int64_t steady_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Everything the loop's tasks share, created once in run(); the tasks and behaviours read and write it.
struct RunContext {
  const RunOptions& opt;
  const DrivePlan& plan;
  hal::Clock& clock;
  hal::Camera& camera;
  hal::Handle& handle;
  hal::ArcosBaseLink& link;
  std::vector<hal::TrackPoint>& track;
  std::string out_dir;
  PlanExecutor exec{plan};
  mission::StateMachine* sm = nullptr;
  mission::CuePlayer cues;
  mission::ButtonDebouncer debouncer{30, 2000};
  bool stop_down = false, finished = false;
  std::int64_t connected_ms = -1, finish_at_ms = -1;
  int snapshots = 0;

  RunContext(const RunOptions& o, const DrivePlan& p, hal::Clock& c, hal::Camera& cam, hal::Handle& h, hal::ArcosBaseLink& l,
             std::vector<hal::TrackPoint>& t)
      : opt(o), plan(p), clock(c), camera(cam), handle(h), link(l), track(t), out_dir(o.out_dir) {
    nav.ctx = this;
    safe.ctx = this;
    arrived.ctx = this;
  }
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  // The scripted plan is the navigate state's behaviour until teach and repeat replace it (issue 5).
  struct Navigate : mission::StateBehaviour {
    RunContext* ctx = nullptr;
    bool update(std::int64_t now_ms, mission::Trigger& fire) override { return ctx->navigate(now_ms, fire); }
  } nav;
  struct SafeStop : mission::StateBehaviour {
    RunContext* ctx = nullptr;
    void enter(std::int64_t now_ms) override {
      // The user's stop is an emergency stop (the motors at once); other faults decelerate to rest.
      if (ctx->sm->fault() == mission::Fault::stop_button) ctx->link.emergency_stop();
      else ctx->link.stop();
      ctx->cues.play(mission::Cue::fault, now_ms);
      ctx->finish_at_ms = now_ms + 1000;
      std::printf("  %7.2f s  SAFE STOP: %s\n", now_ms * 1e-3, mission::to_string(ctx->sm->fault()));
    }
    bool update(std::int64_t, mission::Trigger&) override {
      ctx->link.set_velocity(0, 0);
      return false;
    }
  } safe;
  struct Arrived : mission::StateBehaviour {
    RunContext* ctx = nullptr;
    void enter(std::int64_t now_ms) override {
      ctx->link.stop();
      ctx->cues.play(mission::Cue::arrived, now_ms);
      ctx->finish_at_ms = now_ms + 1800;
      std::printf("  %7.2f s  arrived\n", now_ms * 1e-3);
    }
  } arrived;

  static void task_link(void* c, std::int64_t now_us) { static_cast<RunContext*>(c)->link.poll(now_us); }
  static void task_handle(void* c, std::int64_t now_us) {
    RunContext& x = *static_cast<RunContext*>(c);
    const std::int64_t now_ms = now_us / 1000;
    std::array<bool, hal::kButtonCount> raw{};
    for (int i = 0; i < hal::kButtonCount; ++i) raw[i] = x.handle.button_level(static_cast<hal::Button>(i));
    mission::FixedVector<mission::ButtonEdge, 16> edges;
    x.debouncer.sample(now_ms, raw, edges);
    for (const mission::ButtonEdge& e : edges) x.stop_down |= e.button == hal::Button::stop && e.event == mission::ButtonEvent::down;
    bool bz = false, vib = false;
    x.cues.update(now_ms, bz, vib);
    x.handle.set_output(hal::Output::buzzer, bz);
    x.handle.set_output(hal::Output::vibration, vib);
  }
  static void task_control(void* c, std::int64_t now_us) {
    RunContext& x = *static_cast<RunContext*>(c);
    const std::int64_t now_ms = now_us / 1000;
    const hal::BaseState& st = x.link.state();
    if (x.sm->state() == mission::State::idle) {
      // Start-up: wait for the base; its odometry starts at the route's origin, which confirms the start
      // pose; then the starting cue, and the first move only after it.
      if (!st.connected) {
        x.link.set_velocity(0, 0);
        return;
      }
      if (x.connected_ms < 0) {
        x.connected_ms = now_ms;
        x.cues.play(mission::Cue::starting, now_ms);
        std::printf("  %7.2f s  base connected (%u SIPs so far), start pose confirmed, starting\n", now_ms * 1e-3, st.sips);
      }
      if (now_ms - x.connected_ms >= 1300) x.sm->fire(mission::Trigger::go, now_ms);
      return;
    }
    mission::HealthInputs in;
    in.now_ms = now_ms;
    in.stop_down = x.stop_down;
    x.stop_down = false;
    in.link_connected = st.connected;
    in.last_sip_ms = st.last_sip_us / 1000;
    in.battery_v = st.battery_v;
    x.sm->tick(in);
    if (st.connected) x.track.push_back({now_us, st.odometry});
    // The run ends once the cue has had its time and the base is at rest (or 4 s later at most).
    const bool at_rest = std::abs(st.left_vel_m_s) < 0.02 && std::abs(st.right_vel_m_s) < 0.02;
    if (x.finish_at_ms >= 0 && now_ms >= x.finish_at_ms && (at_rest || !st.connected || now_ms >= x.finish_at_ms + 4000)) x.finished = true;
  }

  bool navigate(std::int64_t now_ms, mission::Trigger& fire) {
    namespace fs = std::filesystem;
    const hal::BaseState& st = link.state();
    const DriveCommand cmd = exec.update(now_ms * 1000, st.odometry);
    link.set_velocity(cmd.v_m_s, cmd.w_rad_s);
    if (cmd.snapshot) {
      link.set_velocity(0, 0);
      hal::FrameView f;
      if (camera.acquire(f, 1000) == hal::Status::ok) {
        const std::string path = (fs::path(out_dir) / (std::string(cmd.snapshot_name) + ".png")).string();
        if (!save_frame(f, path)) std::fprintf(stderr, "guidedog: cannot write %s\n", path.c_str());
        std::printf("  %7.2f s  snapshot %-12s odometry (%.2f, %.2f, %.1f deg) exposure %.1f ms\n", now_ms * 1e-3, cmd.snapshot_name,
                    st.odometry.x_m, st.odometry.y_m, st.odometry.heading_rad * 180 / M_PI, f.exposure_ms);
        camera.release(f);
        ++snapshots;
      } else {
        std::fprintf(stderr, "guidedog: camera gave no frame for snapshot %s\n", cmd.snapshot_name);
      }
    }
    if (!cmd.done) return false;
    fire = mission::Trigger::arrived;
    return true;
  }
};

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
  RunContext ctx(o, plan, clock, camera, board->handle(), link, track);
  std::array<mission::StateBehaviour*, mission::kStateCount> behaviours{};
  behaviours[static_cast<int>(mission::State::navigate)] = &ctx.nav;
  behaviours[static_cast<int>(mission::State::safe_stop)] = &ctx.safe;
  behaviours[static_cast<int>(mission::State::arrived)] = &ctx.arrived;
  mission::StateMachine sm(behaviours);
  ctx.sm = &sm;
  // The loop as data: every task at the control rate; budgets are what a 20 Hz loop on the board allows.
  const std::int64_t period_us = static_cast<std::int64_t>(1e6 / o.tick_hz);
  const std::array<TaskSpec, 3> tasks{{
      {"link", period_us, 2000, &RunContext::task_link, &ctx},
      {"handle", period_us, 1000, &RunContext::task_handle, &ctx},
      {"control", period_us, 10000, &RunContext::task_control, &ctx},
  }};
  TaskLoop<3> loop(clock, tasks, period_us, &steady_us);
  const std::int64_t t_end = clock.now_us() + static_cast<std::int64_t>(o.max_time_s * 1e6);
  std::printf("guidedog run: board %s, plan %s (%zu steps), output %s\n", board->name(), o.plan.c_str(), plan.steps.size(), o.out_dir.c_str());
  sm.start(clock.now_us() / 1000);
  loop.start();
  while (!ctx.finished && clock.now_us() < t_end) loop.tick();
  const bool done = ctx.finished && sm.state() == mission::State::arrived;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const TaskStats& ts = loop.stats(i);
    std::printf("guidedog run: task %-8s %6ld runs, %ld over its %.1f ms budget, worst %.2f ms\n", tasks[i].name, ts.runs, ts.overruns,
                tasks[i].budget_us / 1000.0, ts.worst_us / 1000.0);
  }
  std::printf("guidedog run: loop %lld ticks, %ld late, worst cycle %.2f ms; state %s%s%s\n", static_cast<long long>(loop.ticks()), loop.late_ticks(),
              loop.worst_cycle_us() / 1000.0, mission::to_string(sm.state()), sm.fault() != mission::Fault::none ? ", fault: " : "",
              sm.fault() != mission::Fault::none ? mission::to_string(sm.fault()) : "");
  {
    std::ofstream f(fs::path(o.out_dir) / "loop.json");
    f << "{\n  \"ticks\": " << loop.ticks() << ",\n  \"late_ticks\": " << loop.late_ticks() << ",\n  \"overruns\": " << loop.overruns()
      << ",\n  \"worst_cycle_ms\": " << loop.worst_cycle_us() / 1000.0 << ",\n  \"final_state\": \"" << mission::to_string(sm.state())
      << "\",\n  \"fault\": \"" << mission::to_string(sm.fault()) << "\",\n  \"tasks\": {";
    for (std::size_t i = 0; i < tasks.size(); ++i)
      f << (i ? ", " : "") << "\"" << tasks[i].name << "\": {\"runs\": " << loop.stats(i).runs << ", \"overruns\": " << loop.stats(i).overruns
        << ", \"worst_ms\": " << loop.stats(i).worst_us / 1000.0 << "}";
    f << "}\n}\n";
  }
  const int snapshots = ctx.snapshots;
  // Safe stop on every exit path: stop, then close the link, and let the robot see it.
  link.stop();
  std::int64_t deadline = clock.now_us();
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
              done ? "plan finished" : (sm.fault() != mission::Fault::none ? "FAULT" : "TIME LIMIT"), clock.now_us() * 1e-6, snapshots, link.state().sips, c.bad_packets, c.link_losses);
  std::printf("guidedog run: wrote %s/map.png, truth.csv, track.csv and the snapshots\n", o.out_dir.c_str());
  if (sm.fault() != mission::Fault::none) return 4;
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
  sub->add_option("--press", opt->board.presses, "sim: the user's button presses, e.g. stop@20.5 or go@3,select@9:2500 (s, hold ms)");
  return [opt]() { return run(*opt); };
}

}  // namespace gd::firmware
