#pragma once
// The behaviour engine and task manager (thesis 3.2.5): evaluates a flat table for one robot.
//
//   step(table, context, frame, now, state, decision)
//
// is a pure function of (table, frame, cycle time, engine state) — no clock, no randomness, no
// I/O, no allocation, no exceptions (noexcept). The semantics are those of
// docs/behaviour-language.md, "How a cycle runs". Threading: one EngineState per robot; step() for
// one robot runs on one thread at a time (the control thread); different robots' steps share only
// the read-only table and context.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/config/system.hpp>
#include <archangel/shm/capacities.hpp>
#include <archangel/shm/messages.hpp>

#include "archangel/behaviours/geometry.hpp"
#include "archangel/behaviours/language.hpp"
#include "archangel/behaviours/table.hpp"

namespace archangel::behaviours {

// What does not change while a robot runs: who it is, its kind's numbers, the field, the weights.
struct RobotContext {
  shm::Team team = shm::Team::blue;
  std::uint32_t id = 0;
  std::uint32_t root = kNoIndex;  // behaviour the robot starts from; kNoIndex: the table's roots compete
  std::array<float, kOffsetLevels> offsets{};        // mm, OffsetLevel order (midway unused)
  std::array<float, kProbabilityLevels> probability{};
  float alignment_tolerance = 0.26F;  // rad
  float facing_tolerance = 0.52F;     // rad
  float goto_tolerance = 20;          // mm
  float weight_applicability = 1;
  float weight_reward = 0.5F;
  float hysteresis = 0.05F;
  float ball_radius = 40;
  float goal_x = 2740;  // their goal line
  float goal_low = 435;
  float goal_high = 1085;
  std::array<Vec, kReferenceNames.size()> fixed{};  // field references by Reference value
  // Where a robot of this kind can be: relative positions are clamped into this rectangle.
  float reach_x0 = 100;
  float reach_y0 = 100;
  float reach_x1 = 2640;
  float reach_y1 = 1420;
};

// Builds a robot's context from the configuration; `root` must name a behaviour of the table
// (empty: the table's roots compete). Returns false and sets `why` when it does not.
[[nodiscard]] bool make_context(const Table& table, const config::SystemConfig& cfg, const config::RobotConfig& robot,
                                RobotContext& out, std::string& why);
// Field references (goal posts, centres, kick-off positions) from the field geometry.
void set_field(const config::FieldConfig& field, RobotContext& ctx);
void set_kind(const config::RobotKindConfig& kind, RobotContext& ctx);
// The rectangle a robot of `robot_radius` can reach on the field (relative positions clamp to it).
void set_reach(const config::FieldConfig& field, float robot_radius, RobotContext& ctx);

// What the robot should do this cycle (the motion layer turns it into a velocity).
struct Intent {
  enum class Motion : std::uint8_t { hold, go_to };
  Motion motion = Motion::hold;
  std::uint8_t has_heading = 0;  // goto target has an orientation
  std::uint8_t has_face = 0;     // a <turn>: face (or turn away from) face_x/face_y
  std::uint8_t unresolved = 0;   // an action's position could not be resolved: the robot holds
  TurnDirection face_direction = TurnDirection::towards;
  KickType kick = KickType::none;
  std::uint8_t control = 0;      // flag::kAvoid*Set / kAvoid* / kMaxSpeedSet of the goto
  std::uint8_t reserved = 0;
  float x = 0;                   // goto target, mm
  float y = 0;
  float tolerance = 0;           // mm
  float heading = 0;             // rad, when has_heading
  float face_x = 0;
  float face_y = 0;
  float max_speed = 0;           // mm/s, when kMaxSpeedSet
};

struct Candidate {
  std::uint32_t behaviour = kNoIndex;
  std::uint32_t depth = 0;  // level of the selection it competed in (root's children: 1)
  float applicability = 0;
  float activation = 0;     // 0 when not a candidate (applicability 0)
};

struct DrawPrimitive {
  DrawKind kind = DrawKind::line;
  Colour colour = Colour::black;
  std::uint16_t reserved = 0;
  float a = 0;
  float b = 0;
  float c = 0;
  float d = 0;
};

// One robot's output of one cycle: a POD, copied whole into the cycle report.
struct Decision {
  Intent intent;
  std::uint8_t self_found = 0;
  std::uint8_t path_length = 0;
  std::uint8_t candidate_count = 0;
  std::uint8_t draw_count = 0;
  std::uint8_t marked_count = 0;
  std::uint8_t transitions = 0;   // state changes this cycle
  std::uint8_t truncated = 0;     // more candidates or draw primitives than the report holds
  std::uint8_t reserved = 0;
  std::array<std::uint32_t, capacity::kBehaviourDepth> path{};   // root first
  std::array<std::uint32_t, capacity::kBehaviourDepth> state{};  // each path behaviour's state, or kNoIndex
  std::array<Candidate, capacity::kReportedCandidates> candidates{};
  std::array<DrawPrimitive, capacity::kDrawPerCycle> draw{};
  std::array<std::uint32_t, 4> marked{};  // object ids marked visited this cycle
  std::uint32_t tests_evaluated = 0;
  std::uint32_t positions_evaluated = 0;
};

// No implicit padding: decisions are compared and recorded byte for byte.
static_assert(sizeof(Intent) == 8 + 7 * sizeof(float));
static_assert(sizeof(Candidate) == 16 && sizeof(DrawPrimitive) == 20);
static_assert(sizeof(Decision) == sizeof(Intent) + 8 + 2 * 4 * capacity::kBehaviourDepth +
                                      16 * capacity::kReportedCandidates + 20 * capacity::kDrawPerCycle + 4 * 4 + 8);

// A robot's engine state: what the task manager and FSAs remember between cycles, target lists,
// and the per-cycle memos. Sized from the table once (allocates only in the constructor).
class EngineState {
 public:
  explicit EngineState(const Table& table);
  // Forgets everything (as at start-up); does not allocate.
  void reset() noexcept;

  struct Target {
    std::uint32_t id = 0;
    float x = 0;
    float y = 0;
    std::uint8_t visited = 0;
  };
  struct TargetList {
    std::uint8_t filled = 0;
    std::uint8_t count = 0;
    std::array<Target, capacity::kTargetsPerList> targets{};
  };
  [[nodiscard]] const TargetList& target_list(std::uint32_t slot) const { return lists_.at(slot); }
  [[nodiscard]] std::uint32_t current_state(std::uint32_t behaviour) const { return runs_.at(behaviour).state; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycle_ - 1; }
  // The memos' stamp counter as after `stamps` stamps (one a cycle, and one a mark_complete): a
  // test's way to run a state across the counter's wrap, which must change no decision (2^32
  // stamps are 50 days of cycles at 1 kHz). Keeps the memos, as a long run would.
  void set_stamp_for_testing(std::uint32_t stamps) noexcept {
    stamp_ = stamps;
    stamp_key_ = static_cast<std::uint64_t>(stamps) << 32;
  }
  [[nodiscard]] std::uint32_t stamp() const noexcept { return stamp_; }

 private:
  template <bool kRemember>
  friend class Stepper;
  struct Run {
    std::int64_t entered_ns = 0;        // when it was last (re-)entered
    std::int64_t state_entered_ns = 0;
    std::uint64_t on_path_cycle = 0;    // last cycle it was on the running path
    std::uint32_t state = kNoIndex;     // FSA state (global index)
    std::uint32_t child = kNoIndex;     // child running below it
    std::uint8_t started = 0;           // its FSA has been entered once
  };
  // The applicability memo is valid while its key matches (stamp << 32 | target-list slot).
  struct ValueMemo {
    std::uint64_t key = 0;
    float value = 0;
  };
  // A resolved position; with its bit in position_known_ set it is this stamp's.
  struct PositionValue {
    std::uint32_t valid = 0;
    std::uint32_t has_orientation = 0;
    float x = 0;
    float y = 0;
    float orientation = 0;
  };
  // Conditions compiled for evaluation: each condition's tests in a row, and the conditions of one
  // <applicability> or one transition one after another (EngineState::programs_), so evaluating them is
  // one loop: a test that fails jumps to the next condition (`next`), the last test of a condition
  // that holds ends it (`last`, with the condition's `delta`). Absent limits are flags, and what a test
  // compares are slots of values_ (the robot, the ball, a field reference, a constant point, a
  // resolved position), so a robot or ball test is a few comparisons with no decoding and no switch.
  struct TestOp {
    // What the test does, so evaluating it is one switch: a robot or ball test that only asks
    // whether its subject is found, that compares only a rectangle (inside or outside wanted),
    // only a distance, or both (place); a shot; one against a computed position; always true.
    enum Kind : std::uint8_t { found, rect_in, rect_out, distance, place, shot, computed, always };
    Kind kind = place;
    std::uint8_t memo = 0;          // worth remembering (a shot, or a computed position) and used more than once
    std::uint8_t has_distance = 0;  // within / fartherThan: compare with values_[target]
    std::uint8_t has_rect = 0;
    std::uint8_t rect_inside = 0;   // with has_rect: inside wanted (else outside)
    std::uint8_t facing = 0;        // shot: check the robot faces along the shot
    std::uint8_t level = 0;         // shot: probability level index, when level_set
    std::uint8_t level_set = 0;
    std::uint8_t last = 0;                // the condition's last test
    std::uint32_t subject = kNeverSlot;   // values_ slot of what is tested (place)
    std::uint32_t target = kNeverSlot;    // values_ slot it is compared with (has_distance)
    std::uint32_t position = kNoIndex;    // a computed position to resolve first (its slot is target)
    std::uint32_t test = 0;               // index into Table::tests: the memo bit
    std::uint32_t next = 0;               // programs_ index of the next condition
    float delta = 0;                      // last: the condition's delta
    float within2 = 0;    // fails when d2 > within2 (infinity: no limit)
    float farther2 = -1;  // fails when d2 <= farther2 (-1: no limit)
    float x0 = 0;
    float y0 = 0;
    float x1 = 0;
    float y1 = 0;
    float probability = 0;
  };
  // values_ layout: the per-cycle slots, the field references (copied from the context each
  // cycle when a test uses one), one slot per table position, then the constant points of tests.
  static constexpr std::uint32_t kSelfSlot = 0;
  static constexpr std::uint32_t kBallSlot = 1;
  static constexpr std::uint32_t kBallMissingSlot = 2;  // valid while the ball is not found
  static constexpr std::uint32_t kNeverSlot = 3;        // never valid
  static constexpr std::uint32_t kFixedSlot = 4;        // + Reference value
  std::vector<Run> runs_;
  std::vector<ValueMemo> applicability_;
  // Whether a behaviour's applicability can be asked for more than once in a stamp: one is listed
  // more than once (in two lists, twice in one, a root and listed), or one that takes its
  // applicability from its children (which are then asked again below it) is listed (or is a root,
  // when the roots compete: remember_if_roots_compete_). Only then are applicabilities remembered
  // (applicability_): else evaluating one where it is asked costs less than the memo, and gives
  // the same value (within a stamp it depends on nothing that changes).
  bool remember_applicability_ = false;
  bool remember_if_roots_compete_ = false;
  std::vector<TargetList> lists_;
  std::vector<TestOp> programs_;
  std::vector<Span> applicability_program_;  // into programs_, by behaviour
  std::vector<Span> transition_program_;     // into programs_, by transition
  std::vector<PositionValue> values_;
  std::uint32_t position_slot_ = 0;  // values_ index of position 0
  bool uses_fixed_ = false;          // some test compares with a field reference
  // Memos of one stamp, one bit per test or position (cleared when a stamp starts). Only what is
  // dearer than its memo (a shot, a computed position), used more than once and not through
  // closestTarget, is remembered (TestOp::memo, memo_position_); the rest is evaluated where it is used.
  std::vector<std::uint64_t> test_known_;
  std::vector<std::uint64_t> test_true_;
  std::vector<std::uint64_t> position_known_;
  std::vector<std::uint8_t> memo_position_;
  // Each behaviour's and state's <draw_env> with its pens applied, ready to copy into a decision.
  std::vector<DrawPrimitive> draw_;
  std::vector<Span> behaviour_draw_;  // into draw_, by behaviour
  std::vector<Span> state_draw_;      // into draw_, by state
  // Raw views of the table's arrays and of this state's, for the evaluator: taken when the state
  // is made and re-taken when step() is given another table object (which must have the shape of
  // the one the state was made for: refused otherwise).
  struct Bound {
    const Table* table = nullptr;
    const FlatPosition* positions = nullptr;
    const FlatCondition* conditions = nullptr;
    const FlatTransition* transitions = nullptr;
    const FlatAction* actions = nullptr;
    const FlatState* states = nullptr;
    const FlatBehaviour* behaviours = nullptr;
    const std::uint32_t* children = nullptr;
    const TestOp* programs = nullptr;
    const Span* applicability_program = nullptr;
    const Span* transition_program = nullptr;
    Run* runs = nullptr;
    ValueMemo* applicability = nullptr;
    std::uint64_t* test_known = nullptr;
    std::uint64_t* test_true = nullptr;
    std::uint64_t* position_known = nullptr;
    PositionValue* values = nullptr;
    PositionValue* position_values = nullptr;  // values + position_slot_
    const std::uint8_t* memo_position = nullptr;
  };
  // Points bound_ at `table`; false when the table does not have this state's shape.
  bool bind(const Table& table) noexcept;
  Bound bound_;
  std::size_t shape_[7] = {};  // behaviours, tests, positions, states, target lists, conditions, condition tests
  Run virtual_root_;
  std::uint64_t cycle_ = 1;
  std::uint32_t stamp_ = 0;
  std::uint64_t stamp_key_ = 0;  // stamp_ << 32
  // World queries of the current stamp.
  std::uint32_t query_stamp_ = 0;
  std::int32_t closest_obstacle_ = -2;  // -2: not computed, -1: none
  std::int32_t closest_robot_ = -2;
};

void step(const Table& table, const RobotContext& ctx, const shm::WorldFrame& frame, std::int64_t now_ns,
          EngineState& state, Decision& out) noexcept;

// The estimated probability that kicking now scores (docs/behaviour-language.md, <shot_on_goal>).
[[nodiscard]] float shot_probability(const RobotContext& ctx, Vec robot, float heading, Vec ball,
                                     bool check_facing) noexcept;

}  // namespace archangel::behaviours
