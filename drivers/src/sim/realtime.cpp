#include "archangel/drivers/sim/realtime.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include <archangel/behaviours/motion.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/queue.hpp>
#include <archangel/rt/runtime.hpp>
#include <archangel/rt/scheduler.hpp>

#include "../assembly.hpp"
#include "scorer.hpp"
#include "world.hpp"

namespace archangel::drivers::sim {

using detail::Tally;
using detail::World;


Score run_challenge_realtime(const config::SystemConfig& cfg, const behaviours::Table& table,
                             const RealtimeOptions& options) {
  if (!cfg.challenge) throw std::runtime_error("the configuration has no <challenge>");
  if (cfg.robots.empty()) throw std::runtime_error("the challenge has no <robot> to control");
  Score score;
  score.challenge = detail::kind_name(cfg.challenge->kind);
  score.seed = cfg.simulation.seed;
  const double seconds = options.seconds > 0 ? options.seconds : cfg.challenge->seconds;

  auto world = std::make_unique<World>(cfg, score, cfg.robots.size());
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  const auto made = make_controller(cfg, table, generators);
  rt::Controller& controller = *made;
  std::vector<rt::RobotLink> links;
  for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
    links.push_back(drivers::detail::robot_link(cfg.robots[i], world->transport(i)));
  }
  rt::RuntimeConfig rc = drivers::detail::runtime_config(cfg, options.fifo_allowed, options.sender_priority);
  rc.attach_frames = options.record != nullptr;
  auto runtime = std::make_unique<rt::Runtime>(controller, *world, links, rc);

  std::vector<std::string> warnings = world->start(
      {"archangel-sim", std::min(options.world_priority, std::max(rc.sender_priority - 1, 1)), -1}, options.fifo_allowed);
  const auto more = runtime->start();
  warnings.insert(warnings.end(), more.begin(), more.end());
  if (options.thread_warnings != nullptr) {
    for (const auto& w : warnings) *options.thread_warnings += w + "\n";
  }

  auto report = std::make_unique<rt::CycleReport>();
  auto report_frame = std::make_unique<shm::WorldFrame>();
  const auto drain = [&] {
    while (runtime->pop_report(*report, report_frame.get())) {
      for (std::uint8_t r = 0; r < report->header.robot_count; ++r) {
        const auto& d = report->robots[r].decision;
        for (std::uint8_t m = 0; m < d.marked_count; ++m) world->marked(d.marked[m]);
      }
      if (options.record != nullptr && options.record->error().empty()) {
        (void)options.record->write(*report, report->header.frame_attached != 0 ? report_frame.get() : nullptr);
      }
    }
  };
  const std::int64_t start = rt::monotonic_ns();
  const auto end = start + static_cast<std::int64_t>(seconds * 1e9);
  std::int64_t next_progress = start + 10'000'000'000LL;
  while (rt::monotonic_ns() < end) {
    drain();
    if (options.should_stop && options.should_stop()) break;
    if (options.progress && rt::monotonic_ns() >= next_progress) {
      next_progress += 10'000'000'000LL;
      Tally t;
      if (world->tally(t)) {
        Score so_far;
        so_far.challenge = score.challenge;
        t.into(so_far);
        options.progress(so_far.seconds, so_far);
      }
    }
    if (!options.should_stop) rt::sleep_until(rt::monotonic_ns() + 5'000'000);
  }
  runtime->stop_and_join();  // robots stopped (and told so) before the world stops
  drain();                   // the last cycles, for the recording
  world->stop();
  score.seconds = world->seconds();
  score.cycles = controller.cycles();
  score.stale_cycles = controller.stale_cycles();
  if (options.statistics != nullptr) *options.statistics = runtime->summary();
  return score;
}

}  // namespace archangel::drivers::sim
