// Teaching a route (thesis Alg 3.4): the trainer's verbs, from the console over ssh or from a teach plan
// file (the same lines), executed one after the other in the learn state: driving (curb following with
// the trainer's stop, or straight and turns by hand), and at each stop the learning tasks: a hydrant or a
// light pole (Alg 3.2), a fixed obstacle (Alg 3.3, from clicked image points or measured), a curb
// calibration node, the curb's colour, the exposure. The route is built in place; saving is the caller's.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "fixed_vector.hpp"
#include "guidance.hpp"
#include "mission_log.hpp"
#include "path_map.hpp"
#include "perception_link.hpp"
#include "quantile_histogram.hpp"
#include "teach_tasks.hpp"

namespace gd::mission {

enum class TeachVerb : std::uint8_t {
  none, route, curb_side, sidewalk, curb_colour, follow_curb, drive, turn, calibrate_curb, learn_hydrant, learn_pole, obstacle_at,
  obstacle_px, exposure, snapshot, wait, save,
};

struct TeachCommand {
  TeachVerb verb = TeachVerb::none;
  std::array<double, 4> v{};          // the verb's numbers (see teach_help())
  int count = 0;                      // how many of them were given
  std::array<char, 32> text{};        // a name (route, snapshot)
  FixedVector<ClickedPair, 8> pairs;  // obstacle_px
  int line = 0;                       // in the plan file, for messages
};
constexpr std::size_t kMaxTeachCommands = 256;
using TeachPlan = FixedVector<TeachCommand, kMaxTeachCommands>;

// The verbs with their arguments, as the console prints them.
const char* teach_help();
// One line: a verb and its arguments; a blank or comment ('#') line gives verb none. False with the
// reason. No heap: the trainer's console is read inside the loop.
using TeachWhy = std::array<char, 128>;
bool parse_teach_line(std::string_view line, TeachCommand& out, TeachWhy& why);
// A plan file: "guidedog_teach 1" on its first line, then one verb per line. False with "line N: reason".
bool parse_teach_plan(const std::string& text, TeachPlan& out, std::string& why);

struct TeachConfig {
  SteerParams steer;
  double lookahead_m = 1.0;
  double curb_gain = 0.3;
  double curb_gate_heading_rad = 0.12, curb_gate_distance_m = 0.25;
  double hydrant_radius_m = 0.125;  // a hydrant's body, when the trainer does not say
  double band_m = 0.3;              // Dist1 / Dist2: this much inside / outside the taught curb distances
  // ... taken at these quantiles of the accepted readings, not at their extremes: one stray reading the
  // gate let through (a driveway's edge, 0.15 m beyond the curb) moved Dist1 or the free space by itself.
  double band_quantile = 0.02;
  int frames_per_look = 12;
  int curb_retries = 2;              // calibrate_curb: looks again this often, each this far on
  double curb_retry_step_m = 0.3;
  double curb_node_spacing_m = 2.5;  // curb-following nodes this far apart along a followed curb
  // Following: stop when the curb has not been seen for this distance. Longer than a driveway's gap
  // and the window's length (stress scene: 4 m, where a gray curb is refused as no curb by its height,
  // and also while the window holds the gap's start or end, for about 0.8 m on each side, since a line
  // bridging gap and curb is refused; variant 1007's teaching stopped there at 3 m, then at 5 m).
  double max_unseen_m = 7.0;
  double finish_unseen_m = 1.5;      // ... unless the trainer's stop is no further than this
  double lock_distance_m = 0.05, lock_heading_rad = 0.05;  // a new curb line: two readings this close agree
  double approach_m = 0.2;           // back to the held distance: the cross-track error steered on at most
};

struct TeachStats {
  int nodes = 0, landmarks = 0, fixed_obstacles = 0, curb_nodes = 0, errors = 0;
  int curb_detections = 0, curb_rejected = 0;
};

class Teacher {
 public:
  Teacher(TeachConfig cfg, const vision::PanoCalibration* cal) : cfg_(cfg), cal_(cal) {}
  // Starts teaching into `route` (its start node is the pose now, the odometry origin).
  void begin(Route& route, std::int64_t now_ms);
  // Queues a verb; false when the queue is full.
  bool push(const TeachCommand& c) { return queue_.push_back(c); }
  MissionTick update(std::int64_t now_ms, const Pose2& odometry, const PerceptionResult* fresh);
  const PerceptionRequest& request() const { return req_; }
  // The base reports its wheels stalled against something: the verb that moves the dog stops with a
  // message for the trainer (on the street the trainer frees the dog; unhandled, a follow that cannot
  // advance would wait for its distance for ever). Read on each update, edge-triggered.
  void set_bumped(bool stalled) { bumped_ = stalled; }
  bool saved() const { return saved_; }
  bool idle() const { return cur_ >= queue_.size(); }  // every queued verb done (the console waits for more)
  const TeachStats& stats() const { return stats_; }
  const MissionLog& log() const { return log_; }
  // The last message for the trainer (what was learned, or why a task failed); a fixed buffer.
  const char* message() const { return msg_.data(); }
  std::uint32_t message_seq() const { return msg_seq_; }

 private:
  void say(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void fail(std::int64_t now_ms, const char* what);
  void finish_command();
  Node curb_node(NodeType type, const Pose2& odo) const;
  bool add_node(const Node& n, std::int64_t now_ms);  // logs it with the odometry pose at that moment
  MissionTick step_follow(std::int64_t now_ms, const Pose2& odo, const PerceptionResult* fresh, bool follow);
  MissionTick step_landmark(std::int64_t now_ms, const Pose2& odo, const PerceptionResult* fresh);
  bool turn_to(double heading_rad, const Pose2& odo, Command& c) const;
  void curb_request();

  TeachConfig cfg_;
  const vision::PanoCalibration* cal_;
  Route* route_ = nullptr;
  TeachPlan queue_;
  std::size_t cur_ = 0;
  int sub_ = 0, frames_ = 0, found_ = 0, look_ = 0, curb_retry_ = 0;
  std::int64_t sub_ms_ = 0;
  PerceptionRequest req_;
  TaskParams curb_params_;
  bool curb_learned_ = false, saved_ = false, line_valid_ = false, bumped_ = false, was_bumped_ = false;
  float manual_exposure_ms_ = 0;
  Line2 line_;
  float env_ = 0, exposure_ = 0;
  double next_node_m_ = 0, last_seen_m_ = 0;
  // d0_: the curb distance followed now; hold_m_: the one the trainer set (where the dog stood when it
  // learned the curb's colour, or a follow_curb's second number), 0 before either.
  double hold_m_ = 0, prev_d_ = 0, prev_h_ = 0;
  bool have_prev_ = false;
  double d0_ = 0, travelled_ = 0, sum_a_ = 0, sum_b_ = 0, hold_heading_ = 0, width_m_ = 0;
  // The curb distances accepted while teaching, 5 mm bins to 4 m: Dist1, Dist2 and the free space.
  QuantileHistogram<800> curb_d_{0.0, 0.005};
  Pose2 last_odo_, start_odo_;
  Vec2 lm_guess_;
  FixedVector<LandmarkObservation, 32> obs_;
  FixedVector<double, 32> omega_, eta_, height_, diam_;
  TeachStats stats_;
  MissionLog log_;
  std::array<char, 160> msg_{};
  std::uint32_t msg_seq_ = 0;
};

}  // namespace gd::mission
