#pragma once
// The flat behaviour table: a behaviour set as plain arrays with integer indices, so that a cycle
// evaluates each distinct position once and each distinct test once, walks no pointers and
// allocates nothing. Built by compile(), written and loaded by table_io.hpp (a table file is
// untrusted input: every index and size is checked on load by validate()).
//
// closestTarget depends on context: it means the target list of the nearest behaviour above (or
// at) the one being evaluated that declares a list, so one behaviour can serve several roots.
//
// Index conventions: every `Span` addresses a contiguous run of the array named in its comment;
// kNoIndex marks "none". Times are nanoseconds, distances millimetres, angles radians.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "archangel/behaviours/language.hpp"

namespace archangel::behaviours {

inline constexpr std::uint32_t kNoIndex = 0xFFFFFFFFu;

struct Span {
  std::uint32_t first = 0;
  std::uint32_t count = 0;
  [[nodiscard]] constexpr std::uint32_t end() const noexcept { return first + count; }
  friend bool operator==(const Span&, const Span&) = default;
};

struct SourceRef {
  std::uint32_t file = kNoIndex;  // index into Table::files
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  friend bool operator==(const SourceRef&, const SourceRef&) = default;
};

namespace flag {
// FlatPosition::flags
inline constexpr std::uint8_t kOffsetIsLevel = 1u << 0;
inline constexpr std::uint8_t kHasOrientation = 1u << 1;
// FlatTest::flags
inline constexpr std::uint8_t kWithin = 1u << 0;
inline constexpr std::uint8_t kFarther = 1u << 1;
inline constexpr std::uint8_t kRect = 1u << 2;
inline constexpr std::uint8_t kRectInside = 1u << 3;
inline constexpr std::uint8_t kFoundTrue = 1u << 4;
inline constexpr std::uint8_t kFoundFalse = 1u << 5;
inline constexpr std::uint8_t kFacing = 1u << 6;
inline constexpr std::uint8_t kProbabilityIsLevel = 1u << 7;
// FlatAction::control
inline constexpr std::uint8_t kAvoidBallSet = 1u << 0;
inline constexpr std::uint8_t kAvoidBall = 1u << 1;
inline constexpr std::uint8_t kAvoidObstaclesSet = 1u << 2;
inline constexpr std::uint8_t kAvoidObstacles = 1u << 3;
inline constexpr std::uint8_t kAvoidRobotsSet = 1u << 4;
inline constexpr std::uint8_t kAvoidRobots = 1u << 5;
inline constexpr std::uint8_t kMaxSpeedSet = 1u << 6;
inline constexpr std::uint8_t kWithinSet = 1u << 7;
// FlatState::flags
inline constexpr std::uint8_t kMarksComplete = 1u << 0;
inline constexpr std::uint8_t kEndState = 1u << 1;
// FlatBehaviour::flags
inline constexpr std::uint8_t kUseList = 1u << 0;
inline constexpr std::uint8_t kAutoReset = 1u << 1;
inline constexpr std::uint8_t kFromChildren = 1u << 2;
inline constexpr std::uint8_t kOwnsTargetList = 1u << 3;
}  // namespace flag

struct FlatPosition {
  PositionKind kind = PositionKind::absolute;
  Reference reference = Reference::self;
  Reference focus_ref = Reference::self;  // relative_ref_focus
  std::uint8_t flags = 0;
  OffsetLevel offset_level = OffsetLevel::behind;
  float x = 0;                           // absolute: the point; relative_abs_focus: the focus point
  float y = 0;
  float orientation = 0;  // absolute with kHasOrientation
  float offset_mm = 0;    // relative, when not a level
  friend bool operator==(const FlatPosition&, const FlatPosition&) = default;
};

struct FlatTest {
  TestSubject subject = TestSubject::robot;
  std::uint8_t flags = 0;
  ProbabilityLevel level = ProbabilityLevel::high;
  std::uint32_t position = kNoIndex;  // Table::positions
  float within = 0;
  float farther = 0;
  float x0 = 0;  // rectangle [x0, x1] x [y0, y1]
  float y0 = 0;
  float x1 = 0;
  float y1 = 0;
  float probability = 0;  // when the probability is a number
  friend bool operator==(const FlatTest&, const FlatTest&) = default;
};

struct FlatCondition {
  std::uint8_t met = 0;  // 1: holds whatever its tests say
  float delta = 0;       // sum of its tests' add/subtract, applied in <applicability> when it holds
  Span tests;            // Table::condition_tests
  friend bool operator==(const FlatCondition&, const FlatCondition&) = default;
};

enum class FlatTransitionKind : std::uint8_t { next_state, trigger_state, trigger_child };

struct FlatTransition {
  FlatTransitionKind kind = FlatTransitionKind::next_state;
  std::uint32_t target = kNoIndex;  // Table::states, or Table::behaviours for trigger_child
  Span conditions;                  // Table::conditions; fires when any holds
  friend bool operator==(const FlatTransition&, const FlatTransition&) = default;
};

struct FlatAction {
  ActionKind kind = ActionKind::go_to;
  TurnDirection direction = TurnDirection::towards;
  KickType kick = KickType::none;
  std::uint8_t control = 0;
  std::uint32_t position = kNoIndex;  // goto, turn
  float within = 0;
  float max_speed = 0;
  friend bool operator==(const FlatAction&, const FlatAction&) = default;
};

struct FlatDraw {
  DrawKind kind = DrawKind::pen;
  Colour colour = Colour::black;
  float a = 0;  // line: x1 y1 x2 y2; rect: x y width height
  float b = 0;
  float c = 0;
  float d = 0;
  friend bool operator==(const FlatDraw&, const FlatDraw&) = default;
};

struct FlatState {
  std::uint32_t name = 0;  // Table::names
  std::uint32_t behaviour = kNoIndex;
  std::uint64_t min_exec_ns = 0;
  std::uint64_t max_exec_ns = 0;  // 0: none; after it, `next` fires whatever its conditions
  Span actions;   // Table::actions
  Span draw;      // Table::draw
  Span triggers;  // Table::transitions, in document order (checked before next)
  std::uint32_t next = kNoIndex;  // Table::transitions
  std::uint8_t flags = 0;
  SourceRef src;
  friend bool operator==(const FlatState&, const FlatState&) = default;
};

struct FlatBehaviour {
  std::uint32_t name = 0;  // Table::names
  std::uint64_t min_exec_ns = 0;
  float base = 0;  // applicability value= (the base)
  float reward = 0;
  std::uint8_t flags = 0;
  Span conditions;  // Table::conditions (applicability)
  Span children;    // Table::children
  Span states;      // Table::states
  std::uint32_t initial_state = kNoIndex;
  Span actions;  // Table::actions (direct actions, no FSA)
  Span draw;     // Table::draw
  // The Table::target_lists slot this behaviour's <init> declares, or kNoIndex. closestTarget and
  // mark_complete use the list of the nearest behaviour on the running path that declares one.
  std::uint32_t target_list = kNoIndex;
  SourceRef src;
  friend bool operator==(const FlatBehaviour&, const FlatBehaviour&) = default;
};

struct FlatTargetList {
  std::uint32_t owner = kNoIndex;  // the behaviour whose <init> declares it
  ObjectType of_type = ObjectType::obstacle;
  SortBy sort_by = SortBy::distance_ascending;
  std::uint8_t updatable = 0;
  friend bool operator==(const FlatTargetList&, const FlatTargetList&) = default;
};

struct Table {
  std::uint64_t source_hash = 0;
  std::vector<std::string> files;  // source paths, as given when flattening
  std::vector<std::string> names;  // behaviour and state names
  std::vector<FlatPosition> positions;
  std::vector<FlatTest> tests;
  std::vector<std::uint32_t> condition_tests;  // test indices, per condition
  std::vector<FlatCondition> conditions;
  std::vector<FlatTransition> transitions;
  std::vector<FlatAction> actions;
  std::vector<FlatDraw> draw;
  std::vector<FlatState> states;
  std::vector<FlatBehaviour> behaviours;
  std::vector<std::uint32_t> children;  // behaviour indices, per behaviour_list
  std::vector<FlatTargetList> target_lists;
  std::vector<std::uint32_t> roots;  // behaviours no behaviour_list refers to

  [[nodiscard]] std::string_view name(std::uint32_t id) const noexcept {
    return id < names.size() ? std::string_view(names[id]) : std::string_view("?");
  }
  [[nodiscard]] std::string_view behaviour_name(std::uint32_t b) const noexcept {
    return b < behaviours.size() ? name(behaviours[b].name) : std::string_view("-");
  }
  [[nodiscard]] std::string_view state_name(std::uint32_t s) const noexcept {
    return s < states.size() ? name(states[s].name) : std::string_view("-");
  }
  [[nodiscard]] std::uint32_t find_behaviour(std::string_view n) const noexcept;

  friend bool operator==(const Table&, const Table&) = default;
};

// Checks every index, span, enum and number of a table; a table from a file must pass before the
// engine sees it. Returns what is wrong, or nothing.
[[nodiscard]] std::optional<std::string> validate(const Table& t);
// The part of validate() that a correct flattening of a large enough behaviour set can fail: a
// size over its capacity (capacities.hpp). Says which, or nothing.
[[nodiscard]] std::optional<std::string> over_capacity(const Table& t);

}  // namespace archangel::behaviours
