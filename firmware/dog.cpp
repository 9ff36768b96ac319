// The firmware's object graph and loop; see dog.hpp. Everything is created here once, before the loop;
// the loop's tasks only read and write what exists.
#include "dog.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "console_link.hpp"
#include "drive_plan.hpp"
#include "hal/linux/service_notify.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "hal/pioneer/sonar_ring.hpp"
#include "mission/handle_ui.hpp"
#include "mission/repeat.hpp"
#include "mission/route_file.hpp"
#include "mission/state_machine.hpp"
#include "mission/teach.hpp"
#include "perception.hpp"
#include "task_loop.hpp"
#include "vision/calibration_file.hpp"

namespace gd::firmware {
namespace {

// SIGTERM (systemd stopping the service) or SIGINT: the loop ends at its next tick and the shutdown path
// stops the base first.
volatile sig_atomic_t g_terminate = 0;
void on_terminate(int) { g_terminate = 1; }

// Task times are the firmware's own work: the host's steady clock minus what the board spent simulating
// the world meanwhile (rendering a frame inside the camera's acquire; zero on the real dog).
const hal::Board* g_board = nullptr;
std::int64_t work_us() {
  const std::int64_t t = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  return g_board ? t - g_board->simulation_host_us() : t;
}

bool save_frame(const hal::FrameView& f, const std::string& path) {
  cv::Mat rgb(f.height_px, f.width_px, CV_8UC3, const_cast<std::uint8_t*>(f.rgb), static_cast<std::size_t>(f.stride_bytes));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return cv::imwrite(path, bgr);
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct TrackRow {
  std::int64_t t_ms = 0;
  mission::Pose2 odo, est;
};

constexpr double kDeg = 3.14159265358979323846 / 180;

// Everything the loop's tasks share.
struct Dog {
  const DogOptions& o;
  hal::Clock& clock;
  hal::Camera& camera;
  hal::Handle& handle;
  hal::ArcosBaseLink& link;
  Perception* vision = nullptr;
  mission::Teacher* teacher = nullptr;
  mission::Repeat* repeat = nullptr;
  PlanExecutor* exec = nullptr;
  mission::StateMachine* sm = nullptr;
  std::vector<std::unique_ptr<mission::Route>>* routes = nullptr;
  std::vector<std::string>* route_names = nullptr;
  int selected = -1;
  mission::CuePlayer cues;
  mission::ButtonDebouncer debouncer{30, 2000};
  hal::ServiceNotifier notifier;
  bool stop_down = false, go_pressed = false, finished = false, fresh = false;
  // The trainer mode of a repeat run (the select button's long press while the dog waits): teaching
  // inside this run, the verbs from `guidedog console` on the console socket. A saved route ends the run
  // (exit 8: the service restarts and repeats it); abort goes back to waiting for the user.
  mission::Teacher* trainer = nullptr;  // the repeat run's teacher, used only in the trainer mode
  mission::Route* taught = nullptr;     // the route being taught (teach run or trainer mode)
  mission::Route* trainer_route = nullptr;
  bool trainer_mode = false, trainer_abort = false;
  bool trainer_moved = false;       // aborted after the dog had moved: the run ends (exit 9) to start over
  mission::Pose2 trainer_start_odo;  // the odometry when the trainer mode began
  bool select_suppressed = false;
  std::int64_t connected_ms = -1, finish_at_ms = -1, start_cue_ms = -1, last_frame_ms = 0, last_print_ms = 0;
  std::int64_t resume_at_ms = -1;  // the user's go after a safe stop: the starting cue plays first
  struct SafeStopRecord {
    mission::Fault fault = mission::Fault::none;
    std::int64_t stop_ms = -1, gone_ms = -1, go_ms = -1;  // stopped; the fault gone; the user's go
  };
  std::array<SafeStopRecord, 32> safe_stops{};
  std::size_t safe_stop_count = 0;  // beyond the array's size only counted
  // The record of the safe stop the dog is in (null past the array's size).
  SafeStopRecord* current_safe_stop() { return safe_stop_count > 0 && safe_stop_count <= safe_stops.size() ? &safe_stops[safe_stop_count - 1] : nullptr; }
  // A safe stop in a teach or repeat run waits for the user (the fault gone, then go) instead of ending
  // the run: the dog stands where it stopped and goes on from there. A commissioning drive ends.
  bool waits_after_fault() const { return exec == nullptr; }
  mission::PerceptionResult result;
  std::vector<TrackRow>& track;
  std::vector<hal::TrackPoint>& board_track;
  std::vector<mission::PerceptionResult>& seen;  // what each frame's detectors found (reserved at start-up)
  std::uint32_t last_msg = 0;
  int snapshots = 0, tick = 0;
  int dump_frame = std::getenv("GUIDEDOG_DUMP_FRAME") ? std::atoi(std::getenv("GUIDEDOG_DUMP_FRAME")) : -1;
  ConsoleLink console;

  Dog(const DogOptions& opt, hal::Clock& c, hal::Camera& cam, hal::Handle& h, hal::ArcosBaseLink& l, std::vector<TrackRow>& t,
      std::vector<hal::TrackPoint>& bt, std::vector<mission::PerceptionResult>& sn)
      : o(opt), clock(c), camera(cam), handle(h), link(l), track(t), board_track(bt), seen(sn) {
    learn.d = nav.d = paused.d = safe.d = arrived.d = this;
  }
  Dog(const Dog&) = delete;
  Dog& operator=(const Dog&) = delete;

  mission::Pose2 odometry() const {
    const hal::OdometryPose& p = link.state().odometry;
    return {p.x_m, p.y_m, p.heading_rad};
  }
  void apply(const mission::MissionTick& t, std::int64_t now_ms) {
    if (t.brake) link.emergency_stop();
    else link.set_velocity(t.cmd.v_m_s, t.cmd.w_rad_s);
    if (t.cue != mission::Cue::none) cues.play(t.cue, now_ms);
  }
  // The front array's recent readings that echoed (5 m: nothing), as vehicle-frame points.
  std::array<mission::NearEcho, arcos::kFrontSonars> echoes{};
  bool sonar_warned = false;
  std::span<const mission::NearEcho> front_echoes(std::int64_t now_ms) {
    std::size_t n = 0;
    const auto& sonar = link.state().sonar;
    if (!sonar_warned && link.state().sips > 20 && std::all_of(sonar.begin(), sonar.end(), [](const hal::SonarRange& r) { return r.at_us < 0; })) {
      // A base with its sonar off or without a ring: the dog still sees from 0.8 m on, not nearer.
      std::printf("  %7.2f s  warning: the base sends no sonar readings: nothing nearer than the camera's window is seen\n", now_ms * 1e-3);
      sonar_warned = true;
    }
    for (int i = 0; i < arcos::kFrontSonars; ++i) {
      const hal::SonarRange& r = sonar[static_cast<std::size_t>(i)];
      // A P3's ring fires one transducer every 40 ms: a front one is read about every 320 ms. An older
      // reading is moved back by what the dog drove since (at the wheels' speed now).
      const double age_s = (now_ms * 1000 - r.at_us) * 1e-6;
      if (r.at_us < 0 || age_s > 0.6) continue;
      // No echo out to the ring's range: passed on too (what stood in the beam has gone).
      const bool echoed = r.range_m < arcos::kSonarMaxRangeM - 0.01;
      double x = 0, y = 0;
      arcos::sonar_point(arcos::kP3dxSonars[static_cast<std::size_t>(i)], echoed ? r.range_m : arcos::kSonarMaxRangeM, x, y);
      const double v_m_s = 0.5 * (link.state().left_vel_m_s + link.state().right_vel_m_s);
      const arcos::SonarMount& m = arcos::kP3dxSonars[static_cast<std::size_t>(i)];
      const double back_m = std::max(0.0, v_m_s) * std::max(0.0, age_s);
      echoes[n++] = {{x - back_m, y}, {m.x_m - back_m, m.y_m}, arcos::kSonarHalfBeamDeg * 3.14159265358979323846 / 180, echoed};
    }
    return {echoes.data(), n};
  }
  const mission::PerceptionResult* take_fresh() {
    if (!fresh) return nullptr;
    fresh = false;
    return &result;
  }

  struct Learn : mission::StateBehaviour {
    Dog* d = nullptr;
    void enter(std::int64_t now_ms) override {
      if (!d->teacher && d->trainer) {
        // The trainer mode from the handle: the dog stays at rest until the trainer's verbs come.
        d->link.stop();
        if (!d->console.listen(d->o.console_socket.c_str())) {
          std::printf("  %7.2f s  trainer mode refused: %s\n", now_ms * 1e-3, d->console.why());
          d->cues.play(mission::Cue::fault, now_ms);
          d->trainer_abort = true;  // back to waiting for the user at the first update
        } else {
          d->trainer_mode = true;
          d->trainer_start_odo = d->odometry();
          d->trainer->begin(*d->trainer_route, now_ms);
          d->teacher = d->trainer;
          std::printf("  %7.2f s  trainer mode: teaching from the console (guidedog console --socket %s)\n", now_ms * 1e-3, d->console.path());
        }
        std::fflush(stdout);
      }
      d->sm->set_camera_needed(d->teacher != nullptr);
      if (d->teacher && !d->o.quiet) std::printf("  %7.2f s  learn: teaching the route\n", now_ms * 1e-3);
    }
    bool update(std::int64_t now_ms, mission::Trigger& fire) override {
      if (d->trainer_abort || !d->teacher) {
        d->link.set_velocity(0, 0);
        fire = mission::Trigger::teach_done;
        return true;
      }
      d->teacher->set_bumped(d->link.state().stalled);
      if (d->vision && d->taught) d->vision->set_curb_side(d->taught->curb_side);  // the trainer's `curb` verb
      const mission::MissionTick t = d->teacher->update(now_ms, d->odometry(), d->take_fresh());
      d->apply(t, now_ms);
      if (d->teacher->message_seq() != d->last_msg) {
        d->last_msg = d->teacher->message_seq();
        std::printf("  %7.2f s  teach: %s\n", now_ms * 1e-3, d->teacher->message());
        std::fflush(stdout);
        if (d->trainer_mode) {
          d->console.reply_line("teach: ", d->teacher->message());
        }
      }
      if (!t.fire) return false;
      fire = t.trigger;
      return true;
    }
    void exit(std::int64_t now_ms) override {
      if (!d->trainer_mode && !d->trainer_abort) return;
      if (d->trainer_abort) {
        // Aborted (or refused): nothing taught is kept; the dog waits for the user again, where the
        // route it was waiting at starts. Moved by the teaching, it no longer stands there (the route's
        // estimate begins at the odometry's origin): the run ends, and the restarted firmware waits
        // for the dog to be put at a route's start, as after boot.
        const mission::Pose2 p = d->odometry();
        const bool moved = d->trainer_mode && (std::hypot(p.x_m - d->trainer_start_odo.x_m, p.y_m - d->trainer_start_odo.y_m) > 0.1 ||
                                               std::abs(p.heading_rad - d->trainer_start_odo.heading_rad) > 5 * kDeg);
        d->teacher = nullptr;
        d->trainer_mode = d->trainer_abort = false;
        d->console.close();
        d->cues.play(mission::Cue::acknowledged, now_ms);
        if (moved) {
          d->trainer_moved = true;
          d->finish_at_ms = now_ms + 1000;
          std::printf("  %7.2f s  trainer mode ended without saving; the dog was moved: the firmware starts over (put it at a route's start)\n", now_ms * 1e-3);
        } else {
          std::printf("  %7.2f s  trainer mode ended without saving; waiting for the user\n", now_ms * 1e-3);
        }
        std::fflush(stdout);
      } else if (d->teacher && d->teacher->saved()) {
        d->console.reply("guidedog: the route is saved when the run ends (then the firmware restarts and repeats it)\n");
        d->console.close();
      }
      // A fault (the stop button, the link) leaves the trainer mode on: teaching goes on after the go.
    }
  } learn;
  // Navigate, avoid and localize: the repeat's phases, one behaviour.
  struct Navigate : mission::StateBehaviour {
    Dog* d = nullptr;
    void enter(std::int64_t) override { d->sm->set_camera_needed(d->repeat != nullptr); }
    bool update(std::int64_t now_ms, mission::Trigger& fire) override {
      if (!d->repeat) return d->scripted(now_ms, fire);
      d->repeat->set_bumped(d->link.state().stalled);
      d->repeat->set_near_echoes(d->front_echoes(now_ms));
      const mission::MissionTick t = d->repeat->update(now_ms, d->odometry(), d->take_fresh());
      d->apply(t, now_ms);
      if (t.fire && !d->o.quiet && t.trigger != mission::Trigger::avoided) {
        std::printf("  %7.2f s  %s (%s), estimate (%.2f, %.2f)", now_ms * 1e-3, mission::to_string(t.trigger), mission::to_string(d->repeat->phase()),
                    d->repeat->estimate(d->odometry()).x_m, d->repeat->estimate(d->odometry()).y_m);
        const mission::DetourRefusal away = d->repeat->refusal_away(), curb = d->repeat->refusal_curb_side();
        if (d->repeat->phase() == mission::RepeatPhase::blocked && (away != mission::DetourRefusal::none || curb != mission::DetourRefusal::none))
          std::printf(": no way around away from the curb (%s), toward it (%s)", mission::to_string(away), mission::to_string(curb));
        std::printf("\n");
      }
      if (!t.fire) return false;
      fire = t.trigger;
      return true;
    }
  } nav;
  struct Paused : mission::StateBehaviour {
    Dog* d = nullptr;
    void enter(std::int64_t now_ms) override {
      d->link.stop();
      d->cues.play(mission::Cue::acknowledged, now_ms);
    }
    bool update(std::int64_t, mission::Trigger&) override {
      d->link.set_velocity(0, 0);
      return false;
    }
  } paused;
  struct SafeStop : mission::StateBehaviour {
    Dog* d = nullptr;
    void enter(std::int64_t now_ms) override {
      // The user's stop is an emergency stop (the motors at once); other faults decelerate to rest.
      if (d->sm->fault() == mission::Fault::stop_button) d->link.emergency_stop();
      else d->link.stop();
      // A run that waits for the user keeps watching the camera (the vision task takes frames without
      // processing them) so that a camera that comes back clears its fault; else the camera's silence
      // must not overwrite the reason the dog stopped.
      d->sm->set_camera_needed(d->waits_after_fault() && d->vision != nullptr);
      d->cues.play(mission::Cue::fault, now_ms);  // repeats until the user's go is taken
      if (d->safe_stop_count < d->safe_stops.size()) d->safe_stops[d->safe_stop_count] = {d->sm->fault(), now_ms, -1, -1};
      ++d->safe_stop_count;
      if (!d->waits_after_fault()) d->finish_at_ms = now_ms + 1000;
      std::printf("  %7.2f s  SAFE STOP: %s%s\n", now_ms * 1e-3, mission::to_string(d->sm->fault()),
                  d->waits_after_fault() ? "; waiting (go goes on once the fault has gone)" : "");
      std::fflush(stdout);
    }
    bool update(std::int64_t now_ms, mission::Trigger&) override {
      d->link.set_velocity(0, 0);
      SafeStopRecord* r = d->current_safe_stop();
      if (r && r->gone_ms < 0 && d->sm->health() == mission::Fault::none) {
        r->gone_ms = now_ms;
        if (d->waits_after_fault()) std::printf("  %7.2f s  %s: gone; the go button goes on\n", now_ms * 1e-3, mission::to_string(r->fault));
        std::fflush(stdout);
      }
      return false;
    }
    void exit(std::int64_t now_ms) override {
      d->cues.stop();  // the fault pattern ends with the fault
      if (SafeStopRecord* r = d->current_safe_stop()) r->go_ms = now_ms;
    }
  } safe;
  struct Arrived : mission::StateBehaviour {
    Dog* d = nullptr;
    void enter(std::int64_t now_ms) override {
      d->link.stop();
      d->sm->set_camera_needed(false);  // the vision task rests: no frames are expected any more
      d->cues.play(mission::Cue::arrived, now_ms);
      d->finish_at_ms = now_ms + 1800;
      std::printf("  %7.2f s  arrived\n", now_ms * 1e-3);
    }
  } arrived;

  // The commissioning drive plan (no vision): forward, turn and snapshot steps on odometry.
  bool scripted(std::int64_t now_ms, mission::Trigger& fire) {
    namespace fs = std::filesystem;
    const hal::BaseState& st = link.state();
    const DriveCommand cmd = exec->update(now_ms * 1000, st.odometry);
    link.set_velocity(cmd.v_m_s, cmd.w_rad_s);
    if (cmd.snapshot) {
      link.set_velocity(0, 0);
      hal::FrameView f;
      if (camera.acquire(f, 1000) == hal::Status::ok) {
        const std::string path = (fs::path(o.out_dir) / (std::string(cmd.snapshot_name) + ".png")).string();
        if (!save_frame(f, path)) std::fprintf(stderr, "guidedog: cannot write %s\n", path.c_str());
        std::printf("  %7.2f s  snapshot %-12s odometry (%.2f, %.2f, %.1f deg) exposure %.1f ms\n", now_ms * 1e-3, cmd.snapshot_name,
                    st.odometry.x_m, st.odometry.y_m, st.odometry.heading_rad / kDeg, f.exposure_ms);
        last_frame_ms = now_ms;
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

  void select_route(int i, std::int64_t now_ms) {
    if (!routes || routes->empty()) return;
    selected = i % static_cast<int>(routes->size());
    std::string why;
    if (!repeat->begin(*(*routes)[static_cast<std::size_t>(selected)], why)) {
      std::printf("  %7.2f s  route %s cannot be repeated: %s\n", now_ms * 1e-3, (*route_names)[static_cast<std::size_t>(selected)].c_str(), why.c_str());
      cues.play(mission::Cue::fault, now_ms);
      selected = -1;
      return;
    }
    start_cue_ms = -1;
    cues.play(mission::Cue::route_number, now_ms, std::min(9, selected + 1));
    if (!o.quiet) std::printf("  %7.2f s  route %d selected: %s\n", now_ms * 1e-3, selected + 1, (*route_names)[static_cast<std::size_t>(selected)].c_str());
  }

  // One line from the trainer's console: help, abort (the trainer mode only) or a teach verb.
  static void on_console_line(void* c, std::string_view line) {
    Dog& x = *static_cast<Dog*>(c);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line == "help") {
      x.console.reply(mission::teach_help());
      if (x.trainer_mode) x.console.reply("abort                            end the trainer mode without saving\n");
      return;
    }
    if (line == "abort" && x.trainer_mode) {
      x.trainer_abort = true;
      return;
    }
    mission::TeachCommand cmd;
    mission::TeachWhy why{};
    if (!mission::parse_teach_line(line, cmd, why)) {
      x.console.reply_line("teach: ", why.data());
      return;
    }
    if (cmd.verb == mission::TeachVerb::none) return;
    if (!x.teacher->push(cmd)) x.console.reply("teach: the queue is full\n");
  }
  void console_poll() { console.poll(&Dog::on_console_line, this); }

  static void task_link(void* c, std::int64_t now_us) { static_cast<Dog*>(c)->link.poll(now_us); }
  // The service watchdog: pinged from the loop itself, so a hung loop is what stops the pings.
  static void task_watchdog(void* c, std::int64_t) { (void)static_cast<Dog*>(c)->notifier.watchdog(); }

  static void task_handle(void* c, std::int64_t now_us) {
    Dog& x = *static_cast<Dog*>(c);
    const std::int64_t now_ms = now_us / 1000;
    std::array<bool, hal::kButtonCount> raw{};
    for (int i = 0; i < hal::kButtonCount; ++i) raw[i] = x.handle.button_level(static_cast<hal::Button>(i));
    mission::FixedVector<mission::ButtonEdge, 16> edges;
    x.debouncer.sample(now_ms, raw, edges);
    for (const mission::ButtonEdge& e : edges) {
      if (e.button == hal::Button::stop && e.event == mission::ButtonEvent::down) x.stop_down = true;
      if (e.button == hal::Button::select && e.event == mission::ButtonEvent::long_press && x.repeat && x.trainer && x.sm->state() == mission::State::idle &&
          !x.repeat->underway()) {
        x.cues.play(mission::Cue::acknowledged, now_ms);
        x.sm->fire(mission::Trigger::teach, now_ms);  // idle -> learn: the trainer mode
        x.select_suppressed = true;                    // its release is not also a route step
      }
      if (e.event != mission::ButtonEvent::press) continue;
      const mission::State s = x.sm->state();
      if (e.button == hal::Button::go) {
        if (s == mission::State::safe_stop) {
          // One press: clear and go on. Refused while the fault is still there: the fault pattern goes on.
          if (x.sm->fire(mission::Trigger::clear, now_ms)) {
            x.cues.play(mission::Cue::acknowledged, now_ms);
            x.go_pressed = true;
          } else {
            std::printf("  %7.2f s  go refused: %s still\n", now_ms * 1e-3, mission::to_string(x.sm->fault()));
          }
          continue;
        }
        x.cues.play(mission::Cue::acknowledged, now_ms);
        if (s == mission::State::navigate || s == mission::State::avoid || s == mission::State::localize) x.sm->fire(mission::Trigger::pause, now_ms);
        else if (s == mission::State::paused) x.sm->fire(mission::Trigger::resume, now_ms);
        else x.go_pressed = true;
      }
      if (e.button == hal::Button::select && x.select_suppressed) { x.select_suppressed = false; continue; }
      if (e.button == hal::Button::select && s == mission::State::idle && x.repeat) x.select_route(x.selected + 1, now_ms);
    }
    bool bz = false, vib = false;
    x.cues.update(now_ms, bz, vib);
    x.handle.set_output(hal::Output::buzzer, bz);
    x.handle.set_output(hal::Output::vibration, vib);
  }

  static void task_vision(void* c, std::int64_t now_us) {
    Dog& x = *static_cast<Dog*>(c);
    if (!x.vision) return;
    const mission::State s = x.sm->state();
    if (s == mission::State::safe_stop && x.waits_after_fault()) {
      // Stopped: frames only show that the camera is there (its fault clears when they flow again).
      hal::FrameView f;
      if (x.camera.acquire(f, 0) != hal::Status::ok) return;
      x.last_frame_ms = now_us / 1000;
      x.camera.release(f);
      return;
    }
    const mission::PerceptionRequest* req = nullptr;
    if (x.teacher && s == mission::State::learn) req = &x.teacher->request();
    else if (x.repeat && x.selected >= 0 && s != mission::State::safe_stop && s != mission::State::arrived) req = &x.repeat->request();
    if (!req) return;  // nothing asked of the camera (a scripted drive takes its own snapshots)
    hal::FrameView f;
    const hal::Status st = x.camera.acquire(f, 0);
    if (st != hal::Status::ok) return;  // no frame yet; the parent watches how long (camera_stalled)
    x.last_frame_ms = now_us / 1000;
    {
      float exposure_ms = 0;
      x.vision->process(f, *req, x.result, exposure_ms);
      x.fresh = true;
      if (x.seen.size() < x.seen.capacity()) x.seen.push_back(x.result);
      if (exposure_ms > 0) (void)x.camera.set_exposure(exposure_ms);
      if (x.dump_frame >= 0 && f.sequence == static_cast<std::uint32_t>(x.dump_frame)) {
        // A maintainer's look at one frame the detectors saw (GUIDEDOG_DUMP_FRAME=N; off on the street).
        const std::string path = (std::filesystem::path(x.o.out_dir) / ("frame_" + std::to_string(x.dump_frame) + ".png")).string();
        std::fprintf(stderr, "guidedog: frame %d written to %s%s\n", x.dump_frame, path.c_str(), save_frame(f, path) ? "" : " FAILED");
      }
      if (req->snapshot_name) {
        const std::string path = (std::filesystem::path(x.o.out_dir) / (std::string(req->snapshot_name) + ".png")).string();
        std::printf("teach: snapshot %s%s\n", path.c_str(), save_frame(f, path) ? "" : " FAILED");
        ++x.snapshots;
      }
    }
    x.camera.release(f);
  }

  static void task_control(void* c, std::int64_t now_us) {
    Dog& x = *static_cast<Dog*>(c);
    const std::int64_t now_ms = now_us / 1000;
    const hal::BaseState& st = x.link.state();
    if (x.teacher && x.console.open()) x.console_poll();
    mission::HealthInputs in;
    in.now_ms = now_ms;
    in.stop_down = x.stop_down;
    x.stop_down = false;
    in.link_connected = st.connected;
    in.last_sip_ms = st.last_sip_us / 1000;
    in.last_frame_ms = x.last_frame_ms;
    in.battery_v = st.battery_v;
    if (x.sm->state() == mission::State::idle) {
      if (!st.connected) {
        x.link.set_velocity(0, 0);
        return;
      }
      x.link.set_velocity(0, 0);
      if (x.connected_ms < 0) {
        x.connected_ms = now_ms;
        x.last_frame_ms = now_ms;
        if (!x.o.quiet || x.exec)
          std::printf("  %7.2f s  base connected (%u SIPs so far)%s\n", now_ms * 1e-3, st.sips, x.exec ? ", start pose confirmed, starting" : "");
        if (x.repeat) x.select_route(x.selected >= 0 ? x.selected : 0, now_ms);
        if (x.exec) x.cues.play(mission::Cue::starting, now_ms);
      }
      if (x.exec && now_ms - x.connected_ms >= 1300) x.sm->fire(mission::Trigger::go, now_ms);
      if (x.teacher) {
        if (x.teacher->saved()) { x.finished = true; return; }
        x.sm->fire(mission::Trigger::teach, now_ms);  // `guidedog teach` is the trainer mode (and back after a safe stop)
      } else if (x.repeat && x.repeat->underway()) {
        // Back in idle after a safe stop in the middle of the route: the go the user gave (clearing the
        // fault) goes on from where the dog stands, after the starting cue.
        if (x.go_pressed && x.resume_at_ms < 0) {
          x.resume_at_ms = now_ms + 1300;
          x.cues.play(mission::Cue::starting, now_ms);
          const mission::Pose2 e = x.repeat->estimate(x.odometry());
          std::printf("  %7.2f s  going on from (%.2f, %.2f) after the safe stop\n", now_ms * 1e-3, e.x_m, e.y_m);
          std::fflush(stdout);
        }
        x.go_pressed = false;
        if (x.resume_at_ms >= 0 && now_ms >= x.resume_at_ms) {
          x.resume_at_ms = -1;
          const mission::MissionTick t = x.repeat->resume(now_ms);
          x.sm->fire(mission::Trigger::go, now_ms);
          if (t.fire) x.sm->fire(t.trigger, now_ms);
        }
      } else if (x.repeat && x.selected >= 0) {
        // Nothing moves until the start pose is confirmed; then the starting cue, and the first move after it.
        const mission::MissionTick t = x.repeat->update(now_ms, x.odometry(), x.take_fresh());
        if (t.cue != mission::Cue::none) x.cues.play(t.cue, now_ms);
        if (x.repeat->start_confirmed() && x.start_cue_ms < 0) {
          x.start_cue_ms = now_ms;
          x.cues.play(mission::Cue::starting, now_ms);
          if (!x.o.quiet) std::printf("  %7.2f s  start pose confirmed (curb where the route starts); starting\n", now_ms * 1e-3);
        }
        if (x.start_cue_ms >= 0 && now_ms - x.start_cue_ms >= 1300 && (x.o.auto_go || x.go_pressed)) {
          x.repeat->go(now_ms);
          x.sm->fire(mission::Trigger::go, now_ms);
          x.go_pressed = false;
        }
      }
    }
    x.sm->tick(in);
    if (st.connected && (x.tick++ % 2) == 0) {
      const mission::Pose2 odo = x.odometry();
      if (x.track.size() < x.track.capacity()) x.track.push_back({now_ms, odo, x.repeat ? x.repeat->estimate(odo) : odo});
      if (x.board_track.size() < x.board_track.capacity()) x.board_track.push_back({now_us, st.odometry});
    }
    if (x.repeat && !x.o.quiet && now_ms - x.last_print_ms >= 10000 && x.sm->state() != mission::State::idle && x.sm->state() != mission::State::learn) {
      x.last_print_ms = now_ms;
      const mission::Pose2 e = x.repeat->estimate(x.odometry());
      std::printf("  %7.2f s  %-9s %-16s estimate (%6.2f, %6.2f, %6.1f deg)  fixes %d  avoided %d\n", now_ms * 1e-3, mission::to_string(x.sm->state()),
                  mission::to_string(x.repeat->phase()), e.x_m, e.y_m, e.heading_rad / kDeg, x.repeat->stats().landmark_fixes,
                  x.repeat->stats().obstacles_avoided);
      std::fflush(stdout);
    }
    // The run ends once the cue has had its time and the base is at rest (or 4 s later at most).
    const bool at_rest = std::abs(st.left_vel_m_s) < 0.02 && std::abs(st.right_vel_m_s) < 0.02;
    if (x.finish_at_ms >= 0 && now_ms >= x.finish_at_ms && (at_rest || !st.connected || now_ms >= x.finish_at_ms + 4000)) x.finished = true;
  }
};

nlohmann::json pose_json(const mission::Pose2& p) { return {p.x_m, p.y_m, p.heading_rad}; }

}  // namespace

int run_dog(const DogOptions& o) {
  namespace fs = std::filesystem;
  using Mode = DogOptions::Mode;
  // ---- start-up: files, tables, buffers; everything the loop uses is made here ----
  std::optional<DrivePlan> plan;
  if (o.mode == Mode::scripted) plan = load_drive_plan(o.plan);
  mission::TeachPlan teach_plan;
  if (o.mode == Mode::teach && !o.console) {
    std::string why;
    if (!mission::parse_teach_plan(read_text(o.teach_plan), teach_plan, why)) throw std::runtime_error(o.teach_plan + ": " + why);
  }
  std::vector<std::unique_ptr<mission::Route>> routes;
  std::vector<std::string> route_names;
  if (o.mode == Mode::repeat) {
    const std::vector<std::string> names = o.route.empty() ? mission::list_routes(o.state_dir) : std::vector<std::string>{o.route};
    for (const std::string& n : names) {
      auto r = std::make_unique<mission::Route>();
      const mission::RouteStatus st = mission::load_route_or_previous(mission::route_path(o.state_dir, n), *r);
      if (!st.ok) {
        std::fprintf(stderr, "guidedog: %s\n", st.reason.c_str());
        continue;
      }
      if (!st.reason.empty()) std::fprintf(stderr, "guidedog: %s\n", st.reason.c_str());
      routes.push_back(std::move(r));
      route_names.push_back(n);
    }
    if (routes.empty()) {
      // A dog fresh from flashing has no route yet: that is nothing to do (info), not a fault; routes that
      // exist but were all refused are a fault (their reasons went to stderr above).
      std::FILE* to = names.empty() ? stdout : stderr;
      std::fprintf(to, "guidedog: no %s route to repeat in %s/routes (teach one first: guidedog teach)\n", names.empty() ? "taught" : "usable",
                   o.state_dir.c_str());
      return 6;
    }
  }
  std::unique_ptr<vision::PanoCalibration> cal;
  if (o.mode != Mode::scripted || !o.calibration.empty()) {
    const std::string path = o.calibration.empty() ? o.state_dir + "/calibration.json" : o.calibration;
    cal = std::make_unique<vision::PanoCalibration>();
    const vision::FileStatus st = vision::load_calibration_or_previous(path, *cal);
    if (!st.ok) throw std::runtime_error("no usable calibration (" + st.reason + "); calibrate first (guidedog pano-calibrate, or sim-calibrate on the simulated dog)");
    if (!st.reason.empty()) std::fprintf(stderr, "guidedog: %s\n", st.reason.c_str());
  }
  std::unique_ptr<hal::Board> board = hal::Board::create(o.board);
  fs::create_directories(o.out_dir);
  hal::Clock& clock = board->clock();
  hal::Camera& camera = board->camera();
  if (cal && (cal->width_px != camera.width_px() || cal->height_px != camera.height_px()))
    throw std::runtime_error("the calibration is for " + std::to_string(cal->width_px) + "x" + std::to_string(cal->height_px) + " but the camera gives " +
                             std::to_string(camera.width_px()) + "x" + std::to_string(camera.height_px()));
  auto route = std::make_unique<mission::Route>();  // teaching builds it here
  int curb_side = +1;
  if (o.mode == Mode::repeat) curb_side = routes.front()->curb_side;
  if (o.mode == Mode::teach)
    for (const auto& c : teach_plan)
      if (c.verb == mission::TeachVerb::curb_side) curb_side = std::strcmp(c.text.data(), "left") == 0 ? +1 : -1;
  std::unique_ptr<Perception> vision;
  if (cal) {
    vision = std::make_unique<Perception>(*cal, curb_side, camera.exposure_range());
    std::printf("guidedog: calibration %dx%d (centre %.2f, %.2f), per-pixel table built\n", cal->width_px, cal->height_px, cal->center_col_px,
                cal->center_row_px);
  }
  // The board's speed limits bound the base link itself (a safety net under the guidance) and the guidance.
  const hal::DeviceLimits lim = board->limits();
  hal::ArcosLinkConfig link_cfg;
  if (lim.max_speed_m_s > 0) link_cfg.max_vel_m_s = std::min(link_cfg.max_vel_m_s, lim.max_speed_m_s);
  if (lim.max_turn_rad_s > 0) link_cfg.max_rotvel_rad_s = std::min(link_cfg.max_rotvel_rad_s, lim.max_turn_rad_s);
  hal::ArcosBaseLink link(board->base_serial(), link_cfg);
  if (camera.start() != hal::Status::ok) throw std::runtime_error("camera failed to start");

  std::vector<TrackRow> track;
  track.reserve(static_cast<std::size_t>(o.max_time_s * o.tick_hz / 2) + 16);
  std::vector<hal::TrackPoint> board_track;
  board_track.reserve(track.capacity());
  std::vector<mission::PerceptionResult> seen;
  seen.reserve(track.capacity());
  Dog dog(o, clock, camera, board->handle(), link, track, board_track, seen);
  std::optional<PlanExecutor> exec;
  if (plan) {
    exec.emplace(*plan);
    dog.exec = &*exec;
  }
  auto bound = [&lim](mission::SteerParams& sp) {
    if (lim.max_speed_m_s > 0) { sp.cruise_m_s = std::min(sp.cruise_m_s, lim.max_speed_m_s); sp.slow_m_s = std::min(sp.slow_m_s, lim.max_speed_m_s); }
    if (lim.max_turn_rad_s > 0) sp.max_w_rad_s = std::min(sp.max_w_rad_s, lim.max_turn_rad_s);
  };
  mission::TeachConfig tcfg;
  bound(tcfg.steer);
  mission::Teacher teacher(tcfg, cal.get());
  mission::RepeatConfig rcfg;
  bound(rcfg.steer);
  rcfg.use_landmarks = !o.no_landmarks;
  mission::Repeat repeat(rcfg);
  if (o.mode == Mode::teach) {
    teacher.begin(*route, clock.now_us() / 1000);
    for (const auto& c : teach_plan) (void)teacher.push(c);
    dog.teacher = &teacher;
    dog.taught = route.get();
    if (o.console) dog.console.use_stdin();
  }
  if (o.mode == Mode::repeat) {
    dog.repeat = &repeat;
    if (!o.console_socket.empty()) {
      dog.trainer = &teacher;
      dog.trainer_route = dog.taught = route.get();
    }
    dog.routes = &routes;
    dog.route_names = &route_names;
  }
  dog.vision = vision.get();
  std::array<mission::StateBehaviour*, mission::kStateCount> behaviours{};
  behaviours[static_cast<int>(mission::State::learn)] = &dog.learn;
  behaviours[static_cast<int>(mission::State::navigate)] = &dog.nav;
  behaviours[static_cast<int>(mission::State::avoid)] = &dog.nav;
  behaviours[static_cast<int>(mission::State::localize)] = &dog.nav;
  behaviours[static_cast<int>(mission::State::paused)] = &dog.paused;
  behaviours[static_cast<int>(mission::State::safe_stop)] = &dog.safe;
  behaviours[static_cast<int>(mission::State::arrived)] = &dog.arrived;
  mission::StateMachine sm(behaviours);
  dog.sm = &sm;
  // The loop as data: link, handle and control at the control rate, vision at the vision rate (each run
  // takes the newest frame); budgets are what the board allows at 20 Hz.
  const std::int64_t period_us = static_cast<std::int64_t>(1e6 / o.tick_hz);
  const std::int64_t vision_us = period_us * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(o.tick_hz / o.vision_hz)));
  const std::int64_t watchdog_us = period_us * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(o.tick_hz)));  // 1 Hz
  const std::array<TaskSpec, 5> tasks{{
      {"link", period_us, 2000, &Dog::task_link, &dog},
      {"handle", period_us, 1000, &Dog::task_handle, &dog},
      {"vision", vision_us, 40000, &Dog::task_vision, &dog},
      {"control", period_us, 5000, &Dog::task_control, &dog},
      {"watchdog", watchdog_us, 500, &Dog::task_watchdog, &dog},
  }};
  g_board = board.get();
  TaskLoop<5> loop(clock, tasks, period_us, &work_us);
  const std::int64_t t_end = clock.now_us() + static_cast<std::int64_t>(o.max_time_s * 1e6);
  const char* mode = o.mode == Mode::teach ? "teach" : o.mode == Mode::repeat ? "repeat" : "scripted drive";
  std::printf("guidedog: board %s, %s, output %s\n", board->name(), mode, o.out_dir.c_str());
  std::fflush(stdout);
  struct sigaction sa {};
  sa.sa_handler = &on_terminate;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_term {}, old_int {};
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGINT, &sa, &old_int);
  g_terminate = 0;
  sm.start(clock.now_us() / 1000);
  (void)dog.notifier.ready();
  if (o.on_loop_start) o.on_loop_start();
  loop.start();
  // ---- the loop ----
  while (!dog.finished && !g_terminate && clock.now_us() < t_end) loop.tick();
  if (o.on_loop_end) o.on_loop_end();
  const bool terminated = g_terminate != 0;
  (void)dog.notifier.stopping();
  if (terminated) std::printf("guidedog: %s: stopping the base, then the files\n", "terminated by a signal");
  g_board = nullptr;
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGINT, &old_int, nullptr);
  // ---- shutdown: stop the base first, then the files ----
  // CLOSE on a moving Pioneer halts it at once, a jolt in the user's hand: decelerate first and wait for
  // two SIPs in a row that report both wheels below 5 mm/s (0.5 m/s at ARCOS's 0.3 m/s^2 takes 1.7 s),
  // at most 3 s and at least 10 periods so the STOP is sent even to a base already at rest.
  link.stop();
  const std::int64_t stop_start_us = clock.now_us();
  std::int64_t deadline = stop_start_us;
  std::uint32_t last_sip = link.state().sips;
  int still_sips = 0;
  for (int i = 0; clock.now_us() - stop_start_us < 3000000; ++i) {
    deadline += period_us;
    clock.sleep_until(deadline);
    link.poll(clock.now_us());
    const hal::BaseState& st = link.state();
    if (!st.connected) break;  // the link is gone: nothing left to wait for
    if (st.sips != last_sip) {
      last_sip = st.sips;
      const bool still = std::abs(st.left_vel_m_s) < 0.005 && std::abs(st.right_vel_m_s) < 0.005;
      still_sips = still ? still_sips + 1 : 0;
    }
    if (i >= 9 && still_sips >= 2) break;
  }
  if (link.state().connected && still_sips < 2) std::fprintf(stderr, "guidedog: the base did not report rest within 3 s of STOP; closing the link halts it\n");
  link.disconnect();
  clock.sleep_until(clock.now_us() + 200000);

  int rc = 0;
  const bool fault = sm.fault() != mission::Fault::none;
  nlohmann::json j;
  j["mode"] = o.mode == Mode::teach ? "teach" : o.mode == Mode::repeat ? "repeat" : "scripted";
  j["final_state"] = mission::to_string(sm.state());
  j["fault"] = mission::to_string(sm.fault());
  j["time_s"] = clock.now_us() * 1e-6;
  j["terminated"] = terminated;
  j["loop"] = {{"ticks", loop.ticks()}, {"late_ticks", loop.late_ticks()}, {"overruns", loop.overruns()}, {"worst_cycle_ms", loop.worst_cycle_us() / 1000.0}};
  for (std::size_t i = 0; i < tasks.size(); ++i)
    j["loop"]["tasks"][tasks[i].name] = {{"runs", loop.stats(i).runs}, {"overruns", loop.stats(i).overruns}, {"worst_ms", loop.stats(i).worst_us / 1000.0},
                                         {"budget_ms", tasks[i].budget_us / 1000.0}};
  const auto& lc = link.counters();
  j["link"] = {{"sips", link.state().sips}, {"bad_packets", lc.bad_packets}, {"link_losses", lc.link_losses}, {"write_faults", lc.write_faults},
               {"reconnects", lc.reconnects}, {"odometry_resets", lc.odometry_resets}};
  j["safe_stops"] = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(dog.safe_stop_count, dog.safe_stops.size()); ++i) {
    const Dog::SafeStopRecord& r = dog.safe_stops[i];
    auto t = [](std::int64_t ms) { return ms < 0 ? nlohmann::json(nullptr) : nlohmann::json(ms * 1e-3); };
    j["safe_stops"].push_back({{"fault", mission::to_string(r.fault)}, {"t_s", t(r.stop_ms)}, {"gone_t_s", t(r.gone_ms)}, {"go_t_s", t(r.go_ms)}});
  }
  j["safe_stop_count"] = dog.safe_stop_count;
  if (vision) {
    const PerceptionCounters& pc = vision->counters();
    j["vision"] = {{"frames", pc.frames}, {"curb_found", pc.curb_found}, {"obstacle_found", pc.obstacle_found}, {"landmark_looks", pc.landmark_looks},
                   {"landmark_found", pc.landmark_found}, {"exposure_changes", pc.exposure_changes}, {"exposure_gave_up", pc.exposure_gave_up}};
  }
  const mission::MissionLog* log = nullptr;
  const bool taught_in_trainer_mode = o.mode == Mode::repeat && dog.trainer_mode && teacher.saved();
  if (o.mode == Mode::teach || taught_in_trainer_mode) {
    log = &teacher.log();
    const mission::TeachStats& ts = teacher.stats();
    j["teach"] = {{"nodes", route->nodes.size()}, {"landmarks", ts.landmarks}, {"fixed_obstacles", ts.fixed_obstacles}, {"curb_nodes", ts.curb_nodes},
                  {"errors", ts.errors}, {"curb_detections", ts.curb_detections}, {"curb_rejected", ts.curb_rejected}, {"saved", teacher.saved()}};
    if (teacher.saved()) {
      // Saved after the loop: the file is written atomically, the previous version kept.
      const std::string path = mission::route_path(o.state_dir, route->name_str());
      const mission::RouteStatus st = mission::save_route(path, *route);
      j["route_file"] = path;
      if (!st.ok) {
        std::fprintf(stderr, "guidedog: %s\n", st.reason.c_str());
        rc = 5;
      } else {
        std::printf("guidedog teach: saved %s (%zu nodes, %d landmarks, %d fixed obstacles)\n", path.c_str(), route->nodes.size(), ts.landmarks, ts.fixed_obstacles);
      }
      if (ts.errors) rc = 5;
    } else {
      rc = fault ? 4 : 3;
    }
  }
  if (o.mode == Mode::repeat && !taught_in_trainer_mode) {
    log = &repeat.log();
    const mission::RepeatStats& rs = repeat.stats();
    j["route"] = dog.selected >= 0 ? route_names[static_cast<std::size_t>(dog.selected)] : "";
    j["route_file"] = dog.selected >= 0 ? mission::route_path(o.state_dir, route_names[static_cast<std::size_t>(dog.selected)]) : "";
    j["use_landmarks"] = !o.no_landmarks;
    j["repeat"] = {{"landmark_fixes", rs.landmark_fixes}, {"landmarks_missed", rs.landmarks_missed}, {"landmark_rejected", rs.landmark_rejected},
                   {"obstacles_avoided", rs.obstacles_avoided}, {"blocked", rs.blocked}, {"moving_waits", rs.moving_waits}, {"near_stops", rs.near_stops}, {"near_touches", rs.near_touches}, {"close_waits", rs.close_waits}, {"bumps", rs.bumps}, {"curb_fixes", rs.curb_fixes},
                   {"curb_rejected", rs.curb_rejected}, {"curb_reacquired", rs.curb_reacquired}, {"curb_calibrations", rs.curb_calibrations}, {"waypoints", repeat.waypoint_count()},
                   {"phase", mission::to_string(repeat.phase())}};
    rc = fault ? 4 : sm.state() == mission::State::arrived ? 0 : 3;
  }
  if (o.mode == Mode::scripted) rc = fault ? 4 : (dog.finished && sm.state() == mission::State::arrived) ? 0 : 3;
  if (terminated && !fault && o.mode != Mode::teach) rc = 0;  // a stop the service manager asked for is a clean exit
  if (taught_in_trainer_mode && rc == 0) rc = 8;  // the service restarts on it and repeats the new route
  if (dog.trainer_moved && !fault) rc = 9;       // ... and starts over on this one
  if (log) {
    nlohmann::json ev = nlohmann::json::array();
    for (const mission::MissionEvent& e : log->events) {
      ev.push_back({{"kind", mission::to_string(e.kind)}, {"t_s", e.t_ms * 1e-3}, {"before", pose_json(e.before)}, {"after", pose_json(e.after)},
                    {"point", {e.point.x, e.point.y}}, {"node", e.node}});
      if (e.kind == mission::EventKind::blocked) {  // why no way around, per side (the engineer's question at a wait)
        ev.back()["refused_away"] = mission::to_string(static_cast<mission::DetourRefusal>(e.refused_away));
        ev.back()["refused_curb_side"] = mission::to_string(static_cast<mission::DetourRefusal>(e.refused_curb_side));
      }
    }
    j["events"] = ev;
    j["events_dropped"] = log->dropped;
  }
  {
    nlohmann::json l = j["loop"];
    l["final_state"] = j["final_state"];
    l["fault"] = j["fault"];
    std::ofstream f(fs::path(o.out_dir) / "loop.json");
    f << l.dump(2) << "\n";
  }
  {
    std::ofstream f(fs::path(o.out_dir) / "mission.json");
    f << j.dump(1) << "\n";
  }
  {
    std::ofstream f(fs::path(o.out_dir) / "track.csv");
    f << "t_s,odo_x_m,odo_y_m,odo_heading_rad,est_x_m,est_y_m,est_heading_rad\n";
    for (const TrackRow& r : track)
      f << r.t_ms * 1e-3 << ',' << r.odo.x_m << ',' << r.odo.y_m << ',' << r.odo.heading_rad << ',' << r.est.x_m << ',' << r.est.y_m << ','
        << r.est.heading_rad << '\n';
  }
  {
    // What the detectors reported, frame by frame (vehicle frame, m): the maintainer's view of why the
    // dog did what it did.
    std::ofstream f(fs::path(o.out_dir) / "perception.csv");
    f << "t_s,frame,exposure_ms,window_intensity,exposure_settled,curb_found,curb_heading_deg,curb_distance_m,obstacle_found,obstacle_x_m,"
         "obstacle_y_m,obstacle_left_y_m,obstacle_right_y_m,landmark_found,landmark_x_m,landmark_y_m,landmark_reason,"
         "obstacle_seed_px,obstacle_standing_px,obstacle_edge_px\n";
    for (const mission::PerceptionResult& r : seen)
      f << r.t_ms * 1e-3 << ',' << r.frame << ',' << r.exposure_ms << ',' << r.window_intensity << ',' << r.exposure_settled << ',' << r.curb_found << ','
        << r.curb_heading_rad / kDeg << ',' << r.curb_distance_m << ',' << r.obstacle_found << ',' << r.obstacle_v.x << ',' << r.obstacle_v.y << ','
        << r.obstacle_left_v.y << ',' << r.obstacle_right_v.y << ',' << r.landmark_found << ',' << r.landmark_v.x << ',' << r.landmark_v.y << ','
        << (r.landmark_reason ? r.landmark_reason : "") << ',' << r.obstacle_seed_px << ',' << r.obstacle_standing_px << ',' << r.obstacle_edge_px << '\n';
  }
  board->write_report(o.out_dir, board_track);
  std::printf("guidedog: %s ended in state %s%s%s after %.1f s; loop %lld ticks, %ld late, %ld overruns, worst cycle %.2f ms\n", mode,
              mission::to_string(sm.state()), fault ? ", fault: " : "", fault ? mission::to_string(sm.fault()) : "", clock.now_us() * 1e-6,
              static_cast<long long>(loop.ticks()), loop.late_ticks(), loop.overruns(), loop.worst_cycle_us() / 1000.0);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    std::printf("guidedog: task %-8s %6ld runs, %ld over its %.1f ms budget, worst %.2f ms\n", tasks[i].name, loop.stats(i).runs, loop.stats(i).overruns,
                tasks[i].budget_us / 1000.0, loop.stats(i).worst_us / 1000.0);
  if (o.mode == Mode::repeat) {
    const mission::RepeatStats& rs = repeat.stats();
    std::printf("guidedog repeat: %d landmark fixes, %d missed, %d obstacles avoided, %d blocked, %d curb fixes (%d refused)\n", rs.landmark_fixes,
                rs.landmarks_missed, rs.obstacles_avoided, rs.blocked, rs.curb_fixes, rs.curb_rejected);
  }
  if (o.mode == Mode::scripted) std::printf("guidedog: %d snapshots\n", dog.snapshots);
  std::printf("guidedog: wrote %s/mission.json, track.csv, perception.csv, truth.csv, map.png\n", o.out_dir.c_str());
  return rc;
}

}  // namespace gd::firmware
