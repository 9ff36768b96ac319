// The whole firmware (dog.cpp: task table, state machine, vision, teach, repeat, handle) on the simulated
// dog: after start-up, nothing allocates on the heap through a whole teach and a whole repeat of the short
// route, nor through a repeat that the user's stop button ends in a safe stop, nor in the trainer mode. Counted through a replaced operator new, armed by the firmware's own loop-start hook.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "../alloc_counter.hpp"
#include "../test_files.hpp"
#include "dog.hpp"
#include "sim_mission.hpp"
#include "vision/calibration_file.hpp"

namespace gd {
namespace {
namespace fs = std::filesystem;

// A fresh state directory with the simulated calibration, a teach plan `plan_text`, and the options
// of a quiet teaching of it on the short street (without its pedestrians and boxes).
firmware::DogOptions teach_on_short_street(const fs::path& dir, const std::string& plan_text) {
  fs::remove_all(dir);
  fs::create_directories(dir / "state");
  EXPECT_TRUE(vision::save_calibration((dir / "state" / "calibration.json").string(), firmware::calibrate_at_sim_site()).ok);
  { std::ofstream(dir / "teach.plan") << plan_text; }
  firmware::DogOptions teach;
  teach.mode = firmware::DogOptions::Mode::teach;
  teach.board.scene = "short";
  teach.board.no_dynamic = true;
  teach.teach_plan = (dir / "teach.plan").string();
  teach.state_dir = (dir / "state").string();
  teach.out_dir = (dir / "teach").string();
  teach.quiet = true;
  return teach;
}

TEST(DogNoAlloc, AWholeTeachAndRepeatAllocateNothingAfterStartUp) {
  const fs::path dir = test::temp_path("gd_dog_no_alloc");
  firmware::DogOptions teach = teach_on_short_street(dir, firmware::teach_plan_for_scene("short", 0));
  long loops = 0;
  auto arm = [&] { g_allocations = 0; g_counting = true; ++loops; };
  auto disarm = [] { g_counting = false; };
  teach.on_loop_start = arm;
  teach.on_loop_end = disarm;
  ASSERT_EQ(firmware::run_dog(teach), 0);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside the teaching loop";

  firmware::DogOptions rep = teach;
  rep.mode = firmware::DogOptions::Mode::repeat;
  rep.board.no_dynamic = false;  // the box on the path: avoidance runs too
  rep.auto_go = true;
  rep.out_dir = (dir / "repeat").string();
  ASSERT_EQ(firmware::run_dog(rep), 0);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside the repeat loop";
  // The user's stop in the middle of the route, then go: the emergency stop, safe_stop and the fault cue,
  // the clear and the way on to the end, still without the heap.
  firmware::DogOptions stop = rep;
  stop.board.presses = "stop@25,go@29";
  stop.out_dir = (dir / "stopped").string();
  EXPECT_EQ(firmware::run_dog(stop), 0);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside the loop with a safe stop and the way on from it";
  const std::string sm = test::slurp((dir / "stopped" / "mission.json").string());
  EXPECT_NE(sm.find("\"fault\": \"stop button\""), std::string::npos) << sm;
  EXPECT_NE(sm.find("\"final_state\": \"arrived\""), std::string::npos);
  EXPECT_EQ(loops, 3);
  // The repeat did the work that is being counted: it arrived, having fixed its position at a landmark.
  const std::string m = test::slurp((dir / "repeat" / "mission.json").string());
  EXPECT_NE(m.find("\"final_state\": \"arrived\""), std::string::npos);
  EXPECT_EQ(m.find("\"landmark_fixes\": 0,"), std::string::npos);
}


// The trainer mode: a long press of select while the dog waits at the start of a route, then the
// trainer's verbs over the console socket (a client thread of raw system calls, so that it allocates
// nothing itself), taught and saved in the same loop: no heap either (the route file is written after
// the loop). Its own test: a route to wait at is taught first, quickly.
TEST(DogNoAlloc, TheTrainerModeTaughtFromTheConsoleAllocatesNothing) {
  const fs::path dir = test::temp_path("gd_trainer_no_alloc");
  firmware::DogOptions teach =
      teach_on_short_street(dir, "guidedog_teach 1\nroute tiny\ncurb left\nsidewalk 2.0\ncurb_colour 1.0\nfollow_curb 1.0\nsave\n");
  long loops = 0;
  auto arm = [&] { g_allocations = 0; g_counting = true; ++loops; };
  auto disarm = [] { g_counting = false; };
  ASSERT_EQ(firmware::run_dog(teach), 0);
  teach.on_loop_start = arm;
  teach.on_loop_end = disarm;
  firmware::DogOptions trainer = teach;
  trainer.mode = firmware::DogOptions::Mode::repeat;
  trainer.auto_go = false;
  trainer.board.no_dynamic = true;
  trainer.board.presses = "select@4:2600";
  trainer.out_dir = (dir / "trainer").string();
  trainer.console_socket = (dir / "console.sock").string();
  trainer.max_time_s = 400;
  const std::string sock = trainer.console_socket;
  static const char kVerbs[] = "help\nbogus\nroute taught_here\ncurb left\nsidewalk 2.0\ncurb_colour 1.0\nfollow_curb 3.0\nsave\n";
  std::thread client([path = sock.c_str()] {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path, sizeof(a.sun_path) - 1);
    struct stat st {};
    for (int i = 0; i < 600 && ::stat(path, &st) != 0; ++i) ::usleep(50000);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) return;
    (void)::send(fd, kVerbs, sizeof(kVerbs) - 1, MSG_NOSIGNAL);
    char buf[1024];
    while (::read(fd, buf, sizeof(buf)) > 0) {
    }
    ::close(fd);
  });
  EXPECT_EQ(firmware::run_dog(trainer), 8);
  client.join();
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside the loop in the trainer mode";
  EXPECT_TRUE(fs::exists(dir / "state" / "routes" / "taught_here.route.json"));
  EXPECT_EQ(loops, 1);
}

}  // namespace
}  // namespace gd
