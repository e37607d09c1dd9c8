// The decision cycle: engine.step for one robot on frames recorded from each challenge, against
// the goal-scoring behaviours hand-written in C++ (same decisions, no table) in the same binary;
// the whole control cycle (engine, motion, command generator); the growth with the number of
// robots and of behaviours; and allocations per cycle (must be 0).
// Claims (engine issue): goal scoring <= 100 ns per robot per cycle and <= 1.5x hand-written.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/behaviours/portable_math.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/rt/controller.hpp>

#include "alloc_counter.hpp"
#include "handwritten_goal_scoring.hpp"
#include "support/compare.hpp"
#include "support/recorded.hpp"

namespace {

using namespace archangel;

// 60 s of play: 10 s from each of six games (seeds 1-6), each from a later part of its game than
// the last. One stretch of one game is not enough: the hand-written goal scoring took 43 ns a
// cycle over seed 1's first minute and 29 ns over seed 2's, with the engine at 57-65 ns in both.
const bench::Recorded& recorded(const std::string& challenge) {
  static std::map<std::string, std::unique_ptr<bench::Recorded>> cache;
  auto& slot = cache[challenge];
  if (!slot) slot = std::make_unique<bench::Recorded>(bench::record_games(ARCHANGEL_SOURCE_DIR, challenge, 6, 10));
  return *slot;
}

void decision(benchmark::State& state, const std::string& challenge) {
  const auto& rec = recorded(challenge);
  behaviours::RobotContext ctx;
  std::string why;
  if (!behaviours::make_context(rec.table, rec.cfg, rec.cfg.robots[0], ctx, why)) state.SkipWithError(why.c_str());
  behaviours::EngineState es(rec.table);
  behaviours::Decision d;
  std::size_t i = 0;
  std::uint64_t tests = 0;
  std::uint64_t positions = 0;
  test::AllocationCounter::reset();
  test::AllocationCounter::arm();
  for (auto _ : state) {
    behaviours::step(rec.table, ctx, rec.frames[i], rec.times[i], es, d);
    benchmark::DoNotOptimize(d);
    tests += d.tests_evaluated;
    positions += d.positions_evaluated;
    if (++i == rec.frames.size()) i = 0;
    if (rec.starts_game(i)) es.reset();
  }
  test::AllocationCounter::disarm();
  state.counters["allocs/cycle"] =
      benchmark::Counter(static_cast<double>(test::AllocationCounter::count()), benchmark::Counter::kAvgIterations);
  state.counters["tests/cycle"] = benchmark::Counter(static_cast<double>(tests), benchmark::Counter::kAvgIterations);
  state.counters["positions/cycle"] =
      benchmark::Counter(static_cast<double>(positions), benchmark::Counter::kAvgIterations);
}

void BM_Decision_Racetrack(benchmark::State& s) { decision(s, "racetrack"); }
void BM_Decision_TreasureHunt(benchmark::State& s) { decision(s, "treasure_hunt"); }
void BM_Decision_ObstacleRun(benchmark::State& s) { decision(s, "obstacle_run"); }
void BM_Decision_GoalScoring(benchmark::State& s) { decision(s, "goal_scoring"); }
void BM_Decision_GoalScoringKeeper(benchmark::State& s) { decision(s, "goal_scoring_keeper"); }
void BM_Decision_Passing(benchmark::State& s) { decision(s, "passing"); }
BENCHMARK(BM_Decision_Racetrack);
BENCHMARK(BM_Decision_TreasureHunt);
BENCHMARK(BM_Decision_ObstacleRun);
BENCHMARK(BM_Decision_GoalScoring);
BENCHMARK(BM_Decision_GoalScoringKeeper);
BENCHMARK(BM_Decision_Passing);

void BM_HandWritten_GoalScoring(benchmark::State& state) {
  const auto& rec = recorded("goal_scoring");
  behaviours::RobotContext ctx;
  std::string why;
  (void)behaviours::make_context(rec.table, rec.cfg, rec.cfg.robots[0], ctx, why);
  auto hand = std::make_unique<bench::HandWrittenGoalScoring>(rec.table, ctx);
  behaviours::Decision d;
  std::size_t i = 0;
  for (auto _ : state) {
    hand->step(rec.frames[i], rec.times[i], d);
    benchmark::DoNotOptimize(d);
    if (++i == rec.frames.size()) i = 0;
    if (rec.starts_game(i)) hand = std::make_unique<bench::HandWrittenGoalScoring>(rec.table, ctx);
  }
}
BENCHMARK(BM_HandWritten_GoalScoring);

// The whole control cycle of one robot, as the control thread runs it: Controller::cycle (engine,
// motion with the potential field and path planner, command generator). Beside the engine alone it
// shows what motion and command generation add. Recorded frames replay with their times shifted on
// every pass, so the engine's timers run on.
void BM_ControlCycle_GoalScoring(benchmark::State& state) {
  const auto& rec = recorded("goal_scoring");
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  const auto made = drivers::make_controller(rec.cfg, rec.table, generators);
  rt::Controller& controller = *made;
  std::vector<shm::WorldFrame> frames = rec.frames;
  const std::int64_t pass = rec.times.back() - rec.times.front() + 10'000'000;
  std::int64_t offset = 0;
  std::size_t i = 0;
  test::AllocationCounter::reset();
  test::AllocationCounter::arm();
  for (auto _ : state) {
    (void)controller.cycle(&frames[i], rec.times[i] + offset);
    benchmark::DoNotOptimize(controller.robot(0).command);
    if (++i == frames.size()) {
      state.PauseTiming();
      i = 0;
      offset += pass;
      for (auto& f : frames) f.capture_time_ns += pass;
      state.ResumeTiming();
    }
  }
  test::AllocationCounter::disarm();
  state.counters["allocs/cycle"] =
      benchmark::Counter(static_cast<double>(test::AllocationCounter::count()), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ControlCycle_GoalScoring);

// Motion and the simulator turn a heading into its sine and cosine with the portable functions
// (behaviours/portable_math.hpp), which give the same bits on every machine; beside them, libm's
// sinf and cosf, which may not. Headings of a few turns, as the control cycle meets them.
std::vector<float> headings() {
  std::vector<float> h(4096);
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = -7.0F + 14.0F * static_cast<float>(i * 2654435761U % 4096U) / 4096.0F;
  return h;
}
void BM_SinCos_Portable(benchmark::State& state) {
  const auto h = headings();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto sc = behaviours::portable::sincos(h[i]);
    benchmark::DoNotOptimize(sc);
    i = (i + 1) & 4095U;
  }
}
BENCHMARK(BM_SinCos_Portable);
void BM_SinCos_Libm(benchmark::State& state) {
  const auto h = headings();
  std::size_t i = 0;
  for (auto _ : state) {
    const float s = std::sin(h[i]);
    const float c = std::cos(h[i]);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & 4095U;
  }
}
BENCHMARK(BM_SinCos_Libm);
// The same with each angle depending on the last result: the latency of one call, which is what a
// control cycle waits for (the calls above overlap one another).
void BM_SinCosChain_Portable(benchmark::State& state) {
  float x = 0.3F;
  for (auto _ : state) {
    const auto sc = behaviours::portable::sincos(x);
    x = 0.3F + (sc.sin + sc.cos) * 1e-9F;
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_SinCosChain_Portable);
void BM_SinCosChain_Libm(benchmark::State& state) {
  float x = 0.3F;
  for (auto _ : state) {
    x = 0.3F + (std::sin(x) + std::cos(x)) * 1e-9F;
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_SinCosChain_Libm);

// The dearest part of a control cycle: the path planner replanning (rasterising the obstacles and
// a Dijkstra over the whole field grid), which a cycle does only when the goal or an obstacle has
// moved to another cell while the straight way is blocked. Here every call replans: the robot and
// its goal on either side of the ball, the ball moving between two cells.
void BM_PathPlanner_Replan(benchmark::State& state) {
  const auto& rec = recorded("goal_scoring");
  const auto* kind = rec.cfg.kind(rec.cfg.robots[0].kind);
  if (kind == nullptr) {
    state.SkipWithError("no robot kind");
    return;
  }
  auto planner = behaviours::make_planner(behaviours::motion_params(*kind, rec.cfg.field));
  const behaviours::Vec from{700, 760};
  const behaviours::Vec goal{2300, 760};
  std::array<behaviours::Disc, 1> ball{};
  std::uint64_t k = 0;
  for (auto _ : state) {
    ball[0] = {{1500.0F, (k++ & 1) != 0 ? 810.0F : 760.0F}, rec.cfg.field.ball_radius};
    auto r = planner.plan(from, goal, ball.data(), ball.size());
    benchmark::DoNotOptimize(r);
  }
  state.counters["replans/call"] =
      benchmark::Counter(static_cast<double>(planner.replans()), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PathPlanner_Replan);

// N robots of the goal-scoring set on one frame sequence: each robot its own state; the others
// stand where the recorded robot was, offset, so every robot sees a real situation.
void BM_Decision_GoalScoring_Robots(benchmark::State& state) {
  const auto& rec = recorded("goal_scoring");
  const auto n = static_cast<std::uint32_t>(state.range(0));
  std::vector<shm::WorldFrame> frames = rec.frames;
  for (auto& f : frames) {
    for (std::uint32_t r = 1; r < n; ++r) {
      f.blue[r] = f.blue[0];
      f.blue[r].id = r;
      f.blue[r].y = std::fmod(f.blue[0].y + 95.0F * static_cast<float>(r), 1400.0F) + 60.0F;
    }
  }
  std::vector<behaviours::RobotContext> ctx(n);
  std::vector<std::unique_ptr<behaviours::EngineState>> es;
  std::string why;
  for (std::uint32_t r = 0; r < n; ++r) {
    auto rc = rec.cfg.robots[0];
    rc.id = r;
    (void)behaviours::make_context(rec.table, rec.cfg, rc, ctx[r], why);
    es.push_back(std::make_unique<behaviours::EngineState>(rec.table));
  }
  behaviours::Decision d;
  std::size_t i = 0;
  for (auto _ : state) {
    for (std::uint32_t r = 0; r < n; ++r) {
      behaviours::step(rec.table, ctx[r], frames[i], rec.times[i], *es[r], d);
      benchmark::DoNotOptimize(d);
    }
    if (++i == frames.size()) i = 0;
  }
  state.counters["ns/robot"] = benchmark::Counter(static_cast<double>(n),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}
BENCHMARK(BM_Decision_GoalScoring_Robots)->Arg(1)->Arg(4)->Arg(16);

// A synthetic set: a root selecting among N behaviours, each with two conditions on the ball and
// the robot and a two-state FSA, so the cost of selection over many candidates shows.
behaviours::Table synthetic(int n) {
  std::string xml = "<behaviours>\n<behaviour name=\"root\"><behaviour_list>";
  for (int i = 0; i < n; ++i) xml += "<behaviour_ref name=\"b" + std::to_string(i) + "\"/>";
  xml += "</behaviour_list><applicability value=\"1\"/><execute useBehaviourList=\"true\"/></behaviour>\n";
  for (int i = 0; i < n; ++i) {
    const int x = 100 + (i * 37) % 2500;
    const int y = 100 + (i * 53) % 1300;
    const std::string p = "<absolute_position x=\"" + std::to_string(x) + "\" y=\"" + std::to_string(y) + "\"/>";
    xml += "<behaviour name=\"b" + std::to_string(i) + "\" minExecMicroSecs=\"100000\"><reward value=\"0.5\"/><applicability>"
           "<condition><ball isFound=\"true\" within=\"" + std::to_string(300 + i % 200) + "\">" + p +
           "<add value=\"0.4\"/></ball></condition>"
           "<condition><robot fartherThan=\"" + std::to_string(100 + i % 300) + "\">" + p +
           "<add value=\"0.3\"/></robot></condition></applicability>"
           "<execute initialState=\"go\"><state name=\"go\"><goto>" + p +
           "</goto><next_state name=\"wait\"><condition><robot within=\"50\">" + p +
           "</robot></condition></next_state></state><state name=\"wait\" minExecMicroSecs=\"500000\"><next_state "
           "name=\"go\"><condition met=\"true\"/></next_state></state></execute></behaviour>\n";
  }
  xml += "</behaviours>\n";
  config::Diagnostics diags;
  const std::vector<behaviours::SourceText> src{{"synthetic.xml", xml}};
  auto t = behaviours::compile(behaviours::parse_behaviour_set(src, diags), diags);
  if (!t) throw std::runtime_error("synthetic set does not compile");
  return *t;
}

void BM_Decision_Synthetic(benchmark::State& state) {
  const auto& rec = recorded("goal_scoring");
  const auto table = synthetic(static_cast<int>(state.range(0)));
  behaviours::RobotContext ctx;
  std::string why;
  auto rc = rec.cfg.robots[0];
  rc.root = "root";
  (void)behaviours::make_context(table, rec.cfg, rc, ctx, why);
  behaviours::EngineState es(table);
  behaviours::Decision d;
  std::size_t i = 0;
  for (auto _ : state) {
    behaviours::step(table, ctx, rec.frames[i], rec.times[i], es, d);
    benchmark::DoNotOptimize(d);
    if (++i == rec.frames.size()) i = 0;
  }
  state.counters["behaviours"] = static_cast<double>(table.behaviours.size());
}
BENCHMARK(BM_Decision_Synthetic)->Arg(50)->Arg(500);

}  // namespace

int main(int argc, char** argv) {
  return archangel::bench::run_and_compare(
      argc, argv,
      {{"BM_Decision_GoalScoring", "BM_HandWritten_GoalScoring", 1.5},
       {"BM_ControlCycle_GoalScoring", "BM_Decision_GoalScoring", 0},
       {"BM_SinCos_Portable", "BM_SinCos_Libm", 0},
       {"BM_SinCosChain_Portable", "BM_SinCosChain_Libm", 0},
       {"BM_Decision_GoalScoring_Robots/16", "BM_Decision_GoalScoring_Robots/1", 0},
       {"BM_Decision_Synthetic/500", "BM_Decision_Synthetic/50", 0}},
      {{"BM_Decision_GoalScoring", 100}});
}
