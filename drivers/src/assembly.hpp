#pragma once
// Start-up assembly shared by `archangel sim --realtime` and the control-PC daemon (internal to
// drivers/): the runtime's configuration, one robot's link (robot clients: add_robots).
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
