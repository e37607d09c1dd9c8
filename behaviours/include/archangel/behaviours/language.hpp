#pragma once
// The vocabulary of the behaviour language (thesis appendix A plus what its figures use): every
// enumerated value with its one XML spelling. The parser, the flat table, the dumps, the engine and
// docs/behaviour-language.md all use these tables, so a spelling exists in exactly one place.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace archangel::behaviours {

template <typename E>
struct Spelling {
  std::string_view name;
  E value;
};

// Named places in the world model (thesis 3.2.6, appendix A `reference`).
enum class Reference : std::uint8_t {
  closest_target,
  self,
  ball,
  closest_obstacle,
  closest_robot,
  center_field,
  our_kickers_kickoff,
  our_goalkeepers_kickoff,
  our_goal_post1,
  our_goal_post2,
  their_goal_post1,
  their_goal_post2,
  our_goal_center,
  their_goal_center,
};
inline constexpr std::array<Spelling<Reference>, 14> kReferenceNames{{
    {"closestTarget", Reference::closest_target},
    {"World::self", Reference::self},
    {"World::ball", Reference::ball},
    {"World::closestObstacle", Reference::closest_obstacle},
    {"World::closestRobot", Reference::closest_robot},
    {"World::centerField", Reference::center_field},
    {"World::ourKickersKickoffPosition", Reference::our_kickers_kickoff},
    {"World::ourGoalkeepersKickoffPosition", Reference::our_goalkeepers_kickoff},
    {"World::ourGoalPost1", Reference::our_goal_post1},
    {"World::ourGoalPost2", Reference::our_goal_post2},
    {"World::theirGoalPost1", Reference::their_goal_post1},
    {"World::theirGoalPost2", Reference::their_goal_post2},
    {"World::ourGoalCenter", Reference::our_goal_center},
    {"World::theirGoalCenter", Reference::their_goal_center},
}};
// Descriptive offsets of relative positions (`offsetPos`), mapped to millimetres per robot kind by
// the configuration. "behind" = beyond the reference, on the line from the focus point through it;
// "in front" = from the reference towards the focus point; "midway" = halfway between the two.
enum class OffsetLevel : std::uint8_t {
  close_behind,
  behind,
  far_behind,
  close_in_front,
  in_front,
  far_in_front,
  midway,
};
inline constexpr std::array<Spelling<OffsetLevel>, 7> kOffsetNames{{
    {"closeBehind", OffsetLevel::close_behind},
    {"behind", OffsetLevel::behind},
    {"farBehind", OffsetLevel::far_behind},
    {"closeInFront", OffsetLevel::close_in_front},
    {"inFront", OffsetLevel::in_front},
    {"farInFront", OffsetLevel::far_in_front},
    {"midway", OffsetLevel::midway},
}};
inline constexpr std::size_t kOffsetLevels = kOffsetNames.size();

// `probability` of <shot_on_goal>: a named level (numbers per robot kind in the configuration) or a
// number in [0, 1].
enum class ProbabilityLevel : std::uint8_t { very_low, low, medium, high, very_high };
inline constexpr std::array<Spelling<ProbabilityLevel>, 5> kProbabilityNames{{
    {"veryLow", ProbabilityLevel::very_low},
    {"low", ProbabilityLevel::low},
    {"medium", ProbabilityLevel::medium},
    {"high", ProbabilityLevel::high},
    {"veryHigh", ProbabilityLevel::very_high},
}};
inline constexpr std::size_t kProbabilityLevels = kProbabilityNames.size();

enum class KickType : std::uint8_t { none, forward, straight, reverse, spin_left, spin_right };
inline constexpr std::array<Spelling<KickType>, 5> kKickNames{{
    {"forward", KickType::forward},
    {"straight", KickType::straight},
    {"reverse", KickType::reverse},
    {"spinKickLeft", KickType::spin_left},
    {"spinKickRight", KickType::spin_right},
}};

enum class TurnDirection : std::uint8_t { towards, away_from };
inline constexpr std::array<Spelling<TurnDirection>, 2> kTurnNames{{
    {"towards", TurnDirection::towards},
    {"awayFrom", TurnDirection::away_from},
}};

// The Qt global colours of the thesis prototype (appendix A `pen colour`).
enum class Colour : std::uint8_t {
  white, black, red, dark_red, green, dark_green, blue, dark_blue, cyan, dark_cyan,
  magenta, dark_magenta, yellow, dark_yellow, gray, dark_gray, light_gray,
};
inline constexpr std::array<Spelling<Colour>, 17> kColourNames{{
    {"white", Colour::white},           {"black", Colour::black},         {"red", Colour::red},
    {"darkRed", Colour::dark_red},      {"green", Colour::green},         {"darkGreen", Colour::dark_green},
    {"blue", Colour::blue},             {"darkBlue", Colour::dark_blue},  {"cyan", Colour::cyan},
    {"darkCyan", Colour::dark_cyan},    {"magenta", Colour::magenta},     {"darkMagenta", Colour::dark_magenta},
    {"yellow", Colour::yellow},         {"darkYellow", Colour::dark_yellow}, {"gray", Colour::gray},
    {"darkGray", Colour::dark_gray},    {"lightGray", Colour::light_gray},
}};

// Objects a <target_list> can be filled from (`ofType`).
enum class ObjectType : std::uint8_t { obstacle, robot };
inline constexpr std::array<Spelling<ObjectType>, 2> kObjectTypeNames{{
    {"obstacle", ObjectType::obstacle},
    {"robot", ObjectType::robot},
}};

enum class SortBy : std::uint8_t { distance_ascending, distance_descending, unsorted };
inline constexpr std::array<Spelling<SortBy>, 3> kSortNames{{
    {"distanceAscending", SortBy::distance_ascending},
    {"distanceDescending", SortBy::distance_descending},
    {"unsorted", SortBy::unsorted},
}};

enum class PositionKind : std::uint8_t { absolute, reference, relative_ref_focus, relative_abs_focus };
inline constexpr std::array<Spelling<PositionKind>, 4> kPositionElementNames{{
    {"absolute_position", PositionKind::absolute},
    {"reference_position", PositionKind::reference},
    {"relative_ref_focus_position", PositionKind::relative_ref_focus},
    {"relative_abs_focus_position", PositionKind::relative_abs_focus},
}};

enum class TestSubject : std::uint8_t { robot, ball, shot_on_goal };
inline constexpr std::array<Spelling<TestSubject>, 3> kTestNames{{
    {"robot", TestSubject::robot},
    {"ball", TestSubject::ball},
    {"shot_on_goal", TestSubject::shot_on_goal},
}};

enum class DrawKind : std::uint8_t { pen, line, rect };

enum class ActionKind : std::uint8_t { go_to, turn, kick, mark_complete };

template <typename E, std::size_t N>
[[nodiscard]] constexpr std::string_view name_of(const std::array<Spelling<E>, N>& table, E value) noexcept {
  for (const auto& s : table) {
    if (s.value == value) return s.name;
  }
  return "?";
}
template <typename E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> parse_name(const std::array<Spelling<E>, N>& table,
                                                    std::string_view name) noexcept {
  for (const auto& s : table) {
    if (s.name == name) return s.value;
  }
  return std::nullopt;
}

[[nodiscard]] constexpr std::string_view to_string(Reference r) noexcept { return name_of(kReferenceNames, r); }
[[nodiscard]] constexpr std::string_view to_string(OffsetLevel o) noexcept { return name_of(kOffsetNames, o); }
[[nodiscard]] constexpr std::string_view to_string(ProbabilityLevel p) noexcept {
  return name_of(kProbabilityNames, p);
}
[[nodiscard]] constexpr std::string_view to_string(KickType k) noexcept {
  return k == KickType::none ? std::string_view("none") : name_of(kKickNames, k);
}
[[nodiscard]] constexpr std::string_view to_string(TurnDirection t) noexcept { return name_of(kTurnNames, t); }
[[nodiscard]] constexpr std::string_view to_string(Colour c) noexcept { return name_of(kColourNames, c); }
[[nodiscard]] constexpr std::string_view to_string(ObjectType o) noexcept { return name_of(kObjectTypeNames, o); }
[[nodiscard]] constexpr std::string_view to_string(SortBy s) noexcept { return name_of(kSortNames, s); }
[[nodiscard]] constexpr std::string_view to_string(PositionKind p) noexcept {
  return name_of(kPositionElementNames, p);
}
[[nodiscard]] constexpr std::string_view to_string(TestSubject t) noexcept { return name_of(kTestNames, t); }

}  // namespace archangel::behaviours
