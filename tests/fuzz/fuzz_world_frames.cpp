// libFuzzer target: world frames as the controller receives them from another process (shared
// memory) or from a recording whose CRCs are intact — untrusted bytes laid over WorldFrames. The
// input is cut into frames (the last one zero-padded, at most kMaxFrames) and replayed through
// the whole controller (engine, motion with the path planner, command generators), for holonomic
// and tank robots, with and without obstacles on the field: at the frames' own capture times as
// `archangel replay` runs (the first input byte even), or on a steady clock that the capture
// times may be far from (odd). Must never crash, hang, read out of bounds or do anything
// undefined (the fuzz build stops at the first UBSan report), and must give the same commands
// twice (no uninitialised or hidden state). Every command must be finite: a NaN from a hostile
// frame must not reach a robot. And on the same hostile frames each robot's engine must decide
// what the document's plain reading decides (tests/support/reference_engine.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/rt/controller.hpp>

#include "reference_engine.hpp"

namespace {

constexpr std::size_t kMaxFrames = 10;

struct Setup {
  archangel::config::SystemConfig cfg;
  archangel::behaviours::Table table;
};

std::optional<Setup> load(const std::string& scenario) {
  using namespace archangel;
  config::Diagnostics d;
  auto cfg = config::load_config(std::string(ARCHANGEL_SOURCE_DIR) + "/config/challenges/" + scenario + ".xml", d);
  if (!cfg) return std::nullopt;
  auto table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, d), d, {});
  if (!table) return std::nullopt;
  return Setup{std::move(*cfg), std::move(*table)};
}

const std::vector<Setup>& setups() {
  static const std::vector<Setup> all = [] {
    std::vector<Setup> v;
    // Holonomic robots at the ball; obstacles to plan around; a tank that cannot turn on the spot.
    for (const char* name : {"goal_scoring", "obstacle_run", "treasure_hunt_tank"}) {
      auto s = load(name);
      if (!s) std::abort();  // the shipped scenarios must load
      v.push_back(std::move(*s));
    }
    return v;
  }();
  return all;
}

// One run over the frames; the hash of every command (the hash replay prints). A command a robot
// would receive must be finite and of a known kind.
std::uint64_t run(const Setup& s, const std::vector<archangel::shm::WorldFrame>& frames, bool hostile_times) {
  using namespace archangel;
  rt::Controller controller(s.table, static_cast<std::int64_t>(s.cfg.control.vision_timeout_us) * 1000,
                            static_cast<std::int64_t>(s.cfg.control.period_us) * 1000);
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  drivers::add_robots(s.cfg, s.table, controller, generators);
  drivers::CommandHash h;
  std::int64_t now = 1'000'000'000;
  for (const auto& f : frames) {
    // As recorded (capture time = cycle time), or with the frame's own capture time against a
    // steady clock: frames from the past, from the future, at the ends of the range.
    now += 16'666'667;
    const std::int64_t at = hostile_times ? now : f.capture_time_ns;
    (void)controller.cycle(&f, at);
    for (std::size_t i = 0; i < controller.robot_count(); ++i) {
      const shm::Command& c = controller.robot(i).command;
      if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.omega) || !std::isfinite(c.kick_speed)) {
        std::abort();
      }
      if (static_cast<unsigned>(c.kind) > static_cast<unsigned>(shm::CommandKind::keep_alive)) std::abort();
      h.add(c);
    }
  }
  return h.value();
}

// Each robot's engine against the reference, frame by frame, on the raw frames (no plausibility
// check in between: NaN and infinite positions reach both).
void compare_with_reference(const Setup& s, const std::vector<archangel::shm::WorldFrame>& frames) {
  using namespace archangel;
  for (const auto& robot : s.cfg.robots) {
    behaviours::RobotContext ctx;
    std::string why;
    if (!behaviours::make_context(s.table, s.cfg, robot, ctx, why)) std::abort();
    behaviours::EngineState state(s.table);
    test::ReferenceEngine reference(s.table);
    behaviours::Decision engine;
    behaviours::Decision expected;
    std::int64_t now = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      // The cycle times a controller gives the engine: its frames' capture times, never backwards.
      now = std::max(now, frames[i].capture_time_ns);
      behaviours::step(s.table, ctx, frames[i], now, state, engine);
      reference.step(ctx, frames[i], now, expected);
      if (const std::string diff = test::decision_difference(engine, expected); !diff.empty()) {
        std::fprintf(stderr, "robot %s, frame %zu: engine and reference differ:%s\n", robot.name.c_str(), i,
                     diff.c_str());
        std::abort();
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel;
  if (size == 0) return 0;
  const bool hostile_times = (data[0] & 1) != 0;
  ++data;
  --size;
  std::vector<shm::WorldFrame> frames;
  for (std::size_t at = 0; at < size && frames.size() < kMaxFrames; at += sizeof(shm::WorldFrame)) {
    shm::WorldFrame f{};
    std::memcpy(&f, data + at, std::min(sizeof f, size - at));
    frames.push_back(f);
  }
  for (const auto& s : setups()) {
    if (run(s, frames, hostile_times) != run(s, frames, hostile_times)) std::abort();
    compare_with_reference(s, frames);
  }
  return 0;
}
