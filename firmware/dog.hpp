// The guide dog's firmware as one object graph: the board's devices, the base link, the vision side, the
// mission (teach or repeat), the state machine and the handle, wired once and run on the task-table loop.
// `guidedog run` and `guidedog teach` call run_dog(); so do the tests that count its allocations.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "hal/board.hpp"

namespace gd::firmware {

struct DogOptions {
  enum class Mode { scripted, teach, repeat } mode = Mode::scripted;
  hal::BoardOptions board;
  std::string plan;          // scripted: the drive plan (commissioning, tests)
  std::string teach_plan;    // teach: the plan file of trainer's verbs ("" with console)
  bool console = false;      // teach: the verbs come from standard input (the trainer over ssh)
  std::string console_socket;  // repeat: where the trainer mode listens for `guidedog console` ("" : no trainer mode)
  std::string route;         // repeat: the route's name ("" : the user selects with the select button)
  std::string state_dir = "state";  // the CLI leaves it empty for the board's default (Board::default_state_dir)
  std::string calibration;   // default: state_dir/calibration.json
  std::string out_dir = "out/run";
  bool auto_go = false;      // repeat: go by itself once the start is confirmed (sim demos); else the go button
  bool no_landmarks = false; // repeat: no position fixes from landmarks (for comparison)
  double tick_hz = 20;
  double vision_hz = 4;
  double max_time_s = 900;
  bool quiet = false;
  // Called right before the loop's first tick and right after its last (tests arm an allocation counter).
  std::function<void()> on_loop_start, on_loop_end;
};

// Exit codes: 0 done (arrived, or the route taught and saved), 3 time limit, 4 a fault (safe stop),
// 5 teaching finished with errors (the route saved without what failed), 6 nothing to do (no route),
// 8 a route taught and saved in the trainer mode of a repeat run (the service restarts to repeat it),
// 9 the trainer mode aborted after the dog had moved (the service restarts: the dog is put at a start).
int run_dog(const DogOptions& o);

}  // namespace gd::firmware
