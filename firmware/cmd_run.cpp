// `guidedog run` (repeat a taught route, or a scripted commissioning drive) and `guidedog teach` (the
// trainer teaches a route from a plan file or the console): options in, run_dog() does the work.
#include <memory>
#include <string>

#include "commands.hpp"
#include "dog.hpp"

namespace gd::firmware {
namespace {

void add_board_options(CLI::App* sub, DogOptions& o) {
  sub->add_option("--scene", o.board.scene, "sim: scene name (default, calibration, stress) or path")->capture_default_str();
  sub->add_option("--variant", o.board.variant, "sim: a seeded variation of the scene's world (0: the scene as written)")->capture_default_str();
  sub->add_flag("--no-dynamic", o.board.no_dynamic, "sim: without the scene's pedestrians and boxes (a clear day for teaching)");
  sub->add_option("--width", o.board.width_px, "camera width in pixels (height = 3/4)")->capture_default_str();
  sub->add_option("--mount-height", o.board.mount_height_m, "sim: height of Mirror A's focus above the ground, m")->capture_default_str();
  sub->add_option("--slant", o.board.slant_deg, "sim: slant of the optical axis, deg")->capture_default_str();
  sub->add_option("--exposure-latency", o.board.exposure_latency_frames, "sim: frames until a new exposure shows")->capture_default_str();
  sub->add_option("--seed", o.board.seed, "sim: random seed (0 = the scene's)")->capture_default_str();
  sub->add_option("--odometry-scale", o.board.odometry_error_scale, "sim: multiply the scene's odometry errors")->capture_default_str();
  sub->add_flag("--realtime", o.board.realtime, "sim: run on the wall clock instead of the stepped clock");
  sub->add_option("--press", o.board.presses, "sim: the user's button presses, e.g. stop@20.5 or go@3,select@9:2500 (s, hold ms)");
  sub->add_option("--unplug", o.board.unplug, "sim: pull a device and put it back, e.g. camera@30:5,serial@60:4 (at s, away s)");
  sub->add_option("--config", o.board.config_path, "linux board: the device configuration (default /etc/guidedog/device.yaml)");
  sub->add_option("--state-dir", o.state_dir, "the dog's state: routes/ and calibration.json (default: the board's: sim ./state, linux the configuration's)");
  sub->add_option("--calibration", o.calibration, "pano calibration file (default STATE_DIR/calibration.json; falls back to FILE.prev)");
  sub->add_option("--out", o.out_dir, "output folder for logs, images and the map")->capture_default_str();
  sub->add_option("--max-time", o.max_time_s, "stop after this many seconds")->capture_default_str();
  sub->add_flag("--quiet", o.quiet, "less progress output");
}

}  // namespace

CommandFn add_run_command(CLI::App& app) {
  auto opt = std::make_shared<DogOptions>();
  opt->state_dir.clear();  // the board's default unless --state-dir
  CLI::App* sub = app.add_subcommand("run", "Run the firmware on the board (default: the simulated guide dog): repeat a taught route");
  add_board_options(sub, *opt);
  sub->add_option("--route", opt->route, "the route to repeat (default: the first in STATE_DIR/routes; the select button steps through them)");
  sub->add_option("--plan", opt->plan, "instead of a route: a scripted drive plan (YAML) on odometry alone (commissioning)");
  sub->add_flag("--auto-go", opt->auto_go, "go by itself once the start pose is confirmed (else the go button)");
  sub->add_flag("--no-landmarks", opt->no_landmarks, "no position fixes from landmarks (to compare)");
  return [opt]() {
    if (opt->state_dir.empty()) opt->state_dir = hal::Board::default_state_dir(opt->board);
    opt->mode = opt->plan.empty() ? DogOptions::Mode::repeat : DogOptions::Mode::scripted;
    return run_dog(*opt);
  };
}

CommandFn add_teach_command(CLI::App& app) {
  auto opt = std::make_shared<DogOptions>();
  opt->state_dir.clear();  // the board's default unless --state-dir
  opt->out_dir = "out/teach";
  CLI::App* sub = app.add_subcommand("teach", "Teach a route: the trainer's verbs from a plan file or the console (`help` lists them)");
  add_board_options(sub, *opt);
  sub->add_option("--plan", opt->teach_plan, "teach plan file (guidedog_teach 1, one verb per line)");
  sub->add_flag("--console", opt->console, "read the verbs from standard input (the trainer over ssh)");
  return [opt, sub]() {
    if (opt->teach_plan.empty() == !opt->console) throw CLI::ValidationError("teach", "give --plan FILE or --console");
    if (opt->state_dir.empty()) opt->state_dir = hal::Board::default_state_dir(opt->board);
    (void)sub;
    opt->mode = DogOptions::Mode::teach;
    return run_dog(*opt);
  };
}

}  // namespace gd::firmware
