// `guidedog run` (repeat a taught route, or a scripted commissioning drive) and `guidedog teach` (the
// trainer teaches a route from a plan file or the console): options in, run_dog() does the work.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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
  sub->add_option("--wheel-scale", o.board.wheel_scale, "sim: both wheels' true diameter over the nominal (a tyre's pressure or load on the day), 0.9..1.1")->capture_default_str();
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
  sub->add_option("--console-socket", opt->console_socket,
                  "the trainer mode (a long press of select) listens here for `guidedog console` (default OUT/console.sock)");
  return [opt]() {
    if (opt->state_dir.empty()) opt->state_dir = hal::Board::default_state_dir(opt->board);
    if (opt->console_socket.empty()) opt->console_socket = opt->out_dir + "/console.sock";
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

namespace {
// The trainer's end of the console: standard input to the firmware's socket, its replies to standard
// output, until the firmware ends the trainer mode (it closes the socket). After the end of standard
// input (a plan piped in) it waits for the teaching to finish.
int run_console(const std::string& path) {
  sockaddr_un a{};
  if (path.size() >= sizeof(a.sun_path)) {
    std::fprintf(stderr, "guidedog console: the socket path is longer than %zu characters\n", sizeof(a.sun_path) - 1);
    return 2;
  }
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    std::fprintf(stderr, "guidedog console: no trainer mode at %s (%s): hold select on the handle for 2 s while the dog waits\n", path.c_str(),
                 std::strerror(errno));
    if (fd >= 0) ::close(fd);
    return 2;
  }
  bool stdin_open = true;
  char buf[4096];
  for (;;) {
    pollfd p[2] = {{fd, POLLIN, 0}, {0, static_cast<short>(stdin_open ? POLLIN : 0), 0}};
    if (::poll(p, stdin_open ? 2 : 1, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (p[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = ::read(fd, buf, sizeof(buf));
      if (n <= 0) break;  // the firmware ended the trainer mode
      std::fwrite(buf, 1, static_cast<std::size_t>(n), stdout);
      std::fflush(stdout);
    }
    if (stdin_open && (p[1].revents & (POLLIN | POLLHUP))) {
      const ssize_t n = ::read(0, buf, sizeof(buf));
      if (n <= 0) {
        stdin_open = false;
        continue;
      }
      for (ssize_t off = 0; off < n;) {
        const ssize_t w = ::send(fd, buf + off, static_cast<std::size_t>(n - off), MSG_NOSIGNAL);
        if (w <= 0) {
          std::fprintf(stderr, "guidedog console: the firmware closed the console\n");
          ::close(fd);
          return 1;
        }
        off += w;
      }
    }
  }
  ::close(fd);
  return 0;
}
}  // namespace

void add_console_command(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out) {
  auto path = std::make_shared<std::string>("/run/guidedog/console.sock");
  CLI::App* sub = app.add_subcommand("console", "The trainer's console to the running firmware's trainer mode (teach verbs; help lists them)");
  sub->add_option("--socket", *path, "the firmware's console socket")->capture_default_str();
  out.emplace_back(sub, [path]() { return run_console(*path); });
}

}  // namespace gd::firmware
