#pragma once
// For the fuzz targets that produce tables: a table that loads or compiles is what a control PC
// would run, so the engine must run it too, without crashing, reading out of bounds or reporting
// something impossible. Every robot start (no root: the table's roots compete; the first and the
// last behaviour as root) for a few dozen cycles over a scene drawn from the input: the ball and
// the robot appear, move (also off the field) and vanish; obstacles and another robot come and go.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/config/system.hpp>

namespace archangel::fuzz {

inline void run_engine(const behaviours::Table& table, std::uint64_t seed) {
  using behaviours::kNoIndex;
  config::SystemConfig cfg;
  behaviours::RobotContext ctx;
  behaviours::set_field(cfg.field, ctx);
  behaviours::set_kind(config::RobotKindConfig{}, ctx);
  behaviours::set_reach(cfg.field, 90, ctx);
  const auto n = static_cast<std::uint32_t>(table.behaviours.size());
  const std::uint32_t roots[] = {kNoIndex, n > 0 ? 0 : kNoIndex, n > 1 ? n - 1 : kNoIndex};
  std::uint64_t x = seed | 1;
  const auto next = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(x >> 33);
  };
  // -500 .. 3499 mm: the field (2740 x 1520) and beyond its walls on every side.
  const auto coordinate = [&] { return static_cast<float>(next() % 4000) - 500.0F; };
  for (const auto root : roots) {
    ctx.root = root;
    behaviours::EngineState state(table);
    // The intent goes on to motion and the path planner, as on the control PC: whatever place
    // the table names, the velocity must be finite.
    const auto mp = behaviours::motion_params(config::RobotKindConfig{}, cfg.field);
    auto planner = behaviours::make_planner(mp);
    behaviours::Decision d;
    shm::WorldFrame f;
    for (int cycle = 0; cycle < 40; ++cycle) {
      const std::uint32_t r = next();
      f.ball.found = (r & 3) != 0 ? 1 : 0;
      f.ball.x = coordinate();
      f.ball.y = coordinate();
      f.blue[0].found = (r & 12) != 0 ? 1 : 0;
      f.blue[0].x = coordinate();
      f.blue[0].y = coordinate();
      f.blue[0].theta = static_cast<float>(next() % 628) / 100.0F - 3.14F;
      f.yellow[1].found = (r >> 4) & 1;
      f.yellow[1].x = coordinate();
      f.yellow[1].y = coordinate();
      for (std::size_t o = 0; o < 3; ++o) {
        f.obstacles[o].found = (r >> (5 + o)) & 1;
        f.obstacles[o].id = static_cast<std::uint32_t>(o);
        f.obstacles[o].x = coordinate();
        f.obstacles[o].y = coordinate();
      }
      behaviours::step(table, ctx, f, static_cast<std::int64_t>(cycle) * 37'000'000, state, d);
      const auto m = behaviours::plan_motion(mp, d.intent, f, shm::Team::blue, 0, &planner, 0.03F);
      if (!std::isfinite(m.vx) || !std::isfinite(m.vy) || !std::isfinite(m.omega)) std::abort();
      // What the engine reports must name the table's behaviours and states and fit the report.
      if (d.path_length > capacity::kBehaviourDepth || d.candidate_count > d.candidates.size() ||
          d.draw_count > d.draw.size() || d.marked_count > d.marked.size()) {
        std::abort();
      }
      for (std::size_t k = 0; k < d.path_length; ++k) {
        if (d.path[k] >= n) std::abort();
        if (d.state[k] != kNoIndex && d.state[k] >= table.states.size()) std::abort();
      }
      for (std::size_t k = 0; k < d.candidate_count; ++k) {
        const auto& c = d.candidates[k];
        if (c.behaviour >= n || !(c.applicability >= 0 && c.applicability <= 1) || !std::isfinite(c.activation)) {
          std::abort();
        }
      }
    }
  }
}

}  // namespace archangel::fuzz
