#pragma once
// Start-up assembly shared by `archangel sim --realtime` and the control-PC daemon (internal to
// drivers/): robot clients on the controller, the runtime's configuration, one robot's link.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/runtime.hpp>

namespace archangel::drivers::detail {

// The longest sender interval: how far ahead of the frame motion plans.
inline std::int64_t actuation_delay_ns(const config::SystemConfig& cfg) {
  std::int64_t d = 0;
  for (const auto& rc : cfg.robots) d = std::max(d, static_cast<std::int64_t>(rc.link.interval_us) * 1000);
  return d;
}

// Adds every configured robot to the controller, with its kind's command generator (kept in
// `generators`). Throws std::runtime_error naming the robot when its root or kind does not fit.
inline void add_robots(const config::SystemConfig& cfg, const behaviours::Table& table, rt::Controller& controller,
                       std::vector<std::unique_ptr<rt::CommandGenerator>>& generators) {
  for (const auto& rc : cfg.robots) {
    behaviours::RobotContext ctx;
    std::string why;
    if (!behaviours::make_context(table, cfg, rc, ctx, why)) throw std::runtime_error(why);
    const auto* kind = cfg.kind(rc.kind);
    if (kind == nullptr) throw std::runtime_error("robot " + rc.name + ": no robot kind '" + rc.kind + "'");
    generators.push_back(make_command_generator(*kind));
    controller.add_robot(rc.name, ctx, behaviours::motion_params(*kind, cfg.field), *generators.back());
  }
}

inline rt::RobotLink robot_link(const config::RobotConfig& rc, rt::Transport& transport) {
  return {&transport,
          rt::SequencerConfig{rc.link.sequencing, static_cast<std::int64_t>(rc.link.keep_alive_us) * 1000,
                              static_cast<std::int64_t>(rc.link.stop_after_us) * 1000},
          rc.link.sender, static_cast<std::int64_t>(rc.link.interval_us) * 1000};
}

// The runtime's threads from <control>; senders always below the control thread.
inline rt::RuntimeConfig runtime_config(const config::SystemConfig& cfg, bool fifo_allowed, int sender_priority) {
  rt::RuntimeConfig rc;
  rc.control = {static_cast<std::int64_t>(cfg.control.period_us) * 1000, 0,
                cfg.control.overrun == config::OverrunPolicy::resync ? rt::Overrun::resync : rt::Overrun::skip, 0};
  rc.control_thread = {"archangel-ctl", cfg.control.priority, cfg.control.cpu};
  rc.sender_priority = std::min(sender_priority, std::max(cfg.control.priority - 1, 1));
  rc.sender_cpu = cfg.control.sender_cpu;
  rc.fifo_allowed = fifo_allowed;
  return rc;
}

}  // namespace archangel::drivers::detail
