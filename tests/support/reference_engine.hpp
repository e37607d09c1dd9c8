#pragma once
// A second, plain evaluator of the flat table, written from docs/behaviour-language.md ("How a
// cycle runs", and the elements' sections) rather than from behaviours/src/engine.cpp: it walks
// the Table's own arrays, recomputes every test, position and applicability where it is used,
// and keeps no memo, no compiled program, no raw views. It is the oracle for the engine: on the
// same inputs the engine's decision must be this one (tests/behaviours/reference_test.cpp; the
// fuzz targets that make tables, through tests/fuzz/run_engine.hpp; fuzz_world_frames on hostile
// frames). It shares with the engine only what the document defines by formula: the geometry
// helpers and shot_probability.
//
// Slow on purpose, and allocates as it goes (target lists are vectors): test code only.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/geometry.hpp>
#include <archangel/behaviours/table.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::test {

class ReferenceEngine {
 public:
  explicit ReferenceEngine(const behaviours::Table& table)
      : t_(table), runs_(table.behaviours.size()), lists_(table.target_lists.size()) {}

  // One cycle for one robot: fills `d` as behaviours::step does, bar the engine's own counters of
  // evaluated tests and positions (left 0).
  void step(const behaviours::RobotContext& ctx, const shm::WorldFrame& f, std::int64_t now,
            behaviours::Decision& d) {
    using behaviours::kNoIndex;
    ++cycle_;
    ctx_ = &ctx;
    f_ = &f;
    now_ = now;
    d_ = &d;
    d.intent = behaviours::Intent{};
    path_length_ = candidates_ = drawn_ = marked_ = transitions_ = 0;
    truncated_ = false;
    const bool id_ok = ctx.id < capacity::kRobotsPerTeam;
    const shm::ObjectState& me = f.team(ctx.team)[id_ok ? ctx.id : 0];
    self_found_ = id_ok && me.found != 0;
    self_ = {me.x, me.y};
    heading_ = me.theta;
    ball_found_ = f.ball.found != 0;
    ball_ = {f.ball.x, f.ball.y};
    if (ctx.root != kNoIndex) {
      run(ctx.root, 0, kNoIndex);
    } else if (!t_.roots.empty()) {
      // No root: the table's roots compete like the children of an unseen parent.
      const std::uint32_t chosen = select(t_.roots.data(), t_.roots.data() + t_.roots.size(), top_, kNoIndex, 0);
      top_.child = chosen;
      if (chosen != kNoIndex) run(chosen, 0, kNoIndex);
    }
    d.self_found = self_found_ ? 1 : 0;
    d.path_length = static_cast<std::uint8_t>(path_length_);
    d.candidate_count = static_cast<std::uint8_t>(candidates_);
    d.draw_count = static_cast<std::uint8_t>(drawn_);
    d.marked_count = static_cast<std::uint8_t>(marked_);
    d.transitions = static_cast<std::uint8_t>(transitions_);
    d.truncated = truncated_ ? 1 : 0;
    d.tests_evaluated = 0;
    d.positions_evaluated = 0;
  }

 private:
  struct Run {
    std::optional<std::uint64_t> last_cycle;  // the last cycle it was on the running path
    std::int64_t entered_ns = 0;
    std::int64_t state_entered_ns = 0;
    std::uint32_t state = behaviours::kNoIndex;
    std::uint32_t child = behaviours::kNoIndex;
    bool started = false;
  };
  struct Target {
    std::uint32_t id = 0;
    behaviours::Vec at;
    bool visited = false;
  };
  struct List {
    bool filled = false;
    std::vector<Target> targets;
  };
  struct Point {
    bool valid = false;
    bool has_orientation = false;
    behaviours::Vec p;
    float orientation = 0;
  };

  [[nodiscard]] bool ran_last_cycle(const Run& r) const { return r.last_cycle && *r.last_cycle + 1 == cycle_; }

  // ---- a behaviour on the running path ----

  void run(std::uint32_t b, std::uint32_t depth, std::uint32_t context) {
    using behaviours::kNoIndex;
    Run& r = runs_[b];
    const bool entered = !ran_last_cycle(r);
    if (entered) r.entered_ns = now_;
    r.last_cycle = cycle_;
    const behaviours::FlatBehaviour& fb = t_.behaviours[b];
    // closestTarget: the list of the nearest behaviour on the path that declares one.
    const std::uint32_t list = fb.target_list != kNoIndex ? fb.target_list : context;
    if (fb.target_list != kNoIndex) fill(fb.target_list);
    d_->path[depth] = b;
    d_->state[depth] = kNoIndex;
    path_length_ = depth + 1;
    draw(fb.draw);
    std::uint32_t forced = kNoIndex;
    const bool has_fsa = fb.states.count != 0;
    if (has_fsa) {
      forced = fsa(fb, r, entered, list);
      d_->state[depth] = r.state;
      draw(t_.states[r.state].draw);
    }
    std::uint32_t child = kNoIndex;
    if (depth + 1 < capacity::kBehaviourDepth) {
      if (forced != kNoIndex) {
        child = forced;
      } else if ((fb.flags & behaviours::flag::kUseList) != 0) {
        const std::uint32_t* kids = t_.children.data() + fb.children.first;
        child = select(kids, kids + fb.children.count, r, list, depth + 1);
      }
    }
    r.child = child;
    if (child != kNoIndex) {
      run(child, depth + 1, list);
      return;
    }
    act(has_fsa ? t_.states[r.state].actions : fb.actions, list);
  }

  // The task manager (thesis 3.2.5): minimum execution time, hysteresis, ties to the later-listed.
  std::uint32_t select(const std::uint32_t* first, const std::uint32_t* last, Run& parent, std::uint32_t list,
                       std::uint32_t depth) {
    using behaviours::kNoIndex;
    std::uint32_t running = parent.child;
    if (running != kNoIndex && !ran_last_cycle(runs_[running])) running = kNoIndex;
    std::uint32_t best = kNoIndex;
    float best_activation = 0;
    std::optional<float> running_activation;
    for (const std::uint32_t* c = first; c != last; ++c) {
      const float app = applicability(*c, list, depth);
      const float activation =
          app > 0 ? ctx_->weight_applicability * app + ctx_->weight_reward * t_.behaviours[*c].reward : 0;
      if (candidates_ < d_->candidates.size()) {
        d_->candidates[candidates_++] = {*c, depth, app, activation};
      } else {
        truncated_ = true;
      }
      if (!(app > 0)) continue;
      if (*c == running) running_activation = activation;
      if (best == kNoIndex || activation >= best_activation) {
        best = *c;
        best_activation = activation;
      }
    }
    if (running == kNoIndex) return best;
    if (now_ - runs_[running].entered_ns < static_cast<std::int64_t>(t_.behaviours[running].min_exec_ns)) {
      return running;
    }
    if (running_activation && best != running && !(best_activation > *running_activation + ctx_->hysteresis)) {
      return running;
    }
    return best;
  }

  float applicability(std::uint32_t b, std::uint32_t context, std::uint32_t depth) {
    const behaviours::FlatBehaviour& fb = t_.behaviours[b];
    const std::uint32_t list = fb.target_list != behaviours::kNoIndex ? fb.target_list : context;
    if ((fb.flags & behaviours::flag::kFromChildren) != 0) {  // the maximum of its children's
      float v = 0;
      if (depth < capacity::kBehaviourDepth) {
        for (std::uint32_t k = fb.children.first; k < fb.children.end(); ++k) {
          v = std::max(v, applicability(t_.children[k], list, depth + 1));
        }
      }
      return v;
    }
    float v = fb.base;
    for (std::uint32_t c = fb.conditions.first; c < fb.conditions.end(); ++c) {
      if (holds(c, list)) v += t_.conditions[c].delta;
    }
    return std::clamp(v, 0.0F, 1.0F);
  }

  // ---- FSA ----

  std::uint32_t fsa(const behaviours::FlatBehaviour& fb, Run& r, bool entered, std::uint32_t list) {
    using behaviours::FlatTransitionKind;
    using behaviours::kNoIndex;
    if (entered && (!r.started || (fb.flags & behaviours::flag::kAutoReset) != 0)) {
      r.started = true;
      enter(r, fb.initial_state, list);
    }
    const behaviours::FlatState& st = t_.states[r.state];
    const std::int64_t in_state = now_ - r.state_entered_ns;
    if (in_state >= static_cast<std::int64_t>(st.min_exec_ns)) {
      std::uint32_t to = kNoIndex;
      for (std::uint32_t k = st.triggers.first; k < st.triggers.end() && to == kNoIndex; ++k) {
        const behaviours::FlatTransition& x = t_.transitions[k];
        if (x.kind == FlatTransitionKind::trigger_state && fires(k, list)) to = x.target;
      }
      const bool too_long = st.max_exec_ns != 0 && in_state >= static_cast<std::int64_t>(st.max_exec_ns);
      if (to == kNoIndex && (too_long || fires(st.next, list))) to = t_.transitions[st.next].target;
      if (to != kNoIndex && to != r.state) enter(r, to, list);
    }
    const behaviours::FlatState& now_in = t_.states[r.state];
    for (std::uint32_t k = now_in.triggers.first; k < now_in.triggers.end(); ++k) {
      const behaviours::FlatTransition& x = t_.transitions[k];
      if (x.kind == FlatTransitionKind::trigger_child && fires(k, list)) return x.target;
    }
    return kNoIndex;
  }

  void enter(Run& r, std::uint32_t state, std::uint32_t list) {
    r.state = state;
    r.state_entered_ns = now_;
    ++transitions_;
    const behaviours::FlatState& st = t_.states[state];
    for (std::uint32_t k = st.actions.first; k < st.actions.end(); ++k) {
      if (t_.actions[k].kind == behaviours::ActionKind::mark_complete) mark(list);
    }
  }

  bool fires(std::uint32_t transition, std::uint32_t list) {
    const behaviours::FlatTransition& x = t_.transitions[transition];
    for (std::uint32_t c = x.conditions.first; c < x.conditions.end(); ++c) {
      if (holds(c, list)) return true;
    }
    return false;
  }

  // ---- conditions and tests ----

  bool holds(std::uint32_t condition, std::uint32_t list) {
    const behaviours::FlatCondition& c = t_.conditions[condition];
    if (c.met != 0) return true;
    if (c.tests.count == 0) return false;
    for (std::uint32_t k = c.tests.first; k < c.tests.end(); ++k) {
      if (!test(t_.condition_tests[k], list)) return false;
    }
    return true;
  }

  bool test(std::uint32_t index, std::uint32_t list) {
    namespace flag = behaviours::flag;
    const behaviours::FlatTest& x = t_.tests[index];
    const bool has_position = x.position < t_.positions.size();
    const bool has_rect = (x.flags & flag::kRect) != 0;
    behaviours::Vec at;
    switch (x.subject) {
      case behaviours::TestSubject::shot_on_goal: {
        if (!self_found_ || !ball_found_) return false;
        const float need = (x.flags & flag::kProbabilityIsLevel) != 0
                               ? ctx_->probability[static_cast<std::size_t>(x.level)]
                               : x.probability;
        return behaviours::shot_probability(*ctx_, self_, heading_, ball_, (x.flags & flag::kFacing) != 0) >= need;
      }
      case behaviours::TestSubject::robot:
        if (!self_found_) return false;
        at = self_;
        break;
      case behaviours::TestSubject::ball:
        if ((x.flags & flag::kFoundFalse) != 0) {
          // isFound="false" tests only that; with a place it can never hold.
          return !ball_found_ && !has_position && !has_rect;
        }
        if (!ball_found_) return false;
        at = ball_;
        break;
    }
    if (has_position) {
      const Point p = position(x.position, list);
      if (!p.valid) return false;
      const float d2 = behaviours::norm2(at - p.p);
      // A NaN distance fails neither comparison.
      if ((x.flags & flag::kWithin) != 0 && d2 > x.within * x.within) return false;
      if ((x.flags & flag::kFarther) != 0 && d2 <= x.farther * x.farther) return false;
    }
    if (has_rect) {
      const bool inside = at.x >= x.x0 && at.x <= x.x1 && at.y >= x.y0 && at.y <= x.y1;
      if (inside != ((x.flags & flag::kRectInside) != 0)) return false;
    }
    return true;
  }

  // ---- positions and references ----

  Point position(std::uint32_t index, std::uint32_t list) {
    using behaviours::OffsetLevel;
    using behaviours::PositionKind;
    const behaviours::FlatPosition& fp = t_.positions[index];
    switch (fp.kind) {
      case PositionKind::absolute:
        return {true, (fp.flags & behaviours::flag::kHasOrientation) != 0, {fp.x, fp.y}, fp.orientation};
      case PositionKind::reference:
        return reference(fp.reference, list);
      case PositionKind::relative_ref_focus:
      case PositionKind::relative_abs_focus:
        break;
    }
    const Point r = reference(fp.reference, list);
    const Point focus = fp.kind == PositionKind::relative_ref_focus ? reference(fp.focus_ref, list)
                                                                    : Point{true, false, {fp.x, fp.y}, 0};
    if (!r.valid || !focus.valid) return {};
    const bool level = (fp.flags & behaviours::flag::kOffsetIsLevel) != 0;
    if (level && fp.offset_level == OffsetLevel::midway) return {true, false, (r.p + focus.p) * 0.5F, 0};
    const behaviours::Vec away = r.p - focus.p;  // from the focus point through the reference
    const float len2 = behaviours::norm2(away);
    if (len2 < 1e-3F) return {};  // they coincide
    float d = level ? ctx_->offsets[static_cast<std::size_t>(fp.offset_level)] : fp.offset_mm;
    if (level && (fp.offset_level == OffsetLevel::close_in_front || fp.offset_level == OffsetLevel::in_front ||
                  fp.offset_level == OffsetLevel::far_in_front)) {
      d = -d;  // towards the focus point
    }
    return {true, false, reachable(r.p, away * (d / std::sqrt(len2))), 0};
  }

  [[nodiscard]] bool reachable_point(behaviours::Vec q) const {
    return q.x >= ctx_->reach_x0 && q.x <= ctx_->reach_x1 && q.y >= ctx_->reach_y0 && q.y <= ctx_->reach_y1;
  }

  // The offset turned, 5 degrees at a time (first one way, then the other), to the nearest
  // reachable direction; clamped into the reachable rectangle when no direction is.
  [[nodiscard]] behaviours::Vec reachable(behaviours::Vec ref, behaviours::Vec offset) const {
    if (reachable_point(ref + offset)) return ref + offset;
    const auto c = static_cast<float>(std::cos(5.0 * std::numbers::pi / 180.0));
    const auto s = static_cast<float>(std::sin(5.0 * std::numbers::pi / 180.0));
    behaviours::Vec left = offset;
    behaviours::Vec right = offset;
    for (int k = 0; k < 36; ++k) {
      left = behaviours::rotate(left, c, s);
      right = behaviours::rotate(right, c, -s);
      if (reachable_point(ref + left)) return ref + left;
      if (reachable_point(ref + right)) return ref + right;
    }
    const behaviours::Vec wanted = ref + offset;
    return {std::clamp(wanted.x, ctx_->reach_x0, ctx_->reach_x1), std::clamp(wanted.y, ctx_->reach_y0, ctx_->reach_y1)};
  }

  // Other robots of both teams in the order blue 0..15, yellow 0..15 (the target lists' ids).
  template <typename F>
  void each_other_robot(F&& f) const {
    for (std::uint32_t k = 0; k < 2 * capacity::kRobotsPerTeam; ++k) {
      const bool yellow = k >= capacity::kRobotsPerTeam;
      const std::uint32_t id = k % capacity::kRobotsPerTeam;
      if ((yellow ? shm::Team::yellow : shm::Team::blue) == ctx_->team && id == ctx_->id) continue;
      const shm::ObjectState& o = (yellow ? f_->yellow : f_->blue)[id];
      if (o.found != 0) f(k, o);
    }
  }

  Point reference(behaviours::Reference r, std::uint32_t list) {
    using behaviours::Reference;
    switch (r) {
      case Reference::self:
        return self_found_ ? Point{true, true, self_, heading_} : Point{};
      case Reference::ball:
        return ball_found_ ? Point{true, false, ball_, 0} : Point{};
      case Reference::closest_obstacle: {
        if (!self_found_) return {};
        Point best;
        float best_d2 = 0;
        for (const auto& o : f_->obstacles) {
          if (o.found == 0) continue;
          const float d2 = behaviours::norm2(behaviours::Vec{o.x, o.y} - self_);
          if (!best.valid || d2 < best_d2) {
            best = {true, false, {o.x, o.y}, 0};
            best_d2 = d2;
          }
        }
        return best;
      }
      case Reference::closest_robot: {
        if (!self_found_) return {};
        Point best;
        float best_d2 = 0;
        each_other_robot([&](std::uint32_t, const shm::ObjectState& o) {
          const float d2 = behaviours::norm2(behaviours::Vec{o.x, o.y} - self_);
          if (!best.valid || d2 < best_d2) {
            best = {true, true, {o.x, o.y}, o.theta};
            best_d2 = d2;
          }
        });
        return best;
      }
      case Reference::closest_target: {
        const Target* target = closest_target(list);
        return target != nullptr ? Point{true, false, target->at, 0} : Point{};
      }
      default:
        return {true, false, ctx_->fixed[static_cast<std::size_t>(r)], 0};
    }
  }

  // ---- target lists ----

  // Nearest (farthest, first) unvisited target of the list, or none.
  Target* closest_target(std::uint32_t list) {
    if (list == behaviours::kNoIndex) return nullptr;
    const behaviours::SortBy sort = t_.target_lists[list].sort_by;
    Target* best = nullptr;
    float best_d2 = 0;
    for (Target& target : lists_[list].targets) {
      if (target.visited) continue;
      if (sort == behaviours::SortBy::unsorted) return &target;
      if (!self_found_) return nullptr;
      const float d2 = behaviours::norm2(target.at - self_);
      if (best == nullptr ||
          (sort == behaviours::SortBy::distance_ascending ? d2 < best_d2 : d2 > best_d2)) {
        best = &target;
        best_d2 = d2;
      }
    }
    return best;
  }

  void mark(std::uint32_t list) {
    Target* target = closest_target(list);
    if (target == nullptr) return;
    target->visited = true;
    if (marked_ < d_->marked.size()) d_->marked[marked_++] = target->id;
  }

  // Filled the first time its behaviour runs, and while empty; refreshed every cycle if updatable.
  void fill(std::uint32_t slot) {
    List& list = lists_[slot];
    const behaviours::FlatTargetList& decl = t_.target_lists[slot];
    if (list.filled && decl.updatable == 0) return;
    const auto add = [&](std::uint32_t id, float x, float y) {
      for (Target& target : list.targets) {
        if (target.id != id) continue;
        if (decl.updatable != 0) target.at = {x, y};
        return;
      }
      if (list.targets.size() < capacity::kTargetsPerList) list.targets.push_back({id, {x, y}, false});
    };
    if (decl.of_type == behaviours::ObjectType::obstacle) {
      for (const auto& o : f_->obstacles) {
        if (o.found != 0) add(o.id, o.x, o.y);
      }
    } else {
      each_other_robot([&](std::uint32_t k, const shm::ObjectState& o) { add(k, o.x, o.y); });
    }
    list.filled = !list.targets.empty();
  }

  // ---- output ----

  // A draw span in document order; each pen colours what follows it (black before the first).
  void draw(behaviours::Span span) {
    behaviours::Colour colour = behaviours::Colour::black;
    std::size_t copied = 0;
    for (std::uint32_t k = span.first; k < span.end(); ++k) {
      const behaviours::FlatDraw& p = t_.draw[k];
      if (p.kind == behaviours::DrawKind::pen) {
        colour = p.colour;
        continue;
      }
      if (drawn_ + copied < d_->draw.size()) {
        d_->draw[drawn_ + copied] = {p.kind, colour, 0, p.a, p.b, p.c, p.d};
        ++copied;
      } else {
        truncated_ = true;
      }
    }
    drawn_ += static_cast<std::uint32_t>(copied);
  }

  void act(behaviours::Span span, std::uint32_t list) {
    behaviours::Intent& in = d_->intent;
    for (std::uint32_t k = span.first; k < span.end(); ++k) {
      const behaviours::FlatAction& a = t_.actions[k];
      switch (a.kind) {
        case behaviours::ActionKind::go_to: {
          const Point p = position(a.position, list);
          if (!p.valid) {
            in.unresolved = 1;
            break;
          }
          in.motion = behaviours::Intent::Motion::go_to;
          in.x = p.p.x;
          in.y = p.p.y;
          in.tolerance = (a.control & behaviours::flag::kWithinSet) != 0 ? a.within : ctx_->goto_tolerance;
          in.control = a.control;
          in.max_speed = a.max_speed;
          // Only an absolute position's orientation is a heading to take.
          if (p.has_orientation && t_.positions[a.position].kind == behaviours::PositionKind::absolute) {
            in.has_heading = 1;
            in.heading = p.orientation;
          }
          break;
        }
        case behaviours::ActionKind::turn: {
          const Point p = position(a.position, list);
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
        case behaviours::ActionKind::kick:
          in.kick = a.kick;
          break;
        case behaviours::ActionKind::mark_complete:
          break;  // when its state is entered
      }
    }
  }

  const behaviours::Table& t_;
  std::vector<Run> runs_;
  std::vector<List> lists_;
  Run top_;  // the unseen parent of the roots
  std::uint64_t cycle_ = 0;
  const behaviours::RobotContext* ctx_ = nullptr;
  const shm::WorldFrame* f_ = nullptr;
  std::int64_t now_ = 0;
  behaviours::Decision* d_ = nullptr;
  bool self_found_ = false;
  bool ball_found_ = false;
  bool truncated_ = false;
  behaviours::Vec self_;
  behaviours::Vec ball_;
  float heading_ = 0;
  std::uint32_t path_length_ = 0;
  std::uint32_t candidates_ = 0;
  std::uint32_t drawn_ = 0;
  std::uint32_t marked_ = 0;
  std::uint32_t transitions_ = 0;
};

// Two floats are the same when their bits are, or when both are NaN (a NaN's payload depends on
// the order of operands, which the document does not fix).
inline bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

// What differs between two decisions, or "" (the engine's counters of evaluated tests and
// positions are not compared; arrays compare up to their counts).
inline std::string decision_difference(const behaviours::Decision& a, const behaviours::Decision& b) {
  std::ostringstream why;
  const behaviours::Intent& x = a.intent;
  const behaviours::Intent& y = b.intent;
  if (x.motion != y.motion || x.has_heading != y.has_heading || x.has_face != y.has_face ||
      x.unresolved != y.unresolved || x.face_direction != y.face_direction || x.kick != y.kick ||
      x.control != y.control || !same_float(x.x, y.x) || !same_float(x.y, y.y) ||
      !same_float(x.tolerance, y.tolerance) || !same_float(x.heading, y.heading) || !same_float(x.face_x, y.face_x) ||
      !same_float(x.face_y, y.face_y) || !same_float(x.max_speed, y.max_speed)) {
    why << " intent (" << x.x << ", " << x.y << ", tolerance " << x.tolerance << ", face " << x.face_x << ", "
        << x.face_y << ", unresolved " << int{x.unresolved} << " / " << y.x << ", " << y.y << ", tolerance "
        << y.tolerance << ", face " << y.face_x << ", " << y.face_y << ", unresolved " << int{y.unresolved} << ")";
  }
  if (a.self_found != b.self_found) why << " self_found";
  if (a.path_length != b.path_length) why << " path_length " << int{a.path_length} << "/" << int{b.path_length};
  if (a.candidate_count != b.candidate_count) why << " candidate_count";
  if (a.draw_count != b.draw_count) why << " draw_count";
  if (a.marked_count != b.marked_count) why << " marked_count";
  if (a.transitions != b.transitions) why << " transitions " << int{a.transitions} << "/" << int{b.transitions};
  if (a.truncated != b.truncated) why << " truncated";
  for (std::size_t i = 0; i < a.path_length && i < b.path_length; ++i) {
    if (a.path[i] != b.path[i]) why << " path[" << i << "]";
    if (a.state[i] != b.state[i]) why << " state[" << i << "]";
  }
  for (std::size_t i = 0; i < a.candidate_count && i < b.candidate_count; ++i) {
    const behaviours::Candidate& p = a.candidates[i];
    const behaviours::Candidate& q = b.candidates[i];
    if (p.behaviour != q.behaviour || p.depth != q.depth || !same_float(p.applicability, q.applicability) ||
        !same_float(p.activation, q.activation)) {
      why << " candidate[" << i << "] (" << p.behaviour << " depth " << p.depth << " app " << p.applicability
          << " act " << p.activation << " / " << q.behaviour << " depth " << q.depth << " app " << q.applicability
          << " act " << q.activation << ")";
    }
  }
  for (std::size_t i = 0; i < a.draw_count && i < b.draw_count; ++i) {
    if (std::memcmp(&a.draw[i], &b.draw[i], sizeof a.draw[i]) != 0) why << " draw[" << i << "]";
  }
  for (std::size_t i = 0; i < a.marked_count && i < b.marked_count; ++i) {
    if (a.marked[i] != b.marked[i]) why << " marked[" << i << "]";
  }
  return why.str();
}

}  // namespace archangel::test
