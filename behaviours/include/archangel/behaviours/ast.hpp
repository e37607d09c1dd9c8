#pragma once
// The abstract syntax of a behaviour set: one struct per element of the language, each with the
// location it came from. Built by parse.hpp, checked by check.hpp, flattened by compile.hpp.
// Meanings are in docs/behaviour-language.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <archangel/config/diagnostics.hpp>

#include "archangel/behaviours/language.hpp"

namespace archangel::behaviours {

using config::Location;

struct Offset {
  bool is_level = true;
  OffsetLevel level = OffsetLevel::behind;
  double mm = 0;  // when !is_level: positive = behind the reference, negative = in front of it
};

struct Position {
  PositionKind kind = PositionKind::absolute;
  Location loc;
  // absolute_position
  double x = 0;
  double y = 0;
  std::optional<double> orientation_deg;  // counter-clockwise from +x
  // reference_position and the relative forms
  Reference reference = Reference::self;
  // relative forms
  Offset offset;
  Reference focus_ref = Reference::self;  // relative_ref_focus_position
  double focus_x = 0;                     // relative_abs_focus_position
  double focus_y = 0;
};

struct Rect {
  Location loc;
  bool inside = true;  // within_rect (true) or not_within_rect (false)
  double x = 0;
  double y = 0;
  double width = 0;
  double height = 0;
};

struct Probability {
  bool is_level = true;
  ProbabilityLevel level = ProbabilityLevel::high;
  double value = 0;  // when !is_level, in [0, 1]
};

// One test inside a <condition>: <robot>, <ball> or <shot_on_goal>.
struct Test {
  TestSubject subject = TestSubject::robot;
  Location loc;
  std::optional<Position> position;
  std::optional<double> within;
  std::optional<double> farther_than;
  std::optional<Rect> rect;
  std::optional<bool> is_found;  // ball only
  bool facing_goal = false;      // shot_on_goal: also require the robot to face the goal
  Probability probability;       // shot_on_goal
  double delta = 0;              // <add value> (positive) or <subtract value> (negative)
  bool has_delta = false;
  Location delta_loc;
};

struct Condition {
  Location loc;
  bool met = false;  // met="true": holds whatever its tests say
  std::vector<Test> tests;
  bool broken = false;  // part of it had an error (already reported): no warnings about it
};

enum class TransitionKind : std::uint8_t { next_state, trigger_state, trigger_child };

struct Transition {
  TransitionKind kind = TransitionKind::next_state;
  Location loc;
  std::string target;  // a state name, or a child behaviour name for trigger_child
  Location target_loc;
  std::vector<Condition> conditions;
};

// <control_command>: per-goto overrides of the motion parameters.
struct ControlCommand {
  Location loc;
  std::optional<bool> avoid_ball;
  std::optional<bool> avoid_obstacles;
  std::optional<bool> avoid_robots;
  std::optional<double> max_speed;  // mm/s
};

struct Action {
  ActionKind kind = ActionKind::go_to;
  Location loc;
  Position target;  // go_to, turn
  std::optional<double> within;
  std::optional<ControlCommand> control;
  TurnDirection direction = TurnDirection::towards;
  KickType kick = KickType::none;
};

struct DrawItem {
  DrawKind kind = DrawKind::pen;
  Location loc;
  Colour colour = Colour::black;
  // line: x1 y1 x2 y2; rect: x y width height
  double a = 0;
  double b = 0;
  double c = 0;
  double d = 0;
};

struct State {
  std::string name;
  Location loc;
  Location name_loc;
  std::uint64_t min_exec_us = 0;
  std::uint64_t max_exec_us = 0;  // 0: none; after it, next_state fires whatever its conditions
  Location max_exec_loc;
  std::vector<DrawItem> draw;
  std::vector<Action> actions;
  std::optional<Transition> next;
  std::vector<Transition> triggers;
};

struct TargetListDecl {
  Location loc;
  ObjectType of_type = ObjectType::obstacle;
  bool updatable = false;
  SortBy sort_by = SortBy::distance_ascending;
};

struct BehaviourRef {
  std::string name;
  Location loc;
};

struct Applicability {
  Location loc;
  std::optional<double> value;
  std::vector<Condition> conditions;
};

struct Execute {
  Location loc;
  std::optional<std::string> initial_state;
  Location initial_loc;
  bool auto_reset = false;
  bool use_list = false;
  Location use_list_loc;
  std::vector<State> states;
  std::vector<Action> actions;  // actions directly in <execute> (a behaviour without an FSA)
};

struct Behaviour {
  std::string name;
  Location loc;
  Location name_loc;
  std::uint64_t min_exec_us = 0;
  std::optional<TargetListDecl> target_list;
  std::vector<DrawItem> draw;
  bool has_list = false;
  Location list_loc;
  std::vector<BehaviourRef> children;
  std::optional<double> reward;
  Applicability applicability;
  Execute execute;
};

struct SourceFile {
  std::string path;
  std::uint32_t file_id = 0;  // id in the Diagnostics the set was loaded with
  std::uint64_t hash = 0;     // FNV-1a 64 of the content
};

struct BehaviourSet {
  std::vector<SourceFile> files;
  std::vector<Behaviour> behaviours;
  std::uint64_t source_hash = 0;  // hash over every file's content, in set order
};

}  // namespace archangel::behaviours
