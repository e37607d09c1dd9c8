#include "archangel/drivers/command_generators.hpp"

#include <stdexcept>
#include <string>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/behaviours/portable_math.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace archangel::drivers {

using behaviours::KickType;

namespace {

// The omni wheels' directions, worked out once at load time (portable, so the same bits on every
// machine; libm's sinf and cosf of a constant were folded by the compiler, the portable ones are not).
struct WheelDirection {
  float sin;
  float cos;
};
std::array<WheelDirection, 4> wheel_directions() noexcept {
  constexpr float kAngles[4] = {0.785398F, 2.356194F, 3.926991F, 5.497787F};
  std::array<WheelDirection, 4> d{};
  for (std::size_t i = 0; i < d.size(); ++i) {
    const auto sc = behaviours::portable::sincos(kAngles[i]);
    d[i] = {sc.sin, sc.cos};
  }
  return d;
}
const std::array<WheelDirection, 4> kWheels = wheel_directions();

}  // namespace

KindCommandGenerator::KindCommandGenerator(const config::RobotKindConfig& kind) noexcept : kind_(kind) {}

void KindCommandGenerator::stop(shm::Command& out) const noexcept {
  const auto seq = out.sequence;
  out = shm::Command{};
  out.sequence = seq;
  out.kind = shm::CommandKind::stop;
}

void KindCommandGenerator::generate(const behaviours::Intent& intent, const behaviours::MotionOutput& motion,
                                    shm::Command& out) const noexcept {
  const auto seq = out.sequence;
  out = shm::Command{};
  out.sequence = seq;
  out.kind = shm::CommandKind::velocity;
  out.vx = motion.vx;
  out.vy = motion.vy;
  out.omega = motion.omega;
  const bool kicks = intent.kick == KickType::forward || intent.kick == KickType::straight;
  if (kind_.kicker && kicks) {
    out.kick = shm::KickCommand::flat;
    out.kick_speed = kind_.kick_speed;
    // A kicker fires when the ball is at it: a state that kicks without driving anywhere (the
    // thesis's sets, written for robots whose kick is a burst) drives ahead onto the ball.
    if (intent.motion == behaviours::Intent::Motion::hold) {
      out.vx = kind_.max_speed;
      out.vy = 0;
      out.omega = 0;
    }
  } else if (intent.kick != KickType::none) {
    // A burst of driving; for a kicker robot too when the kick is not one of its kicker's.
    out.duration_us = kind_.kick_duration_us;
    out.vy = 0;
    out.omega = 0;
    switch (intent.kick) {
      case KickType::forward:
      case KickType::straight: out.vx = kind_.max_speed; break;
      case KickType::reverse: out.vx = -kind_.max_speed; break;
      case KickType::spin_left:
      case KickType::spin_right: {
        const float sign = intent.kick == KickType::spin_left ? 1.0F : -1.0F;
        out.omega = sign * kind_.max_omega;
        // A drive that cannot turn on the spot spins as tightly as it can.
        out.vx = kind_.min_turn_radius > 0 ? kind_.max_omega * kind_.min_turn_radius : 0.0F;
        if (kind_.min_turn_radius > 0 && out.vx > kind_.max_speed) {
          out.vx = kind_.max_speed;
          out.omega = sign * kind_.max_speed / kind_.min_turn_radius;
        }
        break;
      }
      case KickType::none: break;
    }
  }
  motor_levels(out);
}

void KindCommandGenerator::motor_levels(shm::Command& c) const noexcept {
  const auto level = [](float share) {
    return static_cast<std::int8_t>(std::clamp(std::lround(7.0F * share), -7L, 7L));
  };
  if (kind_.drive == config::Drive::differential) {
    const float track = kind_.radius;  // half the track width is about the radius
    const float left = c.vx - c.omega * track;
    const float right = c.vx + c.omega * track;
    const float top = std::max({std::fabs(left), std::fabs(right), kind_.max_speed});
    c.motor = {level(left / top), level(right / top), 0, 0};
    return;
  }
  // Four omni wheels at 45, 135, 225, 315 degrees; each drives along its tangent.
  float w[4];
  float top = kind_.max_speed;
  for (std::size_t i = 0; i < 4; ++i) {
    w[i] = -kWheels[i].sin * c.vx + kWheels[i].cos * c.vy + kind_.radius * c.omega;
    top = std::max(top, std::fabs(w[i]));
  }
  for (std::size_t i = 0; i < 4; ++i) c.motor[i] = level(w[i] / top);
}

std::unique_ptr<rt::CommandGenerator> make_command_generator(const config::RobotKindConfig& kind) {
  return std::make_unique<KindCommandGenerator>(kind);
}

void add_robots(const config::SystemConfig& cfg, const behaviours::Table& table, rt::Controller& controller,
                std::vector<std::unique_ptr<rt::CommandGenerator>>& generators) {
  for (const auto& rc : cfg.robots) {
    behaviours::RobotContext ctx;
    std::string why;
    if (!behaviours::make_context(table, cfg, rc, ctx, why)) throw std::runtime_error(why);
    const auto* kind = cfg.kind(rc.kind);
    if (kind == nullptr) throw std::runtime_error("robot '" + rc.name + "': no robot kind '" + rc.kind + "'");
    generators.push_back(make_command_generator(*kind));
    controller.add_robot(rc.name, ctx, behaviours::motion_params(*kind, cfg.field), *generators.back());
  }
}

std::unique_ptr<rt::Controller> make_controller(const config::SystemConfig& cfg, const behaviours::Table& table,
                                                std::vector<std::unique_ptr<rt::CommandGenerator>>& generators) {
  const std::int64_t timeout = static_cast<std::int64_t>(cfg.control.vision_timeout_us) * 1000;
  auto controller = std::make_unique<rt::Controller>(table, timeout, actuation_delay_ns(cfg));
  add_robots(cfg, table, *controller, generators);
  return controller;
}

std::unique_ptr<rt::BehaviourSwap> behaviour_swap(const config::SystemConfig& cfg,
                                                  std::unique_ptr<const behaviours::Table> table) {
  auto swap = std::make_unique<rt::BehaviourSwap>();
  for (const auto& rc : cfg.robots) {
    behaviours::RobotContext ctx;
    std::string why;
    if (!behaviours::make_context(*table, cfg, rc, ctx, why)) throw std::runtime_error(why);
    swap->contexts.push_back(ctx);
    swap->engines.emplace_back(*table);
  }
  swap->table = std::move(table);
  return swap;
}

}  // namespace archangel::drivers
