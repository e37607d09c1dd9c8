#pragma once
// Internal to drivers/sim: scoring a challenge from the simulator's ground truth (shared by the
// lockstep and the real-time runner).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <archangel/behaviours/geometry.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/drivers/sim/simulator.hpp>

namespace archangel::drivers::sim::detail {

using behaviours::norm;

inline std::string at(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "t=%.2fs", t);
  return buf;
}

inline const char* kind_name(config::ChallengeKind k) {
  switch (k) {
    case config::ChallengeKind::racetrack: return "racetrack";
    case config::ChallengeKind::treasure_hunt: return "treasure_hunt";
    case config::ChallengeKind::obstacle_run: return "obstacle_run";
    case config::ChallengeKind::goal_scoring: return "goal_scoring";
    case config::ChallengeKind::passing: return "passing";
  }
  return "?";
}

class Scorer {
 public:
  Scorer(const config::SystemConfig& cfg, Simulator& sim, Score& score) : ch_(*cfg.challenge), sim_(sim), s_(score) {
    for (const auto& o : sim.obstacles()) {
      if (!o.solid) {
        treasures_.push_back({o.id, 0, false});
        ++s_.treasures;
      }
    }
    dribbled_.assign(ch_.passing.size(), false);
    ball_side_ = side_of_ball();
  }

  void marked(std::uint32_t id, double t) {
    for (auto& tr : treasures_) {
      if (tr.id != id || tr.marked) continue;
      tr.marked = true;
      ++s_.treasures_marked;
      const bool dwelled = tr.dwell_ns >= static_cast<std::int64_t>(ch_.dwell_us) * 1000;
      if (dwelled) {
        ++s_.marked_after_dwell;
      } else {
        ++s_.premature_marks;
      }
      s_.events.push_back(at(t) + " treasure " + std::to_string(id) + " marked after " +
                          std::to_string(static_cast<double>(tr.dwell_ns) * 1e-9).substr(0, 4) + " s on it" +
                          (dwelled ? "" : " (too early)"));
      if (s_.treasures_marked == s_.treasures) s_.all_marked_at = t;
    }
  }

  void tick() {
    const double t = static_cast<double>(sim_.now_ns()) * 1e-9;
    const auto& robots = sim_.robots();
    const Vec p = robots.empty() ? Vec{} : robots[0].body.p;
    switch (ch_.kind) {
      case config::ChallengeKind::racetrack: racetrack(p, t); break;
      case config::ChallengeKind::treasure_hunt: treasure(p, !robots.empty() && robots[0].present); break;
      case config::ChallengeKind::obstacle_run: obstacle_run(p, t); break;
      case config::ChallengeKind::goal_scoring: goal_scoring(t); break;
      case config::ChallengeKind::passing: passing(t); break;
    }
    std::uint32_t touches = 0;
    for (const auto& r : robots) touches += r.obstacle_touches;
    if (touches > s_.touches) {
      s_.events.push_back(at(t) + " obstacle touched");
      s_.touches = touches;
    }
  }

 private:
  void racetrack(Vec p, double t) {
    const auto& gates = ch_.checkpoints;
    if (gates.empty()) return;
    bool in_island = false;
    for (const auto& r : ch_.islands) in_island = in_island || r.contains(p.x, p.y);
    if (in_island && !was_in_island_) {
      ++s_.corner_cuts;
      s_.events.push_back(at(t) + " corner cut");
    }
    was_in_island_ = in_island;
    const auto& g = gates[next_gate_];
    if (norm(p - Vec{g.x, g.y}) > ch_.checkpoint_radius) return;
    if (next_gate_ == 0) {
      if (lap_started_ && all_gates_) {
        ++s_.laps;
        s_.lap_seconds.push_back(t - lap_start_);
        s_.events.push_back(at(t) + " lap " + std::to_string(s_.laps) + " in " +
                            std::to_string(t - lap_start_).substr(0, 5) + " s");
      }
      lap_started_ = true;
      lap_start_ = t;
      all_gates_ = false;
    }
    next_gate_ = (next_gate_ + 1) % gates.size();
    if (next_gate_ == 0) all_gates_ = true;
  }

  // The dwell on each treasure; none while the robot is off the field (served world).
  void treasure(Vec p, bool present) {
    const std::int64_t dt = sim_.tick_ns();
    for (auto& tr : treasures_) {
      const auto& o = sim_.obstacles()[tr.id];
      tr.dwell_ns = present && norm(p - o.p) <= ch_.treasure_radius ? tr.dwell_ns + dt : 0;
    }
  }

  void obstacle_run(Vec p, double t) {
    for (std::size_t z = 0; z < ch_.zones.size(); ++z) {
      if (!ch_.zones[z].contains(p.x, p.y)) continue;
      if (zone_ != static_cast<int>(z)) {
        if (zone_ >= 0) {
          ++s_.crossings;
          s_.events.push_back(at(t) + " crossing " + std::to_string(s_.crossings));
        }
        zone_ = static_cast<int>(z);
      }
    }
  }

  void goal_scoring(double t) {
    const bool theirs = sim_.ball_in_their_goal();
    const bool ours = sim_.ball_in_our_goal();
    if ((theirs || ours) && replace_at_ < 0) {
      if (theirs) {
        ++s_.goals;
        s_.events.push_back(at(t) + " goal " + std::to_string(s_.goals));
      } else {
        ++s_.own_goals;
        s_.events.push_back(at(t) + " own goal");
      }
      replace_at_ = sim_.now_ns() + static_cast<std::int64_t>(ch_.replace_delay_us) * 1000;
    }
    if (replace_at_ >= 0 && sim_.now_ns() >= replace_at_) {
      replace_at_ = -1;
      if (ch_.ball_region) sim_.place_ball(sim_.free_point(*ch_.ball_region, 300));
      rest_since_ = sim_.now_ns();
      rest_at_ = sim_.ball().p;
    }
    // A ball that has not moved for the stuck time is freed by hand.
    if (ch_.stuck_ball_us == 0 || replace_at_ >= 0 || !ch_.ball_region) return;
    if (norm(sim_.ball().p - rest_at_) > 50.0F) {
      rest_at_ = sim_.ball().p;
      rest_since_ = sim_.now_ns();
    } else if (sim_.now_ns() - rest_since_ >= static_cast<std::int64_t>(ch_.stuck_ball_us) * 1000) {
      ++s_.balls_freed;
      s_.events.push_back(at(t) + " ball stuck at (" + std::to_string(static_cast<int>(rest_at_.x)) + ", " +
                          std::to_string(static_cast<int>(rest_at_.y)) + "): put back by hand");
      sim_.place_ball(sim_.free_point(*ch_.ball_region, 300));
      rest_at_ = sim_.ball().p;
      rest_since_ = sim_.now_ns();
    }
  }

  int side_of_ball() const {
    const auto& b = sim_.ball().p;
    for (std::size_t i = 0; i < ch_.passing.size(); ++i) {
      if (ch_.passing[i].half.contains(b.x, b.y)) return static_cast<int>(i);
    }
    return -1;
  }

  void passing(double t) {
    const int side = side_of_ball();
    if (side < 0) return;
    const auto& b = sim_.ball().p;
    const auto idx = static_cast<std::size_t>(side);
    if (ch_.passing[idx].dribble_quadrant.contains(b.x, b.y)) dribbled_[idx] = true;
    if (side != ball_side_ && ball_side_ >= 0) {
      const auto from = static_cast<std::size_t>(ball_side_);
      if (dribbled_[from]) {
        ++s_.passes;
        s_.events.push_back(at(t) + " pass " + std::to_string(s_.passes) + " from " + ch_.passing[from].robot);
      } else {
        ++s_.illegal_passes;
        s_.events.push_back(at(t) + " ball crossed without a dribble from " + ch_.passing[from].robot);
      }
      dribbled_[idx] = ch_.passing[idx].dribble_quadrant.contains(b.x, b.y);
      dribbled_[from] = false;
    }
    ball_side_ = side;
  }

  struct Treasure {
    std::uint32_t id;
    std::int64_t dwell_ns;
    bool marked;
  };
  const config::ChallengeConfig& ch_;
  Simulator& sim_;
  Score& s_;
  std::vector<Treasure> treasures_;
  std::size_t next_gate_ = 0;
  bool lap_started_ = false;
  bool all_gates_ = false;
  double lap_start_ = 0;
  bool was_in_island_ = false;
  int zone_ = -1;
  std::int64_t replace_at_ = -1;
  Vec rest_at_{};
  std::int64_t rest_since_ = 0;
  std::vector<bool> dribbled_;
  int ball_side_ = -1;
};

}  // namespace archangel::drivers::sim::detail
