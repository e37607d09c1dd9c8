#pragma once
// The goal-scoring behaviours of behaviours/library/goal_scoring written directly in C++, with the
// engine's semantics (docs/behaviour-language.md) and no table: the baseline the engine is
// measured against. It produces what the engine produces, a whole Decision (the intent and the
// cycle report the controller publishes: path, states, candidates, drawing), because a
// hand-written controller that replaced the table would have to report the same.
// tests/behaviours/handwritten_test.cpp checks, on frames recorded from the simulator, that its
// decisions are the engine's, so the comparison measures the same work.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/geometry.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::bench {

class HandWrittenGoalScoring {
 public:
  // The table is only asked for the numbers the report uses for behaviours and states.
  HandWrittenGoalScoring(const behaviours::Table& table, const behaviours::RobotContext& ctx) : ctx_(ctx) {
    root_ = table.find_behaviour("shooting");
    index_[0] = table.find_behaviour("goBackHome");
    index_[1] = table.find_behaviour("moveBehindBallAndAim");
    index_[2] = table.find_behaviour("kickForward");
    const auto state = [&](int child, std::string_view name) {
      const auto& b = table.behaviours[index_[child]];
      for (std::uint32_t k = b.states.first; k < b.states.end(); ++k) {
        if (table.state_name(k) == name) return k;
      }
      return behaviours::kNoIndex;
    };
    go_behind_ = state(1, "goBehind");
    aim_ = state(1, "aim");
    kick_ = state(2, "kick");
    backup_ = state(2, "backup");
  }

  enum Child : int { kNone = -1, kGoBackHome = 0, kMoveBehind = 1, kKick = 2 };

  // One cycle; fills the decision like engine step() does (bar the engine's own counters).
  void step(const shm::WorldFrame& f, std::int64_t now, behaviours::Decision& d) noexcept {
    using behaviours::Vec;
    d.intent = behaviours::Intent{};
    behaviours::Intent& out = d.intent;
    std::uint8_t transitions = 0;
    const auto& me = f.team(ctx_.team)[ctx_.id];
    const bool self = me.found != 0;
    const Vec p{me.x, me.y};
    const bool found = f.ball.found != 0;
    const Vec b{f.ball.x, f.ball.y};
    const bool in_goal = found && b.x >= 2741 && b.x <= 2941 && b.y >= 435 && b.y <= 1085;
    const bool on_field = found && b.x >= 0 && b.x <= 2740 && b.y >= 0 && b.y <= 1520;
    // The set-up point: 160 mm behind the ball as seen from their goal centre, turned until
    // reachable (the engine's rule for relative positions).
    bool behind_ok = false;
    Vec behind{};
    if (found) {
      const Vec away = b - ctx_.fixed[static_cast<std::size_t>(behaviours::Reference::their_goal_center)];
      const float len2 = behaviours::norm2(away);
      if (len2 >= 1e-3F) {
        behind = reachable(b, away * (ctx_.offsets[static_cast<std::size_t>(behaviours::OffsetLevel::behind)] /
                                      std::sqrt(len2)));
        behind_ok = true;
      }
    }
    const auto within = [&](Vec q, float r) { return self && behaviours::norm2(p - q) <= r * r; };

    // Applicabilities (goBackHome, moveBehindBallAndAim, kickForward), in list order.
    float app[3];
    app[0] = std::min((in_goal ? 0.9F : 0.0F) + (found && !on_field ? 0.9F : 0.0F) + (!found ? 0.9F : 0.0F), 1.0F);
    app[1] = on_field && !in_goal ? 0.3F : 0.0F;
    app[2] = 0;
    if (within(b, 200.0F) && found &&
        behaviours::shot_probability(ctx_, p, me.theta, b, true) >= ctx_.probability[3]) {
      app[2] = 0.45F;
    }
    static constexpr std::int64_t kMinExec[3] = {300'000'000, 200'000'000, 150'000'000};
    int best = kNone;
    float best_act = 0;
    float incumbent_act = -1;
    for (int c = 0; c < 3; ++c) {
      const float act = app[c] > 0 ? ctx_.weight_applicability * app[c] + ctx_.weight_reward * 1.0F : 0;
      d.candidates[static_cast<std::size_t>(c)] = {index_[c], 1, app[c], act};
      if (app[c] <= 0) continue;
      if (c == child_) incumbent_act = act;
      if (best == kNone || act >= best_act) {
        best = c;
        best_act = act;
      }
    }
    int chosen = best;
    if (child_ != kNone) {
      if (now - entered_ < kMinExec[child_]) {
        chosen = child_;
      } else if (incumbent_act >= 0 && best != child_ && !(best_act > incumbent_act + ctx_.hysteresis)) {
        chosen = child_;
      }
    }
    const bool entered = chosen != child_;
    if (entered) entered_ = now;
    child_ = chosen;
    d.self_found = self ? 1 : 0;
    d.candidate_count = 3;
    d.draw_count = 0;
    d.marked_count = 0;
    d.truncated = 0;
    d.path[0] = root_;
    d.state[0] = behaviours::kNoIndex;
    d.path_length = chosen == kNone ? 1 : 2;
    if (chosen != kNone) {
      d.path[1] = index_[chosen];
      d.state[1] = behaviours::kNoIndex;
    }

    switch (chosen) {
      case kGoBackHome:
        d.draw[0] = {behaviours::DrawKind::rect, behaviours::Colour::blue, 0, 980, 740, 40, 40};
        d.draw_count = 1;
        out.motion = behaviours::Intent::Motion::go_to;
        out.x = 1000;
        out.y = 760;
        out.tolerance = 50;
        out.has_heading = 1;
        out.heading = 0;
        out.control = behaviours::flag::kAvoidBallSet | behaviours::flag::kAvoidBall | behaviours::flag::kWithinSet;
        break;
      case kMoveBehind: {
        if (entered) enter(move_state_, move_since_, 0, now, transitions);
        if (move_state_ == 0 && behind_ok && within(behind, 50)) {
          enter(move_state_, move_since_, 1, now, transitions);
        } else if (move_state_ == 1 && behind_ok && self && !within(behind, 90)) {
          enter(move_state_, move_since_, 0, now, transitions);
        }
        d.state[1] = move_state_ == 0 ? go_behind_ : aim_;
        if (!behind_ok) {
          out.unresolved = 1;
        } else {
          out.motion = behaviours::Intent::Motion::go_to;
          out.x = behind.x;
          out.y = behind.y;
          out.tolerance = move_state_ == 0 ? ctx_.goto_tolerance : 20;
          out.control = behaviours::flag::kAvoidBallSet | behaviours::flag::kAvoidBall |
                        (move_state_ == 1 ? behaviours::flag::kWithinSet : 0);
        }
        if (move_state_ == 1) {
          if (found) {
            out.has_face = 1;
            out.face_x = b.x;
            out.face_y = b.y;
          } else {
            out.unresolved = 1;
          }
        }
        break;
      }
      case kKick: {
        if (entered) enter(kick_state_, kick_since_, 0, now, transitions);
        if (now - kick_since_ >= 70'000'000) {
          if (kick_state_ == 0 && (in_goal || !found)) {
            enter(kick_state_, kick_since_, 1, now, transitions);
          } else if (kick_state_ == 1) {
            enter(kick_state_, kick_since_, 0, now, transitions);
          }
        }
        d.state[1] = kick_state_ == 0 ? kick_ : backup_;
        out.kick = kick_state_ == 0 ? behaviours::KickType::forward : behaviours::KickType::reverse;
        break;
      }
      default: break;
    }
    d.transitions = transitions;
  }

 private:
  static void enter(int& state, std::int64_t& since, int to, std::int64_t now, std::uint8_t& transitions) noexcept {
    state = to;
    since = now;
    ++transitions;
  }

  [[nodiscard]] behaviours::Vec reachable(behaviours::Vec ref, behaviours::Vec offset) const noexcept {
    const auto inside = [&](behaviours::Vec q) {
      return q.x >= ctx_.reach_x0 && q.x <= ctx_.reach_x1 && q.y >= ctx_.reach_y0 && q.y <= ctx_.reach_y1;
    };
    const behaviours::Vec wanted = ref + offset;
    if (inside(wanted)) return wanted;
    behaviours::Vec left = offset;
    behaviours::Vec right = offset;
    for (int step = 0; step < 36; ++step) {
      left = behaviours::rotate(left, 0.9961946981F, 0.0871557427F);
      right = behaviours::rotate(right, 0.9961946981F, -0.0871557427F);
      if (inside(ref + left)) return ref + left;
      if (inside(ref + right)) return ref + right;
    }
    return {std::clamp(wanted.x, ctx_.reach_x0, ctx_.reach_x1), std::clamp(wanted.y, ctx_.reach_y0, ctx_.reach_y1)};
  }

  behaviours::RobotContext ctx_;
  std::uint32_t root_ = behaviours::kNoIndex;
  std::uint32_t index_[3] = {behaviours::kNoIndex, behaviours::kNoIndex, behaviours::kNoIndex};
  std::uint32_t go_behind_ = behaviours::kNoIndex;
  std::uint32_t aim_ = behaviours::kNoIndex;
  std::uint32_t kick_ = behaviours::kNoIndex;
  std::uint32_t backup_ = behaviours::kNoIndex;
  int child_ = kNone;
  std::int64_t entered_ = 0;
  int move_state_ = 0;
  std::int64_t move_since_ = 0;
  int kick_state_ = 0;
  std::int64_t kick_since_ = 0;
};

}  // namespace archangel::bench
