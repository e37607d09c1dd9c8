#pragma once
// Command generators, one per kind of robot (thesis 3.2.3, 4.2: "a Lego Mindstorm command
// generator was required for the Lego robots, and a separate command generator was required for
// the IR tanks"). They map the engine's intent and the planned motion to a Command:
//  - no kicker (the Lego robots, the IR tanks): a kick is a burst of driving at full speed for the
//    kick duration (forward/straight: ahead; reverse: back; spin kicks: on the spot, or as tight a
//    turn as the drive allows), carried by a command with that duration;
//  - a kicker (SSL-style robots, grSim): a forward or straight kick arms the kicker (the kick speed
//    goes with the motion command). A kicker fires only with the ball at it, so a kick from a state
//    that drives nowhere (the thesis's sets kick so, written for robots whose kick is a burst)
//    drives ahead at full speed onto the ball; with a goto the robot drives as the goto says.
//    Backing up and the spin kicks are not the kicker's: they are bursts, as for the other kinds.
// Every command also carries per-motor power levels (-7..7) for motor-level links (Power
// Functions, RCX): four omni wheels at 45/135/225/315 degrees for a holonomic drive, left and right
// tracks for a differential drive.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/ports.hpp>

namespace archangel::drivers {

class KindCommandGenerator final : public rt::CommandGenerator {
 public:
  explicit KindCommandGenerator(const config::RobotKindConfig& kind) noexcept;
  void generate(const behaviours::Intent& intent, const behaviours::MotionOutput& motion,
                shm::Command& out) const noexcept override;
  void stop(shm::Command& out) const noexcept override;

 private:
  void motor_levels(shm::Command& c) const noexcept;
  config::RobotKindConfig kind_;
};

[[nodiscard]] std::unique_ptr<rt::CommandGenerator> make_command_generator(const config::RobotKindConfig& kind);

// The controller's actuation delay for a configuration: its longest sender interval (how far
// ahead of the frame motion plans).
[[nodiscard]] inline std::int64_t actuation_delay_ns(const config::SystemConfig& cfg) {
  std::int64_t d = 0;
  for (const auto& rc : cfg.robots) d = std::max(d, static_cast<std::int64_t>(rc.link.interval_us) * 1000);
  return d;
}

// Start-up: adds every configured robot to the controller (its context from the table and the
// configuration, its kind's motion parameters and command generator, kept in `generators`), in
// configuration order. Throws std::runtime_error naming the robot when its root or kind does not fit.
void add_robots(const config::SystemConfig& cfg, const behaviours::Table& table, rt::Controller& controller,
                std::vector<std::unique_ptr<rt::CommandGenerator>>& generators);

// Start-up: the controller of a configuration as the daemon runs it (its vision timeout and
// actuation delay) with every configured robot added (add_robots; throws as that does).
[[nodiscard]] std::unique_ptr<rt::Controller> make_controller(
    const config::SystemConfig& cfg, const behaviours::Table& table,
    std::vector<std::unique_ptr<rt::CommandGenerator>>& generators);

// A reload: `table` with, for each configured robot in that order (a controller add_robots made
// from `cfg`), its context in it and a fresh engine state, for rt::Controller::offer. Throws
// std::runtime_error naming the robot whose root the table lacks.
[[nodiscard]] std::unique_ptr<rt::BehaviourSwap> behaviour_swap(const config::SystemConfig& cfg,
                                                                 std::unique_ptr<const behaviours::Table> table);

}  // namespace archangel::drivers
