#include "archangel/behaviours/engine.hpp"

#include <algorithm>
#include <cmath>

namespace archangel::behaviours {

namespace {

constexpr float kEpsilon = 1e-3F;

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
      why = "robot '" + robot.name + "': root behaviour '" + robot.root + "' is not in the behaviour set";
      return false;
    }
  }
  return true;
}

// ---- state ----------------------------------------------------------------------------------

EngineState::EngineState(const Table& table)
    : runs_(table.behaviours.size()),
      positions_(table.positions.size()),
      tests_(table.tests.size()),
      applicability_(table.behaviours.size()),
      lists_(table.target_lists.size()) {}

void EngineState::reset() noexcept {
  std::fill(runs_.begin(), runs_.end(), Run{});
  std::fill(positions_.begin(), positions_.end(), PositionMemo{});
  std::fill(tests_.begin(), tests_.end(), TestMemo{});
  std::fill(applicability_.begin(), applicability_.end(), ValueMemo{});
  std::fill(lists_.begin(), lists_.end(), TargetList{});
  virtual_root_ = Run{};
  cycle_ = 1;
  stamp_ = 0;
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

class Stepper {
 public:
  Stepper(const Table& t, const RobotContext& ctx, const shm::WorldFrame& f, std::int64_t now, EngineState& s,
          Decision& out) noexcept
      : t_(t), ctx_(ctx), f_(f), now_(now), s_(s), out_(out) {}

  void run() noexcept {
    ++s_.cycle_;
    new_stamp();
    begin_output();
    const shm::ObjectState& self = f_.team(ctx_.team)[ctx_.id < capacity::kRobotsPerTeam ? ctx_.id : 0];
    self_found_ = ctx_.id < capacity::kRobotsPerTeam && self.found != 0;
    self_ = {self.x, self.y};
    heading_ = self.theta;
    out_.self_found = self_found_ ? 1 : 0;
    if (ctx_.root != kNoIndex) {
      behaviour(ctx_.root, 0, kNoIndex);
    } else {
      virtual_root();
    }
  }

 private:
  // A memo is valid for one stamp: a new cycle, or a mark_complete (which moves closestTarget).
  void new_stamp() noexcept {
    if (++s_.stamp_ == 0) {
      for (auto& m : s_.positions_) m.stamp = 0;
      for (auto& m : s_.tests_) m.stamp = 0;
      for (auto& m : s_.applicability_) m.stamp = 0;
      s_.query_stamp_ = 0;
      s_.stamp_ = 1;
    }
  }

  void begin_output() noexcept {
    out_.intent = Intent{};
    out_.path_length = 0;
    out_.candidate_count = 0;
    out_.draw_count = 0;
    out_.marked_count = 0;
    out_.transitions = 0;
    out_.truncated = 0;
    out_.tests_evaluated = 0;
    out_.positions_evaluated = 0;
  }

  [[nodiscard]] bool was_on_path(const EngineState::Run& r) const noexcept {
    return r.on_path_cycle + 1 == s_.cycle_;
  }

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
        if (f_.ball.found != 0) return {true, false, {f_.ball.x, f_.ball.y}, 0};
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

  Point position(std::uint32_t index, std::uint32_t slot) noexcept {
    auto& m = s_.positions_[index];
    if (m.stamp == s_.stamp_ && m.slot == slot) {
      return {m.valid != 0, m.has_orientation != 0, {m.x, m.y}, m.orientation};
    }
    ++out_.positions_evaluated;
    const FlatPosition& fp = t_.positions[index];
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
    m = {s_.stamp_, slot, static_cast<std::uint8_t>(p.valid), static_cast<std::uint8_t>(p.has_orientation), p.p.x,
         p.p.y, p.orientation};
    return p;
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
    constexpr float kCos = 0.99619470F;  // 5 degrees
    constexpr float kSin = 0.08715574F;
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

  static bool place_ok(const FlatTest& x, Vec at, const Point& target) noexcept {
    if (x.position != kNoIndex) {
      if (!target.valid) return false;
      const float d2 = norm2(at - target.p);
      if ((x.flags & flag::kWithin) != 0 && d2 > x.within * x.within) return false;
      if ((x.flags & flag::kFarther) != 0 && d2 <= x.farther * x.farther) return false;
    }
    if ((x.flags & flag::kRect) != 0) {
      const bool inside = at.x >= x.x0 && at.x <= x.x1 && at.y >= x.y0 && at.y <= x.y1;
      if (inside != ((x.flags & flag::kRectInside) != 0)) return false;
    }
    return true;
  }

  bool test(std::uint32_t index, std::uint32_t slot) noexcept {
    auto& m = s_.tests_[index];
    if (m.stamp == s_.stamp_ && m.slot == slot) return m.value != 0;
    ++out_.tests_evaluated;
    const FlatTest& x = t_.tests[index];
    bool v = false;
    switch (x.subject) {
      case TestSubject::robot:
        v = self_found_ && place_ok(x, self_, x.position != kNoIndex ? position(x.position, slot) : Point{});
        break;
      case TestSubject::ball: {
        const bool found = f_.ball.found != 0;
        if ((x.flags & flag::kFoundFalse) != 0) {
          v = !found && x.position == kNoIndex && (x.flags & flag::kRect) == 0;
        } else if (!found) {
          v = false;
        } else {
          v = place_ok(x, {f_.ball.x, f_.ball.y}, x.position != kNoIndex ? position(x.position, slot) : Point{});
        }
        break;
      }
      case TestSubject::shot_on_goal: {
        if (!self_found_ || f_.ball.found == 0) break;
        const float need = (x.flags & flag::kProbabilityIsLevel) != 0
                               ? ctx_.probability[static_cast<std::size_t>(x.level)]
                               : x.probability;
        v = shot_probability(ctx_, self_, heading_, {f_.ball.x, f_.ball.y}, (x.flags & flag::kFacing) != 0) >= need;
        break;
      }
    }
    m = {s_.stamp_, slot, static_cast<std::uint8_t>(v)};
    return v;
  }

  bool holds(const FlatCondition& c, std::uint32_t slot) noexcept {
    if (c.met != 0) return true;
    if (c.tests.count == 0) return false;
    for (std::uint32_t k = c.tests.first; k < c.tests.end(); ++k) {
      if (!test(t_.condition_tests[k], slot)) return false;
    }
    return true;
  }

  bool fires(const FlatTransition& x, std::uint32_t slot) noexcept {
    for (std::uint32_t k = x.conditions.first; k < x.conditions.end(); ++k) {
      if (holds(t_.conditions[k], slot)) return true;
    }
    return false;
  }

  [[nodiscard]] std::uint32_t slot_of(std::uint32_t b, std::uint32_t context) const noexcept {
    const std::uint32_t own = t_.behaviours[b].target_list;
    return own != kNoIndex ? own : context;
  }

  float applicability(std::uint32_t b, std::uint32_t context, std::uint32_t depth) noexcept {
    const std::uint32_t slot = slot_of(b, context);
    auto& m = s_.applicability_[b];
    if (m.stamp == s_.stamp_ && m.slot == slot) return m.value;
    const FlatBehaviour& fb = t_.behaviours[b];
    float v = 0;
    if ((fb.flags & flag::kFromChildren) != 0) {
      if (depth < capacity::kBehaviourDepth) {
        for (std::uint32_t k = fb.children.first; k < fb.children.end(); ++k) {
          v = std::max(v, applicability(t_.children[k], slot, depth + 1));
        }
      }
    } else {
      v = fb.base;
      for (std::uint32_t k = fb.conditions.first; k < fb.conditions.end(); ++k) {
        const FlatCondition& c = t_.conditions[k];
        if (holds(c, slot)) v += c.delta;
      }
      v = std::clamp(v, 0.0F, 1.0F);
    }
    m = {s_.stamp_, slot, v};
    return v;
  }

  // ---- target lists ----

  void fill_list(std::uint32_t slot) noexcept {
    auto& list = s_.lists_[slot];
    const FlatTargetList& decl = t_.target_lists[slot];
    if (list.filled != 0 && decl.updatable == 0) return;
    const auto add_or_update = [&](std::uint32_t id, float x, float y) {
      for (std::uint8_t i = 0; i < list.count; ++i) {
        if (list.targets[i].id == id) {
          if (decl.updatable != 0) {
            list.targets[i].x = x;
            list.targets[i].y = y;
          }
          return;
        }
      }
      if (list.count < list.targets.size()) list.targets[list.count++] = {id, x, y, 0};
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
  }

  void mark_closest(std::uint32_t slot) noexcept {
    const auto i = closest_target(slot);
    if (i < 0) return;
    auto& target = s_.lists_[slot].targets[static_cast<std::size_t>(i)];
    target.visited = 1;
    if (out_.marked_count < out_.marked.size()) out_.marked[out_.marked_count++] = target.id;
    new_stamp();  // closestTarget moved: every memo is stale
  }

  // ---- selection, FSA, actions ----

  void enter_state(EngineState::Run& r, std::uint32_t state, std::uint32_t slot) noexcept {
    r.state = state;
    r.state_entered_ns = now_;
    ++out_.transitions;
    const FlatState& st = t_.states[state];
    if ((st.flags & flag::kMarksComplete) != 0) {
      for (std::uint32_t k = st.actions.first; k < st.actions.end(); ++k) {
        if (t_.actions[k].kind == ActionKind::mark_complete) mark_closest(slot);
      }
    }
  }

  // Runs the FSA of a behaviour on the path; returns a child forced by trigger_child_behaviour.
  std::uint32_t fsa(std::uint32_t b, EngineState::Run& r, bool entered, std::uint32_t slot) noexcept {
    const FlatBehaviour& fb = t_.behaviours[b];
    if (fb.states.count == 0) return kNoIndex;
    if (entered && (r.started == 0 || (fb.flags & flag::kAutoReset) != 0)) {
      r.started = 1;
      enter_state(r, fb.initial_state, slot);
    }
    const FlatState& st = t_.states[r.state];
    const std::int64_t in_state = now_ - r.state_entered_ns;
    if (in_state >= static_cast<std::int64_t>(st.min_exec_ns)) {
      std::uint32_t to = kNoIndex;
      for (std::uint32_t k = st.triggers.first; k < st.triggers.end() && to == kNoIndex; ++k) {
        const FlatTransition& x = t_.transitions[k];
        if (x.kind == FlatTransitionKind::trigger_state && fires(x, slot)) to = x.target;
      }
      // Past its maximum time the state's next_state fires whatever its conditions say.
      const bool timed_out = st.max_exec_ns != 0 && in_state >= static_cast<std::int64_t>(st.max_exec_ns);
      if (to == kNoIndex && (timed_out || fires(t_.transitions[st.next], slot))) to = t_.transitions[st.next].target;
      if (to != kNoIndex && to != r.state) enter_state(r, to, slot);
    }
    const FlatState& now_state = t_.states[r.state];
    for (std::uint32_t k = now_state.triggers.first; k < now_state.triggers.end(); ++k) {
      const FlatTransition& x = t_.transitions[k];
      if (x.kind == FlatTransitionKind::trigger_child && fires(x, slot)) return x.target;
    }
    return kNoIndex;
  }

  void record(std::uint32_t b, std::uint32_t depth, float app, float act) noexcept {
    if (out_.candidate_count >= out_.candidates.size()) {
      out_.truncated = 1;
      return;
    }
    out_.candidates[out_.candidate_count++] = {b, depth, app, act};
  }

  // The task manager: picks the child to run below a parent (thesis 3.2.5).
  std::uint32_t select(const std::uint32_t* first, const std::uint32_t* last, EngineState::Run& parent,
                       std::uint32_t slot, std::uint32_t depth) noexcept {
    std::uint32_t incumbent = parent.child;
    if (incumbent != kNoIndex && !was_on_path(s_.runs_[incumbent])) incumbent = kNoIndex;
    std::uint32_t best = kNoIndex;
    float best_act = 0;
    float incumbent_act = -1;  // < 0: the incumbent is not a candidate
    for (const std::uint32_t* c = first; c != last; ++c) {
      const float app = applicability(*c, slot, depth);
      const float act = app > 0 ? ctx_.weight_applicability * app + ctx_.weight_reward * t_.behaviours[*c].reward : 0;
      record(*c, depth, app, act);
      if (app <= 0) continue;
      if (*c == incumbent) incumbent_act = act;
      if (best == kNoIndex || act >= best_act) {  // ties: the later-listed wins
        best = *c;
        best_act = act;
      }
    }
    if (incumbent != kNoIndex) {
      const auto& r = s_.runs_[incumbent];
      if (now_ - r.entered_ns < static_cast<std::int64_t>(t_.behaviours[incumbent].min_exec_ns)) return incumbent;
      if (incumbent_act >= 0 && best != incumbent && !(best_act > incumbent_act + ctx_.hysteresis)) return incumbent;
    }
    return best;
  }

  void draw(Span span) noexcept {
    Colour colour = Colour::black;
    for (std::uint32_t k = span.first; k < span.end(); ++k) {
      const FlatDraw& d = t_.draw[k];
      if (d.kind == DrawKind::pen) {
        colour = d.colour;
        continue;
      }
      if (out_.draw_count >= out_.draw.size()) {
        out_.truncated = 1;
        return;
      }
      out_.draw[out_.draw_count++] = {d.kind, colour, 0, d.a, d.b, d.c, d.d};
    }
  }

  void actions(Span span, std::uint32_t slot) noexcept {
    Intent& in = out_.intent;
    for (std::uint32_t k = span.first; k < span.end(); ++k) {
      const FlatAction& a = t_.actions[k];
      switch (a.kind) {
        case ActionKind::go_to: {
          const Point p = position(a.position, slot);
          if (!p.valid) {
            in.unresolved = 1;
            break;
          }
          in.motion = Intent::Motion::go_to;
          in.x = p.p.x;
          in.y = p.p.y;
          in.tolerance = (a.control & flag::kWithinSet) != 0 ? a.within : ctx_.goto_tolerance;
          in.control = a.control;
          in.max_speed = a.max_speed;
          // An absolute target's orientation is the heading to take; a reference's is not.
          if (p.has_orientation && t_.positions[a.position].kind == PositionKind::absolute) {
            in.has_heading = 1;
            in.heading = p.orientation;
          }
          break;
        }
        case ActionKind::turn: {
          const Point p = position(a.position, slot);
          if (!p.valid) {
            in.unresolved = 1;
            break;
          }
          in.has_face = 1;
          in.face_x = p.p.x;
          in.face_y = p.p.y;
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

  void behaviour(std::uint32_t b, std::uint32_t depth, std::uint32_t context) noexcept {
    EngineState::Run& r = s_.runs_[b];
    const bool entered = !was_on_path(r);
    if (entered) r.entered_ns = now_;
    r.on_path_cycle = s_.cycle_;
    const FlatBehaviour& fb = t_.behaviours[b];
    const std::uint32_t slot = slot_of(b, context);
    if (fb.target_list != kNoIndex) fill_list(fb.target_list);
    out_.path[depth] = b;
    out_.state[depth] = kNoIndex;
    out_.path_length = static_cast<std::uint8_t>(depth + 1);
    draw(fb.draw);
    const std::uint32_t forced = fsa(b, r, entered, slot);
    if (fb.states.count != 0) {
      out_.state[depth] = r.state;
      draw(t_.states[r.state].draw);
    }
    std::uint32_t child = kNoIndex;
    if (depth + 1 < capacity::kBehaviourDepth) {
      if (forced != kNoIndex) {
        child = forced;
      } else if ((fb.flags & flag::kUseList) != 0) {
        const std::uint32_t* kids = t_.children.data() + fb.children.first;
        child = select(kids, kids + fb.children.count, r, slot, depth + 1);
      }
    }
    r.child = child;
    if (child != kNoIndex) {
      behaviour(child, depth + 1, slot);
      return;
    }
    if (fb.states.count != 0) {
      actions(t_.states[r.state].actions, slot);
    } else {
      actions(fb.actions, slot);
    }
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
  bool self_found_ = false;
  Vec self_;
  float heading_ = 0;
};

void step(const Table& table, const RobotContext& ctx, const shm::WorldFrame& frame, std::int64_t now_ns,
          EngineState& state, Decision& out) noexcept {
  Stepper(table, ctx, frame, now_ns, state, out).run();
}

}  // namespace archangel::behaviours
