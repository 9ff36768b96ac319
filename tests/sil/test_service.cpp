// The service: flash.sh --root installs the tree a dog needs, the systemd unit passes systemd-analyze
// verify, the firmware tells systemd it is ready, pings the watchdog from its loop and says it is stopping,
// and SIGTERM stops the base before anything else.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../test_files.hpp"
#include "mission/route_file.hpp"

namespace gd {
namespace {
namespace fs = std::filesystem;

const std::string kBin = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog";
const std::string kSrc = GUIDEDOG_SOURCE_DIR;
const std::string kPlan = kSrc + "/hal/sim/scenes/default.plan.yaml --no-dynamic --odometry-scale 0.02 --width 160";

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Service, FlashRootInstallsTheTreeFileByFile) {
  const fs::path root = test::temp_path("gd_flash_root");
  fs::remove_all(root);
  ASSERT_EQ(sh("GUIDEDOG_BIN=" + kBin + " " + kSrc + "/flash.sh --root " + root.string() + " > /dev/null"), 0);
  struct Want { const char* path; unsigned mode; };
  for (const Want& w : {Want{"usr/bin/guidedog", 0755}, Want{"lib/systemd/system/guidedog.service", 0644}, Want{"etc/guidedog/device.yaml", 0644},
                        Want{"usr/lib/sysusers.d/guidedog.conf", 0644}, Want{"usr/lib/udev/rules.d/60-guidedog-gpio.rules", 0644}, Want{"usr/share/guidedog/scenes/default.yaml", 0644},
                        Want{"usr/share/guidedog/scenes/calibration.yaml", 0644}, Want{"usr/share/doc/guidedog/README.md", 0644}}) {
    struct stat st {};
    ASSERT_EQ(::stat((root / w.path).c_str(), &st), 0) << w.path;
    EXPECT_EQ(st.st_mode & 0777, w.mode) << w.path;
  }
  EXPECT_EQ(test::slurp((root / "usr/bin/guidedog").string()), test::slurp(kBin));
  // Enabled at boot.
  EXPECT_EQ(fs::read_symlink(root / "etc/systemd/system/multi-user.target.wants/guidedog.service"), "/lib/systemd/system/guidedog.service");
  // The installed configuration is one the firmware accepts.
  EXPECT_EQ(sh(kBin + " check-config " + (root / "etc/guidedog/device.yaml").string() + " > /dev/null"), 0);
  // The firmware's user comes with the groups of its devices (checked with systemd-sysusers where it exists).
  if (sh("command -v systemd-sysusers > /dev/null 2>&1") == 0) {
    const fs::path conf = root / "usr/lib/sysusers.d/guidedog.conf";
    ASSERT_EQ(sh("systemd-sysusers --root=" + root.string() + " " + conf.string() + " > /dev/null 2>&1"), 0);
    EXPECT_NE(test::slurp((root / "etc/passwd").string()).find("guidedog:x:"), std::string::npos);
    const std::string groups = test::slurp((root / "etc/group").string());
    for (const char* g : {"video:x:", "dialout:x:", "gpio:x:"}) {
      const auto at = groups.find(g);
      ASSERT_NE(at, std::string::npos) << g;
      EXPECT_NE(groups.substr(at, groups.find('\n', at) - at).find("guidedog"), std::string::npos) << g;
    }
    fs::remove_all(root / "etc/passwd"), fs::remove_all(root / "etc/group"), fs::remove_all(root / "etc/shadow"), fs::remove_all(root / "etc/gshadow");
  }
  // Nothing of the dog's state is installed (its maps and calibration are never overwritten).
  EXPECT_FALSE(fs::exists(root / "var"));
  const std::string unit = test::slurp((root / "lib/systemd/system/guidedog.service").string());
  for (const char* k : {"Type=notify", "WatchdogSec=", "Restart=on-failure", "User=guidedog", "SupplementaryGroups=video dialout gpio", "NoNewPrivileges=yes",
                        "ProtectSystem=strict", "ProtectHome=yes", "PrivateTmp=yes", "StateDirectory=guidedog", "DevicePolicy=closed",
                        "DeviceAllow=char-video4linux rw", "DeviceAllow=char-gpiochip rw"})
    EXPECT_NE(unit.find(k), std::string::npos) << k;
}

TEST(Service, TheUnitPassesSystemdAnalyzeVerify) {
  if (sh("command -v systemd-analyze > /dev/null 2>&1") != 0) {
    std::fprintf(stderr, "SKIP: systemd-analyze is not installed\n");
    std::exit(77);
  }
  const fs::path dir = test::temp_path("gd_unit_verify");
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The host has no /usr/bin/guidedog: the unit's ExecStart points at this build's binary for the check.
  std::string unit = test::slurp(kSrc + "/hal/linux/systemd/guidedog.service");
  const std::string exec = "ExecStart=/usr/bin/guidedog";
  ASSERT_NE(unit.find(exec), std::string::npos);
  unit.replace(unit.find(exec), exec.size(), "ExecStart=" + kBin);
  { std::ofstream(dir / "guidedog.service") << unit; }
  const std::string err = (dir / "verify.txt").string();
  EXPECT_EQ(sh("systemd-analyze verify " + (dir / "guidedog.service").string() + " > " + err + " 2>&1"), 0);
  EXPECT_EQ(test::slurp(err), "") << test::slurp(err);
  // And the check can fail: a misspelt type is reported.
  std::string bad = unit;
  bad.replace(bad.find("Type=notify"), 11, "Type=notiffy");
  { std::ofstream(dir / "bad.service") << bad; }
  sh("systemd-analyze verify " + (dir / "bad.service").string() + " > " + err + " 2>&1");
  EXPECT_NE(test::slurp(err).find("notiffy"), std::string::npos);
}

TEST(Service, ReadyThenWatchdogPingsFromTheLoopThenStopping) {
  const fs::path dir = test::temp_path("gd_notify");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string sock = (dir / "notify.sock").string();
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, sock.c_str(), sizeof(a.sun_path) - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  // 6 s of the loop on the stepped clock: a watchdog ping every second of it.
  EXPECT_EQ(sh("NOTIFY_SOCKET=" + sock + " " + kBin + " run --plan " + kPlan + " --max-time 6 --out " + (dir / "run").string() + " > /dev/null 2>&1"), 3);
  std::vector<std::string> got;
  char buf[256];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n <= 0) break;
    got.emplace_back(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got.front(), "READY=1");
  EXPECT_EQ(got.back(), "STOPPING=1");
  int pings = 0;
  for (const auto& m : got) pings += m == "WATCHDOG=1";
  EXPECT_GE(pings, 5);
  EXPECT_LE(pings, 7);
}

TEST(Service, SigtermStopsTheBaseAndEndsCleanly) {
  const fs::path dir = test::temp_path("gd_sigterm");
  fs::remove_all(dir);
  const std::string out = (dir / "run").string();
  fs::create_directories(out);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (dir / "log.txt").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    const std::string cmd = "exec " + kBin + " run --realtime --plan " + kPlan + " --out " + out;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Driving: the first move follows the omni_start snapshot (at 1.3 s of the run); then 2.5 s of it. The
  // start-up before the loop takes what the machine gives it, so the line is waited for, not a time.
  bool started = false;
  for (int k = 0; k < 600 && !started; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    started = test::slurp((dir / "log.txt").string()).find("snapshot omni_start") != std::string::npos;
  }
  if (!started) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL() << "no first move within 60 s:\n" << test::slurp((dir / "log.txt").string());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string log = test::slurp((dir / "log.txt").string());
  EXPECT_NE(log.find("terminated by a signal"), std::string::npos) << log;
  EXPECT_NE(test::slurp(out + "/mission.json").find("\"terminated\": true"), std::string::npos);
  // The base was moving and is at rest at the end: the truth's last samples stand still. It came to rest
  // by decelerating (ARCOS's 0.3 m/s^2 takes 0.03 m/s off in a 0.1 s sample), not by the CLOSE that
  // halts it at once: no sample's mean speed drops by more than 0.12 m/s from the one before.
  std::ifstream f(out + "/truth.csv");
  std::string line, last, before;
  std::getline(f, line);
  double max_x = 0, max_drop_m_s = 0, max_v_m_s = 0;
  double prev_t = -1, prev_x = 0, prev_y = 0, prev_v = 0;
  while (std::getline(f, line)) {
    before = last;
    last = line;
    double t, x, y;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &x, &y) != 3) continue;
    max_x = std::max(max_x, x);
    if (prev_t >= 0 && t > prev_t) {
      const double v = std::hypot(x - prev_x, y - prev_y) / (t - prev_t);
      max_drop_m_s = std::max(max_drop_m_s, prev_v - v);
      max_v_m_s = std::max(max_v_m_s, v);
      prev_v = v;
    }
    prev_t = t, prev_x = x, prev_y = y;
  }
  EXPECT_GT(max_x, 0.5);
  EXPECT_GT(max_v_m_s, 0.3);
  EXPECT_LT(max_drop_m_s, 0.12);
  double t1, x1, y1, t2, x2, y2;
  ASSERT_EQ(std::sscanf(before.c_str(), "%lf,%lf,%lf", &t1, &x1, &y1), 3);
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf", &t2, &x2, &y2), 3);
  EXPECT_NEAR(x1, x2, 1e-6);
  EXPECT_NEAR(y1, y2, 1e-6);
}

TEST(Service, StderrLinesGoToTheJournalAtErrorPriority) {
  const fs::path dir = test::temp_path("gd_journal");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string err = (dir / "stderr.txt").string();
  // As systemd does: JOURNAL_STREAM names the device and inode of the stream on stderr.
  const std::string run = kBin + " check-config " + (dir / "missing.yaml").string();
  EXPECT_EQ(sh("touch " + err + " && JOURNAL_STREAM=$(stat -c %d:%i " + err + ") " + run + " 2>> " + err), 2);
  EXPECT_EQ(test::slurp(err).rfind("<3>guidedog: ", 0), 0u) << test::slurp(err);
  // Not the journal (stderr is somewhere else than JOURNAL_STREAM says, or it is unset): no prefix.
  const std::string other = (dir / "other.txt").string();
  EXPECT_EQ(sh("touch " + other + " && JOURNAL_STREAM=$(stat -c %d:%i " + err + ") " + run + " 2> " + other), 2);
  EXPECT_EQ(test::slurp(other).rfind("guidedog: ", 0), 0u) << test::slurp(other);
  EXPECT_EQ(sh(run + " 2> " + other), 2);
  EXPECT_EQ(test::slurp(other).rfind("guidedog: ", 0), 0u) << test::slurp(other);
}

TEST(Service, TheLinuxBoardTakesItsStateDirectoryFromTheConfiguration) {
  const std::string linux_bin = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/linux/guidedog";
  if (!fs::exists(linux_bin)) {
    std::fprintf(stderr, "SKIP: no linux board build here\n");
    std::exit(77);
  }
  const fs::path dir = test::temp_path("gd_linux_state");
  fs::remove_all(dir);
  fs::create_directories(dir / "dogstate/routes");
  std::string cfg = test::slurp(kSrc + "/hal/linux/config/device.yaml");
  cfg.replace(cfg.find("state_dir: /var/lib/guidedog"), 28, "state_dir: " + (dir / "dogstate").string());
  { std::ofstream(dir / "device.yaml") << cfg; }
  const std::string out = (dir / "out.txt").string();
  // No route there yet: the firmware says where it looked (before it opens any device) and exits 6.
  EXPECT_EQ(sh(linux_bin + " run --config " + (dir / "device.yaml").string() + " > " + out + " 2>&1"), 6);
  EXPECT_NE(test::slurp(out).find((dir / "dogstate").string() + "/routes"), std::string::npos) << test::slurp(out);
  // --state-dir still wins.
  EXPECT_EQ(sh(linux_bin + " run --config " + (dir / "device.yaml").string() + " --state-dir " + (dir / "other").string() + " > " + out + " 2>&1"), 6);
  EXPECT_NE(test::slurp(out).find((dir / "other").string() + "/routes"), std::string::npos) << test::slurp(out);
  // A bad configuration is refused with its key before anything else.
  cfg.replace(cfg.find("baud: 9600"), 10, "baud: 1234");
  { std::ofstream(dir / "device.yaml") << cfg; }
  EXPECT_EQ(sh(linux_bin + " run --config " + (dir / "device.yaml").string() + " > " + out + " 2>&1"), 2);
  EXPECT_NE(test::slurp(out).find("base.baud: 1234"), std::string::npos) << test::slurp(out);
}

// The trainer mode inside the running firmware: waiting for go, the user holds select for 2.6 s; the dog
// stays at rest and listens on its console socket; the trainer's `guidedog console` (over ssh) sends
// teach verbs, the same loop teaches them, and `save` ends the run with exit 8 (the unit restarts the
// firmware on it, which then repeats the new route). `abort` ends the trainer mode without saving and
// the dog waits for the user again; a short press of select is a route step, not the trainer mode.
TEST(Service, ALongPressOfSelectIsTheTrainerModeTaughtFromTheConsole) {
  const fs::path dir = test::temp_path("gd_trainer_mode");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string state = (dir / "state").string(), log = (dir / "log.txt").string();
  // A dog with a taught route (the short street at 640x480, to keep it quick).
  ASSERT_EQ(sh(kBin + " sim-calibrate --state-dir " + state + " --width 640 > " + log + " 2>&1"), 0) << test::slurp(log);
  ASSERT_EQ(sh(kBin + " teach-plan --scene short > " + (dir / "plan").string()), 0);
  sh(kBin + " teach --scene short --width 640 --no-dynamic --plan " + (dir / "plan").string() + " --state-dir " + state + " --out " +
     (dir / "teach").string() + " --quiet > " + log + " 2>&1");  // 5 is fine: a landmark it could not learn at this size
  ASSERT_TRUE(fs::exists(dir / "state/routes/short.route.json")) << test::slurp(log);
  const std::string sock = (dir / "console.sock").string(), client = (dir / "client.txt").string();
  const std::string run = kBin + " run --scene short --width 640 --no-dynamic --state-dir " + state + " --out " + (dir / "run").string() +
                          " --console-socket " + sock;
  // The trainer connects once the socket is there (the stepped clock runs ahead of the wall clock).
  auto trainer = [&](const std::string& lines) {
    { std::ofstream(dir / "verbs") << lines; }
    return "(for i in $(seq 100); do [ -S " + sock + " ] && break; sleep 0.1; done; " + kBin + " console --socket " + sock + " < " +
           (dir / "verbs").string() + " > " + client + " 2>&1) & ";
  };
  const std::string verbs = "help\nbogus 1\nroute corner\ncurb left\nsidewalk 2.0\ncurb_colour 1.0\nfollow_curb 3.0\nsave\n";
  EXPECT_EQ(sh(trainer(verbs) + run + " --press select@4:2600 --max-time 600 > " + log + " 2>&1; rc=$?; wait; exit $rc"), 8) << test::slurp(log);
  const std::string out = test::slurp(log), said = test::slurp(client);
  EXPECT_NE(out.find("trainer mode: teaching from the console"), std::string::npos) << out;
  EXPECT_NE(said.find("follow_curb DISTANCE_M"), std::string::npos) << said;  // help
  EXPECT_NE(said.find("unknown verb 'bogus'"), std::string::npos) << said;     // a typo is answered, not fatal
  EXPECT_NE(said.find("curb_following at (3.0"), std::string::npos) << said;   // the follow taught a node 3 m on
  EXPECT_NE(said.find("trainer mode ended"), std::string::npos) << said;
  mission::Route taught;
  const mission::RouteStatus st = mission::load_route((dir / "state/routes/corner.route.json").string(), taught);
  ASSERT_TRUE(st.ok) << st.reason;
  ASSERT_EQ(taught.nodes.size(), 3u);
  EXPECT_NEAR(taught.nodes[1].pose.x_m, 3.0, 0.15);
  EXPECT_TRUE(fs::exists(dir / "state/routes/short.route.json"));  // the other route is still there
  EXPECT_FALSE(fs::exists(sock));                                  // the socket goes with the trainer mode
  // Abort: nothing saved, the dog waits for the user again (the run goes on to its time limit, at rest).
  fs::remove(dir / "state/routes/corner.route.json");
  EXPECT_EQ(sh(trainer("route other\nabort\n") + run + " --press select@4:2600 --max-time 60 > " + log + " 2>&1; rc=$?; wait; exit $rc"), 3) << test::slurp(log);
  EXPECT_NE(test::slurp(log).find("trainer mode ended without saving; waiting for the user"), std::string::npos) << test::slurp(log);
  EXPECT_NE(test::slurp(log).find("travelled 0.0 m"), std::string::npos) << test::slurp(log);
  EXPECT_FALSE(fs::exists(dir / "state/routes/other.route.json"));
  // Abort after the teaching moved the dog: it no longer stands where the route starts, so the run ends
  // with 9 (the unit restarts it to wait for the dog to be put at a start), nothing saved.
  // (abort is taken at once, so the trainer sends it once the follow has taught its node)
  const std::string moved_then_abort = "(for i in $(seq 100); do [ -S " + sock + " ] && break; sleep 0.1; done; " +
                                       "(printf 'route other\\ncurb left\\nsidewalk 2.0\\ncurb_colour 1.0\\nfollow_curb 2.0\\n'; " +
                                       "for i in $(seq 1200); do grep -q 'curb_following at' " + client + " && break; sleep 0.1; done; echo abort) | " +
                                       kBin + " console --socket " + sock + " > " + client + " 2>&1) & ";
  EXPECT_EQ(sh(moved_then_abort + run + " --press select@4:2600 --max-time 900 > " + log + " 2>&1; rc=$?; wait; exit $rc"), 9) << test::slurp(log);
  EXPECT_NE(test::slurp(log).find("the dog was moved: the firmware starts over"), std::string::npos) << test::slurp(log);
  EXPECT_FALSE(fs::exists(dir / "state/routes/other.route.json"));
  // A short press of select is a route step, not the trainer mode: the run goes on to its time limit.
  EXPECT_EQ(sh(run + " --press select@4:300 --max-time 8 > " + log + " 2>&1"), 3) << test::slurp(log);
  EXPECT_EQ(test::slurp(log).find("trainer mode"), std::string::npos);
  const std::string unit = test::slurp(kSrc + "/hal/linux/systemd/guidedog.service");
  EXPECT_NE(unit.find("RestartForceExitStatus=8 9"), std::string::npos);
  EXPECT_NE(unit.find("--console-socket /run/guidedog/console.sock"), std::string::npos);
}

// `guidedog teach --console`: the verbs typed on standard input (here piped). On the stress street the
// curb is gray and on the right (hal/sim/scenes/stress.yaml): `curb right` must move the curb window there
// before the colour is learned (it used to stay on the left, where no verb had been read at start-up,
// and the dog learned what lies 1 m to its left, hue 65-94 deg, as the curb and followed it).
TEST(Service, TeachingFromTheConsoleLearnsTheCurbOnTheSideTheTrainerSays) {
  const fs::path dir = test::temp_path("gd_teach_console");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string state = (dir / "state").string(), log = (dir / "log.txt").string();
  ASSERT_EQ(sh(kBin + " sim-calibrate --state-dir " + state + " --width 640 > " + log + " 2>&1"), 0) << test::slurp(log);
  const std::string verbs = "route right_side\ncurb right\nsidewalk 2.0\ncurb_colour 1.0\nfollow_curb 2.0\nsave\n";
  { std::ofstream(dir / "verbs") << verbs; }
  ASSERT_EQ(sh(kBin + " teach --console --scene stress --width 640 --no-dynamic --state-dir " + state + " --out " + (dir / "teach").string() +
               " < " + (dir / "verbs").string() + " > " + log + " 2>&1"),
            0)
      << test::slurp(log);
  mission::Route r;
  const mission::RouteStatus st = mission::load_route((dir / "state/routes/right_side.route.json").string(), r);
  ASSERT_TRUE(st.ok) << st.reason;
  EXPECT_EQ(r.curb_side, -1);
  ASSERT_GE(r.nodes.size(), 2u);
  const mission::ColourParams& c = r.nodes[1].params.colour;
  EXPECT_TRUE(c.any_hue) << "learned a coloured curb: hue " << c.h_min_deg << "-" << c.h_max_deg;
  EXPECT_LT(c.s_max, 0.1);  // gray
  EXPECT_NEAR(r.nodes[1].pose.x_m, 2.0, 0.1);
}

// TARGET=user@host flash.sh against a stand-in dog: ssh runs the command here, systemctl "starts" the
// installed binary (its check-config must pass) and journalctl reports what that printed at error priority.
struct FakeDog {
  fs::path dir, root, bin;
  explicit FakeDog(const char* name) : dir(test::temp_path(name)), root(dir / "root"), bin(dir / "bin") {
    fs::remove_all(dir);
    fs::create_directories(bin);
    fs::create_directories(root / "var/lib/guidedog/routes");
    { std::ofstream(root / "var/lib/guidedog/routes/home.route") << "the trainer's route\n"; }
    write("ssh", "#!/bin/sh\nshift\nexec sh -c \"$*\"\n");
    write("systemctl",
          "#!/bin/sh\nS=\"$GUIDEDOG_ROOT/../systemd_state\"\ncase \"$1\" in\n"
          "  restart) \"$GUIDEDOG_ROOT/usr/bin/guidedog\" check-config \"$GUIDEDOG_ROOT/etc/guidedog/device.yaml\" > \"$S.out\" 2> \"$S.err\"; rc=$?\n"
          "    echo $rc > \"$S.rc\"; if [ $rc = 0 ]; then echo active > \"$S\"; elif [ $rc = 6 ]; then echo inactive > \"$S\"; else echo failed > \"$S\"; fi ;;\n"
          "  is-active) cat \"$S\" ;;\n"
          "  show) case \"$4\" in ExecMainStartTimestampMonotonic) echo 100 ;; ExecMainStatus) cat \"$S.rc\" ;; *) grep -qx active \"$S\" && echo 200 || echo 0 ;; esac ;;\n"
          "  *) ;;\nesac\n");
    write("journalctl", "#!/bin/sh\nS=\"$GUIDEDOG_ROOT/../systemd_state\"\ncase \"$*\" in *\"-p err\"*) cat \"$S.err\" ;; *) cat \"$S.err\" \"$S.out\" ;; esac\n");
  }
  void write(const char* name, const std::string& text) {
    { std::ofstream(bin / name) << text; }
    fs::permissions(bin / name, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  }
  int flash(const std::string& binary, const std::string& log) {
    return sh("PATH=" + bin.string() + ":$PATH GUIDEDOG_ROOT=" + root.string() + " GUIDEDOG_CHECK_S=2 GUIDEDOG_REMOTE_SUDO= GUIDEDOG_SSH=ssh GUIDEDOG_BIN=" +
              binary + " TARGET=dog@guidedog " + kSrc + "/flash.sh > " + log + " 2>&1");
  }
};

TEST(Flash, TargetInstallsKeepsTheDogsStateAndItsChangedConfiguration) {
  FakeDog dog("gd_flash_target");
  const std::string log = (dog.dir / "flash.log").string();
  ASSERT_EQ(dog.flash(kBin, log), 0) << test::slurp(log);
  EXPECT_NE(test::slurp(log).find("guidedog is up"), std::string::npos) << test::slurp(log);
  EXPECT_EQ(test::slurp((dog.root / "usr/bin/guidedog").string()), test::slurp(kBin));
  EXPECT_TRUE(fs::exists(dog.root / "lib/systemd/system/guidedog.service"));
  EXPECT_EQ(test::slurp((dog.root / "etc/guidedog/device.yaml").string()), test::slurp(kSrc + "/hal/linux/config/device.yaml"));
  EXPECT_EQ(test::slurp((dog.root / "var/lib/guidedog/routes/home.route").string()), "the trainer's route\n");
  // The engineer changes the dog's configuration; the next flash keeps it and puts the default beside it.
  std::string changed = test::slurp((dog.root / "etc/guidedog/device.yaml").string());
  changed.replace(changed.find("port: /dev/ttyS0"), 16, "port: /dev/ttyUSB0");
  { std::ofstream(dog.root / "etc/guidedog/device.yaml") << changed; }
  ASSERT_EQ(dog.flash(kBin, log), 0) << test::slurp(log);
  EXPECT_EQ(test::slurp((dog.root / "etc/guidedog/device.yaml").string()), changed);
  EXPECT_TRUE(fs::exists(dog.root / "etc/guidedog/device.yaml.default"));
  EXPECT_EQ(test::slurp((dog.root / "var/lib/guidedog/routes/home.route").string()), "the trainer's route\n");
}

TEST(Flash, ANewBinaryThatDoesNotComeUpIsRolledBack) {
  FakeDog dog("gd_flash_rollback");
  const std::string log = (dog.dir / "flash.log").string();
  ASSERT_EQ(dog.flash(kBin, log), 0) << test::slurp(log);
  // A broken build: it starts and dies at once, saying so at error priority.
  const fs::path broken = dog.dir / "broken_guidedog";
  { std::ofstream(broken) << "#!/bin/sh\necho 'guidedog: cannot open /dev/video0' >&2\nexit 1\n"; }
  fs::permissions(broken, fs::perms::owner_all);
  EXPECT_EQ(dog.flash(broken.string(), log), 1) << test::slurp(log);
  const std::string out = test::slurp(log);
  EXPECT_NE(out.find("did not come up"), std::string::npos) << out;
  EXPECT_NE(out.find("cannot open /dev/video0"), std::string::npos) << out;  // the journal is shown
  EXPECT_NE(out.find("the previous firmware runs again"), std::string::npos) << out;
  EXPECT_EQ(test::slurp((dog.root / "usr/bin/guidedog").string()), test::slurp(kBin));  // the old binary is back
  EXPECT_EQ(test::slurp((dog.root / "var/lib/guidedog/routes/home.route").string()), "the trainer's route\n");
}

TEST(Flash, ADogWithoutARouteYetIsNotRolledBack) {
  FakeDog dog("gd_flash_noroute");
  const std::string log = (dog.dir / "flash.log").string();
  ASSERT_EQ(dog.flash(kBin, log), 0) << test::slurp(log);
  // The firmware on a fresh dog: nothing taught, it says so at info priority and exits 6.
  const fs::path fresh = dog.dir / "fresh_guidedog";
  { std::ofstream(fresh) << "#!/bin/sh\necho 'guidedog: no taught route to repeat in /var/lib/guidedog/routes'\nexit 6\n"; }
  fs::permissions(fresh, fs::perms::owner_all);
  EXPECT_EQ(dog.flash(fresh.string(), log), 0) << test::slurp(log);
  EXPECT_NE(test::slurp(log).find("has no route yet"), std::string::npos) << test::slurp(log);
  EXPECT_EQ(test::slurp((dog.root / "usr/bin/guidedog").string()), test::slurp(fresh.string()));  // kept, not rolled back
}

}  // namespace
}  // namespace gd
