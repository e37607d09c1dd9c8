#pragma once
// For the fuzz targets that produce tables: a table that loads or compiles is what a control PC
// would run, so the engine must run it too, without crashing, reading out of bounds or reporting
// something impossible, and must decide what the document's plain reading decides
// (tests/support/reference_engine.hpp). Every robot start (no root: the table's roots compete;
// the first and the last behaviour as root) for a few dozen cycles over a scene drawn from the
// input (tests/support/random_scene.hpp).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/config/system.hpp>

#include "random_scene.hpp"
#include "reference_engine.hpp"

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
  for (const auto root : roots) {
    ctx.root = root;
    behaviours::EngineState state(table);
    // The intent goes on to motion and the path planner, as on the control PC: whatever place
    // the table names, the velocity must be finite.
    const auto mp = behaviours::motion_params(config::RobotKindConfig{}, cfg.field);
    auto planner = behaviours::make_planner(mp);
    behaviours::Decision d;
    // The same cycle by the document's plain reading: the engine must decide the same.
    test::ReferenceEngine reference(table);
    behaviours::Decision expected;
    test::RandomScene scene(seed);
    shm::WorldFrame f;
    for (int cycle = 0; cycle < 40; ++cycle) {
      scene.fill(f);
      const auto now = static_cast<std::int64_t>(cycle) * 37'000'000;
      behaviours::step(table, ctx, f, now, state, d);
      reference.step(ctx, f, now, expected);
      if (const std::string diff = test::decision_difference(d, expected); !diff.empty()) {
        std::fprintf(stderr, "engine and reference differ (root %u, cycle %d):%s\n", root, cycle, diff.c_str());
        std::abort();
      }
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

// A table compiled from XML must survive serialize -> deserialize unchanged, then run.
inline void round_trip_and_run(const behaviours::Table& table, std::uint64_t seed) {
  std::string why;
  const auto back = behaviours::deserialize(behaviours::serialize(table), why);
  if (!back || !(*back == table)) std::abort();
  run_engine(table, seed);
}

}  // namespace archangel::fuzz
