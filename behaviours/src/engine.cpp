#include "archangel/behaviours/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>
#include <vector>

#include <archangel/config/diagnostics.hpp>

namespace archangel::behaviours {

namespace {

constexpr float kEpsilon = 1e-3F;
// What start-up may spend looking for the behaviour a misspelt root meant, per robot (letter pairs
// compared: a set of 4096 behaviours of 128-letter names would be 68 M).
constexpr std::size_t kRootSuggestionCells = 4'000'000;

bool is_in_front(OffsetLevel l) noexcept {
  return l == OffsetLevel::close_in_front || l == OffsetLevel::in_front || l == OffsetLevel::far_in_front;
}

}  // namespace

// ---- context --------------------------------------------------------------------------------

void set_field(const config::FieldConfig& f, RobotContext& ctx) {
  const auto at = [&](Reference r) -> Vec& { return ctx.fixed[static_cast<std::size_t>(r)]; };
  at(Reference::center_field) = {f.length / 2, f.width / 2};
  at(Reference::our_kickers_kickoff) = {f.our_kicker_kickoff.x, f.our_kicker_kickoff.y};
  at(Reference::our_goalkeepers_kickoff) = {f.our_goalkeeper_kickoff.x, f.our_goalkeeper_kickoff.y};
  at(Reference::our_goal_post1) = {0, f.goal_low()};
  at(Reference::our_goal_post2) = {0, f.goal_high()};
  at(Reference::their_goal_post1) = {f.length, f.goal_low()};
  at(Reference::their_goal_post2) = {f.length, f.goal_high()};
  at(Reference::our_goal_center) = {0, f.width / 2};
  at(Reference::their_goal_center) = {f.length, f.width / 2};
  ctx.goal_x = f.length;
  ctx.goal_low = f.goal_low();
  ctx.goal_high = f.goal_high();
  ctx.ball_radius = f.ball_radius;
}

void set_reach(const config::FieldConfig& f, float robot_radius, RobotContext& ctx) {
  const float margin = robot_radius + 70;  // motion keeps 60 mm off walls when braking
  ctx.reach_x0 = std::min(margin, f.length / 2);
  ctx.reach_y0 = std::min(margin, f.width / 2);
  ctx.reach_x1 = std::max(f.length - margin, f.length / 2);
  ctx.reach_y1 = std::max(f.width - margin, f.width / 2);
}

void set_kind(const config::RobotKindConfig& k, RobotContext& ctx) {
  std::copy(k.offsets.begin(), k.offsets.end(), ctx.offsets.begin());
  std::copy(k.probability.begin(), k.probability.end(), ctx.probability.begin());
  ctx.alignment_tolerance = k.alignment_tolerance_rad;
  ctx.facing_tolerance = k.facing_tolerance_rad;
  ctx.goto_tolerance = k.goto_tolerance;
}

bool make_context(const Table& table, const config::SystemConfig& cfg, const config::RobotConfig& robot,
                  RobotContext& out, std::string& why) {
  out = RobotContext{};
  out.team = robot.team;
  out.id = robot.id;
  set_field(cfg.field, out);
  const auto* kind = cfg.kind(robot.kind);
  if (kind == nullptr) {
    why = "robot '" + robot.name + "': unknown robot kind '" + robot.kind + "'";
    return false;
  }
  set_kind(*kind, out);
  set_reach(cfg.field, kind->radius, out);
  out.weight_applicability = cfg.task_manager.weight_applicability;
  out.weight_reward = cfg.task_manager.weight_reward;
  out.hysteresis = cfg.task_manager.hysteresis;
  if (!robot.root.empty()) {
    out.root = table.find_behaviour(robot.root);
    if (out.root == kNoIndex) {
      std::vector<std::string_view> names;
      for (std::uint32_t b = 0; b < table.behaviours.size(); ++b) names.push_back(table.behaviour_name(b));
      std::size_t budget = kRootSuggestionCells;
      why = "robot '" + robot.name + "': root behaviour '" + robot.root + "' is not in the behaviour set" +
            config::did_you_mean_text(config::nearest_name(robot.root, names, budget));
      return false;
    }
  }
  return true;
}

// ---- state ----------------------------------------------------------------------------------

EngineState::EngineState(const Table& table)
    : runs_(table.behaviours.size()),
      applicability_(table.behaviours.size()),
      lists_(table.target_lists.size()),
      test_known_((table.tests.size() + 63) / 64),
      test_true_((table.tests.size() + 63) / 64),
      position_known_((table.positions.size() + 63) / 64),
      memo_position_(table.positions.size()),
      behaviour_draw_(table.behaviours.size()),
      state_draw_(table.states.size()) {
  // Uses of each test and position; a position through closestTarget depends on the list in
  // context, so it (and any test of it) is never remembered.
  std::vector<std::uint8_t> test_uses(table.tests.size());
  const auto use = [](std::vector<std::uint8_t>& uses, std::uint32_t i) {
    if (i < uses.size() && uses[i] < 2) ++uses[i];
  };
  for (const auto i : table.condition_tests) use(test_uses, i);
  for (const auto& x : table.tests) use(memo_position_, x.position);
  for (const auto& a : table.actions) use(memo_position_, a.position);
  const auto by_context = [&](std::uint32_t pos) {
    if (pos >= table.positions.size()) return false;
    const FlatPosition& fp = table.positions[pos];
    return fp.reference == Reference::closest_target ||
           (fp.kind == PositionKind::relative_ref_focus && fp.focus_ref == Reference::closest_target);
  };
  for (std::size_t i = 0; i < memo_position_.size(); ++i) {
    memo_position_[i] = memo_position_[i] > 1 && !by_context(static_cast<std::uint32_t>(i)) ? 1 : 0;
  }
  {
    std::vector<std::uint8_t> listed(table.behaviours.size());  // as a child
    for (const auto b : table.children) use(listed, b);
    std::vector<std::uint8_t> asked = listed;  // as a child or a root
    for (const auto b : table.roots) use(asked, b);
    for (std::size_t b = 0; b < table.behaviours.size(); ++b) {
      const bool from_children = (table.behaviours[b].flags & flag::kFromChildren) != 0;
      if (asked[b] > 1 || (from_children && listed[b] > 0)) remember_applicability_ = true;
      if (from_children && asked[b] > 0) remember_if_roots_compete_ = true;
    }
  }
  // values_: the per-cycle slots and field references, the positions, then each constant point.
  position_slot_ = static_cast<std::uint32_t>(kFixedSlot + kReferenceNames.size());
  values_.resize(position_slot_ + table.positions.size());
  const auto decode = [&](std::uint32_t i) {
    TestOp op;
    if (i >= table.tests.size()) return op;  // a valid table has none: such a test never holds
    const FlatTest& x = table.tests[i];
    op.test = i;
    op.has_rect = (x.flags & flag::kRect) != 0 ? 1 : 0;
    op.rect_inside = (x.flags & flag::kRectInside) != 0 ? 1 : 0;
    op.x0 = x.x0;
    op.y0 = x.y0;
    op.x1 = x.x1;
    op.y1 = x.y1;
    op.has_distance = x.position < table.positions.size() ? 1 : 0;
    op.within2 = (x.flags & flag::kWithin) != 0 ? x.within * x.within : std::numeric_limits<float>::infinity();
    op.farther2 = (x.flags & flag::kFarther) != 0 ? x.farther * x.farther : -1.0F;
    switch (x.subject) {
      case TestSubject::robot: op.subject = kSelfSlot; break;
      case TestSubject::ball:
        if ((x.flags & flag::kFoundFalse) == 0) {
          op.subject = kBallSlot;
        } else if (op.has_distance == 0 && op.has_rect == 0) {
          op.subject = kBallMissingSlot;
        } else {  // isFound="false" holds only alone: with a place it can never hold
          op.subject = kNeverSlot;
        }
        break;
      case TestSubject::shot_on_goal:
        op.kind = TestOp::shot;
        op.has_distance = 0;
        op.memo = test_uses[i] > 1 ? 1 : 0;
        op.facing = (x.flags & flag::kFacing) != 0 ? 1 : 0;
        op.level_set = (x.flags & flag::kProbabilityIsLevel) != 0 ? 1 : 0;
        op.level = static_cast<std::uint8_t>(x.level);
        op.probability = x.probability;
        break;
    }
    if (op.has_distance == 0) {
      if (op.kind == TestOp::place) {
        op.kind = op.has_rect == 0 ? TestOp::found : op.rect_inside != 0 ? TestOp::rect_in : TestOp::rect_out;
      }
      return op;
    }
    const FlatPosition& fp = table.positions[x.position];
    const bool simple_ref = fp.kind == PositionKind::reference && fp.reference != Reference::closest_target &&
                            fp.reference != Reference::closest_obstacle && fp.reference != Reference::closest_robot;
    if (fp.kind == PositionKind::absolute) {
      op.target = static_cast<std::uint32_t>(values_.size());
      values_.push_back({1, 0, fp.x, fp.y, 0});
    } else if (simple_ref && fp.reference == Reference::self) {
      op.target = kSelfSlot;
    } else if (simple_ref && fp.reference == Reference::ball) {
      op.target = kBallSlot;
    } else if (simple_ref) {
      op.target = kFixedSlot + static_cast<std::uint32_t>(fp.reference);
      uses_fixed_ = true;
    } else {
      op.kind = TestOp::computed;
      op.position = x.position;
      op.target = position_slot_ + x.position;
      op.memo = test_uses[i] > 1 && !by_context(x.position) ? 1 : 0;
    }
    if (op.kind == TestOp::place && op.has_rect == 0) op.kind = TestOp::distance;
    return op;
  };
  // Conditions that can never hold (no tests, not met) are left out.
  const auto compile_conditions = [&](Span conditions) {
    Span out{static_cast<std::uint32_t>(programs_.size()), 0};
    for (std::uint32_t c = conditions.first; c < conditions.end() && c < table.conditions.size(); ++c) {
      const FlatCondition& fc = table.conditions[c];
      const auto first = programs_.size();
      if (fc.met != 0) {
        TestOp op;
        op.kind = TestOp::always;
        programs_.push_back(op);
      } else {
        for (std::uint32_t k = fc.tests.first; k < fc.tests.end() && k < table.condition_tests.size(); ++k) {
          programs_.push_back(decode(table.condition_tests[k]));
        }
      }
      if (programs_.size() == first) continue;
      programs_.back().last = 1;
      programs_.back().delta = fc.delta;
      for (auto k = first; k < programs_.size(); ++k) programs_[k].next = static_cast<std::uint32_t>(programs_.size());
    }
    out.count = static_cast<std::uint32_t>(programs_.size()) - out.first;
    return out;
  };
  applicability_program_.resize(table.behaviours.size());
  for (std::size_t b = 0; b < table.behaviours.size(); ++b) {
    applicability_program_[b] = compile_conditions(table.behaviours[b].conditions);
  }
  transition_program_.resize(table.transitions.size());
  for (std::size_t x = 0; x < table.transitions.size(); ++x) {
    transition_program_[x] = compile_conditions(table.transitions[x].conditions);
  }
  const auto resolve = [&](Span span) {
    Span out{static_cast<std::uint32_t>(draw_.size()), 0};
    Colour colour = Colour::black;
    for (std::uint32_t k = span.first; k < span.end() && k < table.draw.size(); ++k) {
      const FlatDraw& d = table.draw[k];
      if (d.kind == DrawKind::pen) {
        colour = d.colour;
      } else {
        draw_.push_back({d.kind, colour, 0, d.a, d.b, d.c, d.d});
        ++out.count;
      }
    }
    return out;
  };
  for (std::size_t b = 0; b < table.behaviours.size(); ++b) behaviour_draw_[b] = resolve(table.behaviours[b].draw);
  for (std::size_t st = 0; st < table.states.size(); ++st) state_draw_[st] = resolve(table.states[st].draw);
  shape_[0] = table.behaviours.size();
  shape_[1] = table.tests.size();
  shape_[2] = table.positions.size();
  shape_[3] = table.states.size();
  shape_[4] = table.target_lists.size();
  shape_[5] = table.conditions.size();
  shape_[6] = table.condition_tests.size();
  bound_.programs = programs_.data();
  bound_.applicability_program = applicability_program_.data();
  bound_.transition_program = transition_program_.data();
  bound_.values = values_.data();
  bound_.runs = runs_.data();
  bound_.applicability = applicability_.data();
  bound_.test_known = test_known_.data();
  bound_.test_true = test_true_.data();
  bound_.position_known = position_known_.data();
  bound_.position_values = values_.data() + position_slot_;
  bound_.memo_position = memo_position_.data();
  (void)bind(table);
}

bool EngineState::bind(const Table& t) noexcept {
  if (bound_.table == &t && bound_.behaviours == t.behaviours.data() && bound_.states == t.states.data() &&
      bound_.conditions == t.conditions.data()) {
    return true;
  }
  if (t.behaviours.size() != shape_[0] || t.tests.size() != shape_[1] || t.positions.size() != shape_[2] ||
      t.states.size() != shape_[3] || t.target_lists.size() != shape_[4] || t.conditions.size() != shape_[5] ||
      t.condition_tests.size() != shape_[6]) {
    bound_.table = nullptr;
    return false;
  }
  bound_.table = &t;
  bound_.positions = t.positions.data();
  bound_.conditions = t.conditions.data();
  bound_.transitions = t.transitions.data();
  bound_.actions = t.actions.data();
  bound_.states = t.states.data();
  bound_.behaviours = t.behaviours.data();
  bound_.children = t.children.data();
  return true;
}

void EngineState::reset() noexcept {
  std::fill(runs_.begin(), runs_.end(), Run{});
  std::fill(test_known_.begin(), test_known_.end(), 0);
  std::fill(test_true_.begin(), test_true_.end(), 0);
  std::fill(position_known_.begin(), position_known_.end(), 0);
  std::fill_n(values_.begin() + position_slot_, shape_[2], PositionValue{});
  std::fill(applicability_.begin(), applicability_.end(), ValueMemo{});
  std::fill(lists_.begin(), lists_.end(), TargetList{});
  virtual_root_ = Run{};
  cycle_ = 1;
  stamp_ = 0;
  stamp_key_ = 0;
  query_stamp_ = 0;
  closest_obstacle_ = -2;
  closest_robot_ = -2;
}

// ---- shot on goal -----------------------------------------------------------------------------

float shot_probability(const RobotContext& ctx, Vec robot, float heading, Vec ball, bool check_facing) noexcept {
  const Vec a = ball - robot;  // the direction a kick sends the ball
  if (norm2(a) < kEpsilon || a.x <= 0 || ball.x >= ctx.goal_x) return 0;
  const float lo = ctx.goal_low + ctx.ball_radius;
  const float hi = ctx.goal_high - ctx.ball_radius;
  if (hi <= lo) return 0;
  const float y_hit = ball.y + a.y * (ctx.goal_x - ball.x) / a.x;
  float error = 0;
  if (y_hit < lo || y_hit > hi) {
    const Vec nearest{ctx.goal_x, y_hit < lo ? lo : hi};
    error = angle_between(a, nearest - ball);
  }
  float p = 1.0F - error / ctx.alignment_tolerance;
  if (p <= 0) return 0;
  if (check_facing) {
    const float facing = std::fabs(wrap_angle(fast_atan2(a.y, a.x) - heading));
    const float q = 1.0F - facing / ctx.facing_tolerance;
    if (q <= 0) return 0;
    p *= q;
  }
  return p;
}

// ---- the step -----------------------------------------------------------------------------------

// The evaluator; kRemember: applicabilities are remembered for the stamp (see
// EngineState::remember_applicability_; two instances, chosen once per step). Hot-path notes: the
// table's and the state's arrays are reached through raw pointers held here; tests run as pre-decoded TestOps; only what the table uses more than once
// is memoised; the decision's byte-sized counters are kept here and written once at the end.
template <bool kRemember>
class Stepper {
 public:
  Stepper(const Table& t, const RobotContext& ctx, const shm::WorldFrame& f, std::int64_t now, EngineState& s,
          Decision& out) noexcept
      : t_(t), ctx_(ctx), f_(f), now_(now), s_(s), out_(out), b_(s.bound_) {}

  static bool bind(EngineState& s, const Table& t) noexcept { return s.bind(t); }
  static bool remembers(const EngineState& s, const RobotContext& ctx) noexcept {
    return s.remember_applicability_ || (ctx.root == kNoIndex && s.remember_if_roots_compete_);
  }

  void run() noexcept {
    ++s_.cycle_;
    cycle_ = s_.cycle_;
    new_stamp();
    out_.intent = Intent{};
    const shm::ObjectState& self = f_.team(ctx_.team)[ctx_.id < capacity::kRobotsPerTeam ? ctx_.id : 0];
    self_found_ = ctx_.id < capacity::kRobotsPerTeam && self.found != 0;
    self_ = {self.x, self.y};
    heading_ = self.theta;
    ball_found_ = f_.ball.found != 0;
    ball_ = {f_.ball.x, f_.ball.y};
    EngineState::PositionValue* slots = b_.values;
    slots[EngineState::kSelfSlot] = {self_found_ ? 1U : 0U, 1, self_.x, self_.y, heading_};
    slots[EngineState::kBallSlot] = {ball_found_ ? 1U : 0U, 0, ball_.x, ball_.y, 0};
    slots[EngineState::kBallMissingSlot].valid = ball_found_ ? 0U : 1U;
    if (s_.uses_fixed_) {
      for (std::size_t r = 0; r < ctx_.fixed.size(); ++r) {
        slots[EngineState::kFixedSlot + r] = {1, 0, ctx_.fixed[r].x, ctx_.fixed[r].y, 0};
      }
    }
    if (ctx_.root != kNoIndex) {
      behaviour(ctx_.root, 0, kNoIndex);
    } else {
      virtual_root();
    }
    out_.self_found = self_found_ ? 1 : 0;
    out_.path_length = static_cast<std::uint8_t>(path_length_);
    out_.candidate_count = static_cast<std::uint8_t>(candidate_count_);
    out_.draw_count = static_cast<std::uint8_t>(draw_count_);
    out_.marked_count = static_cast<std::uint8_t>(marked_count_);
    out_.transitions = static_cast<std::uint8_t>(transition_count_);
    out_.truncated = truncated_ ? 1 : 0;
    out_.tests_evaluated = tests_evaluated_;
    out_.positions_evaluated = positions_evaluated_;
  }

 private:
  // A memo is valid for one stamp: a new cycle, or a mark_complete (which moves closestTarget).
  void new_stamp() noexcept {
    clear(s_.test_known_);
    clear(s_.position_known_);
    if (++s_.stamp_ == 0) {
      for (auto& m : s_.applicability_) m.key = 0;
      s_.query_stamp_ = 0;
      s_.stamp_ = 1;
    }
    s_.stamp_key_ = static_cast<std::uint64_t>(s_.stamp_) << 32;
    stamp_key_ = s_.stamp_key_;
  }

  // Most tables have at most 64 tests and positions: one word, no memset call.
  static void clear(std::vector<std::uint64_t>& bits) noexcept {
    if (bits.size() == 1) {
      bits[0] = 0;
    } else if (!bits.empty()) {
      std::memset(bits.data(), 0, bits.size() * sizeof(std::uint64_t));
    }
  }

  [[nodiscard]] std::uint64_t key(std::uint32_t slot) const noexcept { return stamp_key_ | slot; }

  [[nodiscard]] bool was_on_path(const EngineState::Run& r) const noexcept { return r.on_path_cycle + 1 == cycle_; }

  // ---- world queries ----

  void refresh_queries() noexcept {
    if (s_.query_stamp_ != s_.stamp_) {
      s_.query_stamp_ = s_.stamp_;
      s_.closest_obstacle_ = -2;
      s_.closest_robot_ = -2;
    }
  }

  std::int32_t closest_obstacle() noexcept {
    refresh_queries();
    if (s_.closest_obstacle_ != -2) return s_.closest_obstacle_;
    std::int32_t best = -1;
    float best_d = 0;
    if (self_found_) {
      for (std::size_t i = 0; i < f_.obstacles.size(); ++i) {
        const auto& o = f_.obstacles[i];
        if (o.found == 0) continue;
        const float d = norm2(Vec{o.x, o.y} - self_);
        if (best < 0 || d < best_d) {
          best = static_cast<std::int32_t>(i);
          best_d = d;
        }
      }
    }
    return s_.closest_obstacle_ = best;
  }

  // Index over both teams: blue 0..15, yellow 16..31.
  std::int32_t closest_robot() noexcept {
    refresh_queries();
    if (s_.closest_robot_ != -2) return s_.closest_robot_;
    std::int32_t best = -1;
    float best_d = 0;
    if (self_found_) {
      for (std::size_t k = 0; k < 2 * capacity::kRobotsPerTeam; ++k) {
        const bool yellow = k >= capacity::kRobotsPerTeam;
        const std::size_t id = k % capacity::kRobotsPerTeam;
        if ((yellow ? shm::Team::yellow : shm::Team::blue) == ctx_.team && id == ctx_.id) continue;
        const auto& r = (yellow ? f_.yellow : f_.blue)[id];
        if (r.found == 0) continue;
        const float d = norm2(Vec{r.x, r.y} - self_);
        if (best < 0 || d < best_d) {
          best = static_cast<std::int32_t>(k);
          best_d = d;
        }
      }
    }
    return s_.closest_robot_ = best;
  }

  const shm::ObjectState& robot_at(std::int32_t k) const noexcept {
    const auto i = static_cast<std::size_t>(k);
    return i >= capacity::kRobotsPerTeam ? f_.yellow[i - capacity::kRobotsPerTeam] : f_.blue[i];
  }

  // The current closestTarget of a list: its index, or -1.
  std::int32_t closest_target(std::uint32_t slot) noexcept {
    if (slot == kNoIndex) return -1;
    const auto& list = s_.lists_[slot];
    const SortBy sort = t_.target_lists[slot].sort_by;
    std::int32_t best = -1;
    float best_d = 0;
    for (std::uint8_t i = 0; i < list.count; ++i) {
      const auto& target = list.targets[i];
      if (target.visited != 0) continue;
      if (sort == SortBy::unsorted) return i;
      if (!self_found_) return -1;
      const float d = norm2(Vec{target.x, target.y} - self_);
      const bool better = sort == SortBy::distance_ascending ? d < best_d : d > best_d;
      if (best < 0 || better) {
        best = i;
        best_d = d;
      }
    }
    return best;
  }

  struct Point {
    bool valid = false;
    bool has_orientation = false;
    Vec p;
    float orientation = 0;
  };

  Point reference(Reference r, std::uint32_t slot) noexcept {
    switch (r) {
      case Reference::self:
        if (self_found_) return {true, true, self_, heading_};
        return {};
      case Reference::ball:
        if (ball_found_) return {true, false, ball_, 0};
        return {};
      case Reference::closest_obstacle: {
        const auto i = closest_obstacle();
        if (i < 0) return {};
        const auto& o = f_.obstacles[static_cast<std::size_t>(i)];
        return {true, false, {o.x, o.y}, 0};
      }
      case Reference::closest_robot: {
        const auto i = closest_robot();
        if (i < 0) return {};
        const auto& o = robot_at(i);
        return {true, true, {o.x, o.y}, o.theta};
      }
      case Reference::closest_target: {
        const auto i = closest_target(slot);
        if (i < 0) return {};
        const auto& target = s_.lists_[slot].targets[static_cast<std::size_t>(i)];
        return {true, false, {target.x, target.y}, 0};
      }
      default:
        return {true, false, ctx_.fixed[static_cast<std::size_t>(r)], 0};
    }
  }

  // The position's value this stamp; written into b_.position_values and returned from there.
  const EngineState::PositionValue& position(std::uint32_t index, std::uint32_t slot) noexcept {
    EngineState::PositionValue& v = b_.position_values[index];
    const std::uint64_t bit = std::uint64_t{1} << (index % 64);
    std::uint64_t& known = b_.position_known[index / 64];
    const bool memo = b_.memo_position[index] != 0;
    if (memo && (known & bit) != 0) return v;
    ++positions_evaluated_;
    const FlatPosition& fp = b_.positions[index];
    Point p;
    switch (fp.kind) {
      case PositionKind::absolute:
        p = {true, (fp.flags & flag::kHasOrientation) != 0, {fp.x, fp.y}, fp.orientation};
        break;
      case PositionKind::reference:
        p = reference(fp.reference, slot);
        break;
      case PositionKind::relative_ref_focus:
      case PositionKind::relative_abs_focus: {
        const Point r = reference(fp.reference, slot);
        const Point focus = fp.kind == PositionKind::relative_ref_focus ? reference(fp.focus_ref, slot)
                                                                         : Point{true, false, {fp.x, fp.y}, 0};
        if (!r.valid || !focus.valid) break;
        const bool level = (fp.flags & flag::kOffsetIsLevel) != 0;
        if (level && fp.offset_level == OffsetLevel::midway) {
          p = {true, false, (r.p + focus.p) * 0.5F, 0};
          break;
        }
        const Vec away = r.p - focus.p;  // from the focus point through the reference
        const float len2 = norm2(away);
        if (len2 < kEpsilon) break;
        float d = level ? ctx_.offsets[static_cast<std::size_t>(fp.offset_level)] : fp.offset_mm;
        if (level && is_in_front(fp.offset_level)) d = -d;
        p = {true, false, reachable(r.p, away * (d / std::sqrt(len2))), 0};
        break;
      }
    }
    v = {p.valid ? 1U : 0U, p.has_orientation ? 1U : 0U, p.p.x, p.p.y, p.orientation};
    if (memo) known |= bit;
    return v;
  }

  [[nodiscard]] bool inside_reach(Vec q) const noexcept {
    return q.x >= ctx_.reach_x0 && q.x <= ctx_.reach_x1 && q.y >= ctx_.reach_y0 && q.y <= ctx_.reach_y1;
  }

  // reference + offset, or, when no robot can reach that point (behind a ball at a wall), the
  // reachable point at the same distance from the reference in the nearest direction (turning
  // the offset 5 degrees at a time); clamped into the field only if no direction is reachable.
  [[nodiscard]] Vec reachable(Vec reference, Vec offset) const noexcept {
    const Vec wanted = reference + offset;
    if (inside_reach(wanted)) return wanted;
    constexpr float kCos = 0.9961946981F;  // cos and sin of 5 degrees, each the nearest float
    constexpr float kSin = 0.0871557427F;
    Vec left = offset;
    Vec right = offset;
    for (int step = 0; step < 36; ++step) {
      left = rotate(left, kCos, kSin);
      right = rotate(right, kCos, -kSin);
      if (inside_reach(reference + left)) return reference + left;
      if (inside_reach(reference + right)) return reference + right;
    }
    return {std::clamp(wanted.x, ctx_.reach_x0, ctx_.reach_x1), std::clamp(wanted.y, ctx_.reach_y0, ctx_.reach_y1)};
  }

  // ---- tests and conditions ----

  // The two comparisons of a robot or ball test, on a found subject: in the test's rectangle, and
  // no farther than within / farther than fartherThan from a found target (a NaN distance holds).
  [[nodiscard]] static bool in_rect(const EngineState::PositionValue& at, const EngineState::TestOp& x) noexcept {
    return at.x >= x.x0 && at.x <= x.x1 && at.y >= x.y0 && at.y <= x.y1;
  }
  [[nodiscard]] static bool distance_holds(const EngineState::PositionValue& at, const EngineState::PositionValue& to,
                                           const EngineState::TestOp& x) noexcept {
    const float d2 = norm2(Vec{at.x, at.y} - Vec{to.x, to.y});
    return !(d2 > x.within2 || d2 <= x.farther2);
  }

  // A robot or ball test: the subject is found, within/farther than the target, in/out of the rectangle.
  [[nodiscard]] bool place(const EngineState::TestOp& x) const noexcept {
    const EngineState::PositionValue& at = b_.values[x.subject];
    if (at.valid == 0) return false;
    if (x.has_distance != 0) {
      const EngineState::PositionValue& to = b_.values[x.target];
      if (to.valid == 0 || !distance_holds(at, to, x)) return false;
    }
    return x.has_rect == 0 || in_rect(at, x) == (x.rect_inside != 0);
  }

  // A test that is dearer than a few comparisons: a shot, or one against a computed position; remembered
  // for the stamp when the table uses it more than once.
  bool dear_test(const EngineState::TestOp& x, std::uint32_t slot) noexcept {
    const std::uint64_t bit = std::uint64_t{1} << (x.test % 64);
    const std::size_t word = x.test / 64;
    if (x.memo != 0 && (b_.test_known[word] & bit) != 0) return (b_.test_true[word] & bit) != 0;
    ++tests_evaluated_;
    bool v = false;
    if (x.kind == EngineState::TestOp::shot) {
      if (self_found_ && ball_found_) {
        const float need = x.level_set != 0 ? ctx_.probability[x.level] : x.probability;
        v = shot_probability(ctx_, self_, heading_, ball_, x.facing != 0) >= need;
      }
    } else if (b_.values[x.subject].valid != 0) {
      (void)position(x.position, slot);  // into values_[x.target]
      v = place(x);
    }
    if (x.memo != 0) {
      b_.test_known[word] |= bit;
      if (v) {
        b_.test_true[word] |= bit;
      } else {
        b_.test_true[word] &= ~bit;
      }
    }
    return v;
  }

  bool test(const EngineState::TestOp& x, std::uint32_t slot) noexcept {
    using Op = EngineState::TestOp;
    const EngineState::PositionValue& at = b_.values[x.subject];
    switch (x.kind) {
      case Op::found:
        ++tests_evaluated_;
        return at.valid != 0;
      case Op::rect_in:
        ++tests_evaluated_;
        return at.valid != 0 && in_rect(at, x);
      case Op::rect_out:
        ++tests_evaluated_;
        return at.valid != 0 && !in_rect(at, x);
      case Op::distance: {
        ++tests_evaluated_;
        const EngineState::PositionValue& to = b_.values[x.target];
        return at.valid != 0 && to.valid != 0 && distance_holds(at, to, x);
      }
      case Op::place:
        ++tests_evaluated_;
        return place(x);
      case Op::always:
        return true;
      case Op::shot:
      case Op::computed:
        break;
    }
    return dear_test(x, slot);
  }

  // Runs a compiled list of conditions: `sum` plus the deltas of those that hold, in order, or
  // (kAny) 1 as soon as one holds.
  template <bool kAny>
  float conditions(Span program, std::uint32_t slot, float sum = 0) noexcept {
    const EngineState::TestOp* const ops = b_.programs;
    std::uint32_t k = program.first;
    const std::uint32_t end = program.end();
    while (k < end) {
      const EngineState::TestOp& x = ops[k];
      if (!test(x, slot)) {
        k = x.next;
        continue;
      }
      if (x.last != 0) {
        if constexpr (kAny) return 1;
        sum += x.delta;
      }
      ++k;
    }
    return sum;
  }

  bool fires(std::uint32_t transition, std::uint32_t slot) noexcept {
    return conditions<true>(b_.transition_program[transition], slot) != 0;
  }

  [[nodiscard]] std::uint32_t slot_of(const FlatBehaviour& fb, std::uint32_t context) const noexcept {
    return fb.target_list != kNoIndex ? fb.target_list : context;
  }

  float applicability(std::uint32_t b, std::uint32_t context, std::uint32_t depth) noexcept {
    const FlatBehaviour& fb = b_.behaviours[b];
    const std::uint32_t slot = slot_of(fb, context);
    if constexpr (kRemember) {
      const auto& m = b_.applicability[b];
      if (m.key == key(slot)) return m.value;
    }
    float v = 0;
    if ((fb.flags & flag::kFromChildren) != 0) {
      if (depth < capacity::kBehaviourDepth) {
        for (std::uint32_t k = fb.children.first; k < fb.children.end(); ++k) {
          v = std::max(v, applicability(b_.children[k], slot, depth + 1));
        }
      }
    } else {
      v = std::clamp(conditions<false>(b_.applicability_program[b], slot, fb.base), 0.0F, 1.0F);
    }
    if constexpr (kRemember) b_.applicability[b] = {key(slot), v};
    return v;
  }

  // ---- target lists ----

  void fill_list(std::uint32_t slot) noexcept {
    auto& list = s_.lists_[slot];
    const FlatTargetList& decl = t_.target_lists[slot];
    if (list.filled != 0 && decl.updatable == 0) return;
    bool changed = false;
    const auto add_or_update = [&](std::uint32_t id, float x, float y) {
      for (std::uint8_t i = 0; i < list.count; ++i) {
        auto& target = list.targets[i];
        if (target.id == id) {
          if (decl.updatable != 0 && (target.x != x || target.y != y)) {
            target.x = x;
            target.y = y;
            changed = true;
          }
          return;
        }
      }
      if (list.count < list.targets.size()) {
        list.targets[list.count++] = {id, x, y, 0};
        changed = true;
      }
    };
    if (decl.of_type == ObjectType::obstacle) {
      for (const auto& o : f_.obstacles) {
        if (o.found != 0) add_or_update(o.id, o.x, o.y);
      }
    } else {
      for (std::size_t k = 0; k < 2 * capacity::kRobotsPerTeam; ++k) {
        const bool yellow = k >= capacity::kRobotsPerTeam;
        const std::size_t id = k % capacity::kRobotsPerTeam;
        if ((yellow ? shm::Team::yellow : shm::Team::blue) == ctx_.team && id == ctx_.id) continue;
        const auto& r = (yellow ? f_.yellow : f_.blue)[id];
        if (r.found != 0) add_or_update(static_cast<std::uint32_t>(k), r.x, r.y);
      }
    }
    list.filled = list.count > 0 ? 1 : 0;
    // closestTarget may have moved: what was remembered from the list before (a parent's
    // applicability taken from this behaviour's children, earlier this cycle) is stale.
    if (changed) new_stamp();
  }

  void mark_closest(std::uint32_t slot) noexcept {
    const auto i = closest_target(slot);
    if (i < 0) return;
    auto& target = s_.lists_[slot].targets[static_cast<std::size_t>(i)];
    target.visited = 1;
    if (marked_count_ < out_.marked.size()) out_.marked[marked_count_++] = target.id;
    new_stamp();  // closestTarget moved: every memo is stale
  }

  // ---- selection, FSA, actions ----

  void enter_state(EngineState::Run& r, std::uint32_t state, std::uint32_t slot) noexcept {
    r.state = state;
    r.state_entered_ns = now_;
    ++transition_count_;
    const FlatState& st = b_.states[state];
    if ((st.flags & flag::kMarksComplete) != 0) {
      for (std::uint32_t k = st.actions.first; k < st.actions.end(); ++k) {
        if (b_.actions[k].kind == ActionKind::mark_complete) mark_closest(slot);
      }
    }
  }

  // Runs the FSA of a behaviour on the path; returns a child forced by trigger_child_behaviour.
  std::uint32_t fsa(const FlatBehaviour& fb, EngineState::Run& r, bool entered, std::uint32_t slot) noexcept {
    if (entered && (r.started == 0 || (fb.flags & flag::kAutoReset) != 0)) {
      r.started = 1;
      enter_state(r, fb.initial_state, slot);
    }
    const FlatState& st = b_.states[r.state];
    const std::int64_t in_state = now_ - r.state_entered_ns;
    if (in_state >= static_cast<std::int64_t>(st.min_exec_ns)) {
      std::uint32_t to = kNoIndex;
      for (std::uint32_t k = st.triggers.first; k < st.triggers.end() && to == kNoIndex; ++k) {
        const FlatTransition& x = b_.transitions[k];
        if (x.kind == FlatTransitionKind::trigger_state && fires(k, slot)) to = x.target;
      }
      // Past its maximum time the state's next_state fires whatever its conditions say.
      const FlatTransition& next = b_.transitions[st.next];
      const bool timed_out = st.max_exec_ns != 0 && in_state >= static_cast<std::int64_t>(st.max_exec_ns);
      if (to == kNoIndex && (timed_out || fires(st.next, slot))) to = next.target;
      if (to != kNoIndex && to != r.state) enter_state(r, to, slot);
    }
    const FlatState& now_state = b_.states[r.state];
    for (std::uint32_t k = now_state.triggers.first; k < now_state.triggers.end(); ++k) {
      const FlatTransition& x = b_.transitions[k];
      if (x.kind == FlatTransitionKind::trigger_child && fires(k, slot)) return x.target;
    }
    return kNoIndex;
  }

  // The task manager: picks the child to run below a parent (thesis 3.2.5).
  std::uint32_t select(const std::uint32_t* first, const std::uint32_t* last, EngineState::Run& parent,
                       std::uint32_t slot, std::uint32_t depth) noexcept {
    std::uint32_t incumbent = parent.child;
    if (incumbent != kNoIndex && !was_on_path(b_.runs[incumbent])) incumbent = kNoIndex;
    std::uint32_t best = kNoIndex;
    float best_act = 0;
    float incumbent_act = -1;  // < 0: the incumbent is not a candidate
    const float wa = ctx_.weight_applicability;
    const float wr = ctx_.weight_reward;
    for (const std::uint32_t* c = first; c != last; ++c) {
      const std::uint32_t b = *c;
      const float app = applicability(b, slot, depth);
      const float act = app > 0 ? wa * app + wr * b_.behaviours[b].reward : 0;
      if (candidate_count_ < out_.candidates.size()) {
        out_.candidates[candidate_count_++] = {b, depth, app, act};
      } else {
        truncated_ = true;
      }
      if (app <= 0) continue;
      if (b == incumbent) incumbent_act = act;
      if (best == kNoIndex || act >= best_act) {  // ties: the later-listed wins
        best = b;
        best_act = act;
      }
    }
    if (incumbent != kNoIndex) {
      const auto& r = b_.runs[incumbent];
      if (now_ - r.entered_ns < static_cast<std::int64_t>(b_.behaviours[incumbent].min_exec_ns)) return incumbent;
      if (incumbent_act >= 0 && best != incumbent && !(best_act > incumbent_act + ctx_.hysteresis)) return incumbent;
    }
    return best;
  }

  // Copies resolved primitives (EngineState::draw_) into the decision.
  void draw(Span span) noexcept {
    if (span.count == 0) return;
    const std::size_t room = out_.draw.size() - draw_count_;
    std::size_t n = span.count;
    if (n > room) {
      n = room;
      truncated_ = true;
    }
    std::copy_n(s_.draw_.data() + span.first, n, out_.draw.data() + draw_count_);
    draw_count_ += static_cast<std::uint32_t>(n);
  }

  void actions(Span span, std::uint32_t slot) noexcept {
    Intent& in = out_.intent;
    for (std::uint32_t k = span.first; k < span.end(); ++k) {
      const FlatAction& a = b_.actions[k];
      switch (a.kind) {
        case ActionKind::go_to: {
          const EngineState::PositionValue& p = position(a.position, slot);
          if (p.valid == 0) {
            in.unresolved = 1;
            break;
          }
          in.motion = Intent::Motion::go_to;
          in.x = p.x;
          in.y = p.y;
          in.tolerance = (a.control & flag::kWithinSet) != 0 ? a.within : ctx_.goto_tolerance;
          in.control = a.control;
          in.max_speed = a.max_speed;
          // An absolute target's orientation is the heading to take; a reference's is not.
          if (p.has_orientation != 0 && b_.positions[a.position].kind == PositionKind::absolute) {
            in.has_heading = 1;
            in.heading = p.orientation;
          }
          break;
        }
        case ActionKind::turn: {
          const EngineState::PositionValue& p = position(a.position, slot);
          if (p.valid == 0) {
            in.unresolved = 1;
            break;
          }
          in.has_face = 1;
          in.face_x = p.x;
          in.face_y = p.y;
          in.face_direction = a.direction;
          break;
        }
        case ActionKind::kick:
          in.kick = a.kick;
          break;
        case ActionKind::mark_complete:
          break;  // runs when its state is entered
      }
    }
  }

  [[gnu::flatten]] void behaviour(std::uint32_t b, std::uint32_t depth, std::uint32_t context) noexcept {
    EngineState::Run& r = b_.runs[b];
    const bool entered = !was_on_path(r);
    if (entered) r.entered_ns = now_;
    r.on_path_cycle = cycle_;
    const FlatBehaviour& fb = b_.behaviours[b];
    const std::uint32_t slot = slot_of(fb, context);
    if (fb.target_list != kNoIndex) fill_list(fb.target_list);
    out_.path[depth] = b;
    out_.state[depth] = kNoIndex;
    path_length_ = depth + 1;
    draw(s_.behaviour_draw_[b]);
    std::uint32_t forced = kNoIndex;
    const bool has_fsa = fb.states.count != 0;
    if (has_fsa) {
      forced = fsa(fb, r, entered, slot);
      out_.state[depth] = r.state;
      draw(s_.state_draw_[r.state]);
    }
    std::uint32_t child = kNoIndex;
    if (depth + 1 < capacity::kBehaviourDepth) {
      if (forced != kNoIndex) {
        child = forced;
      } else if ((fb.flags & flag::kUseList) != 0) {
        const std::uint32_t* kids = b_.children + fb.children.first;
        child = select(kids, kids + fb.children.count, r, slot, depth + 1);
      }
    }
    r.child = child;
    if (child != kNoIndex) {
      behaviour(child, depth + 1, slot);
      return;
    }
    actions(has_fsa ? b_.states[r.state].actions : fb.actions, slot);
  }

  // No configured root: the table's roots compete like the children of an unseen parent.
  void virtual_root() noexcept {
    if (t_.roots.empty()) return;
    const std::uint32_t* first = t_.roots.data();
    const std::uint32_t chosen = select(first, first + t_.roots.size(), s_.virtual_root_, kNoIndex, 0);
    s_.virtual_root_.child = chosen;
    if (chosen != kNoIndex) behaviour(chosen, 0, kNoIndex);
  }

  const Table& t_;
  const RobotContext& ctx_;
  const shm::WorldFrame& f_;
  const std::int64_t now_;
  EngineState& s_;
  Decision& out_;
  const EngineState::Bound b_;  // a copy: the evaluator's arrays
  std::uint64_t cycle_ = 0;
  std::uint64_t stamp_key_ = 0;
  bool self_found_ = false;
  bool ball_found_ = false;
  bool truncated_ = false;
  Vec self_;
  Vec ball_;
  float heading_ = 0;
  std::uint32_t path_length_ = 0;
  std::uint32_t candidate_count_ = 0;
  std::uint32_t draw_count_ = 0;
  std::uint32_t marked_count_ = 0;
  std::uint32_t transition_count_ = 0;
  std::uint32_t tests_evaluated_ = 0;
  std::uint32_t positions_evaluated_ = 0;
};

void step(const Table& table, const RobotContext& ctx, const shm::WorldFrame& frame, std::int64_t now_ns,
          EngineState& state, Decision& out) noexcept {
  if (!Stepper<true>::bind(state, table)) {  // not the table this state was made for: decide nothing
    out.intent = Intent{};
    out.intent.unresolved = 1;
    out.path_length = out.candidate_count = out.draw_count = out.marked_count = out.transitions = out.truncated = 0;
    out.tests_evaluated = out.positions_evaluated = 0;
    return;
  }
  if (Stepper<true>::remembers(state, ctx)) {
    Stepper<true>(table, ctx, frame, now_ns, state, out).run();
  } else {
    Stepper<false>(table, ctx, frame, now_ns, state, out).run();
  }
}

}  // namespace archangel::behaviours
