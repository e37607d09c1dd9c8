#pragma once
// The messages that cross threads and processes: fixed-size PODs with no pointers, so they can be
// copied into shared memory, recorded byte for byte and replayed. Units: mm, mm/s, rad, rad/s,
// nanoseconds of CLOCK_MONOTONIC. Coordinates are in the behaviour frame (origin at a field
// corner, x towards their goal), after the vision driver's transform.
#include <array>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "archangel/shm/capacities.hpp"

namespace archangel::shm {

enum class Team : std::uint8_t { blue = 0, yellow = 1 };

// One tracked object of the world model (thesis 3.2.2: type, position, orientation, velocity).
struct ObjectState {
  std::uint8_t found = 0;        // 1: seen recently (or an occluded ball still held)
  std::uint8_t occluded = 0;     // 1: not seen this frame, position held by the perceptual filter
  std::uint16_t reserved = 0;
  std::uint32_t id = 0;          // robot id, obstacle id (stable across frames)
  float x = 0;                   // mm
  float y = 0;
  float theta = 0;               // rad, counter-clockwise from +x
  float vx = 0;                  // mm/s
  float vy = 0;
  float omega = 0;               // rad/s
};

// Frames cross process boundaries (shared memory, recordings), so a reader checks what it uses:
// an object's numbers are plausible when each is finite and within kMaxMagnitude (mm, mm/s, rad,
// rad/s: a kilometre, or a kilometre a second, is no small robot's field).
inline constexpr float kMaxMagnitude = 1e6F;
// Written so that NaN fails both comparisons.
[[nodiscard]] constexpr bool plausible(float v) noexcept { return v <= kMaxMagnitude && v >= -kMaxMagnitude; }
[[nodiscard]] constexpr bool plausible(const ObjectState& o) noexcept {
  return plausible(o.x) && plausible(o.y) && plausible(o.theta) && plausible(o.vx) && plausible(o.vy) &&
         plausible(o.omega);
}

struct WorldFrame {
  std::uint64_t frame_number = 0;
  std::int64_t capture_time_ns = 0;  // CLOCK_MONOTONIC of the capture, as mapped by the vision driver
  std::uint32_t geometry_id = 0;     // which configured field geometry these coordinates use
  // Behaviour mm per world mm: the scale the vision transform applied to the camera's coordinates
  // (<vision scale>, or fitted from the geometry packets). 0: not said, taken as 1 (the simulator,
  // frames recorded before it was kept). A robot's own speeds are in world units: motion plans them
  // multiplied by it and sends its velocities divided by it (scale_of).
  float scale = 0;
  ObjectState ball;
  std::array<ObjectState, capacity::kRobotsPerTeam> blue{};
  std::array<ObjectState, capacity::kRobotsPerTeam> yellow{};
  std::array<ObjectState, capacity::kObstacles> obstacles{};

  [[nodiscard]] const std::array<ObjectState, capacity::kRobotsPerTeam>& team(Team t) const noexcept {
    return t == Team::blue ? blue : yellow;
  }
  [[nodiscard]] std::array<ObjectState, capacity::kRobotsPerTeam>& team(Team t) noexcept {
    return t == Team::blue ? blue : yellow;
  }
};

// The frame's scale, 1 when it says none or one no transform makes (not finite, or beyond the
// configuration's range of 1/1000 to 1000). Written so that NaN fails both comparisons.
[[nodiscard]] constexpr float scale_of(const WorldFrame& f) noexcept {
  return f.scale >= 1e-3F && f.scale <= 1e3F ? f.scale : 1.0F;
}

// What a command generator produces for one robot and a sender turns into its wire protocol.
enum class CommandKind : std::uint8_t {
  velocity = 0,   // drive with (vx, vy, omega) in the robot frame
  stop = 1,       // stop now (safe stop, starvation, shutdown)
  keep_alive = 2  // repeat the last motion so the robot's own watchdog does not fire
};

enum class KickCommand : std::uint8_t { none = 0, flat = 1, chip = 2 };

// The names status, replay and their JSON show ("?" for a value no enumerator has).
[[nodiscard]] constexpr std::string_view name(CommandKind k) noexcept {
  switch (k) {
    case CommandKind::velocity: return "velocity";
    case CommandKind::stop: return "stop";
    case CommandKind::keep_alive: return "keep-alive";
  }
  return "?";
}
[[nodiscard]] constexpr std::string_view name(KickCommand k) noexcept {
  switch (k) {
    case KickCommand::none: return "none";
    case KickCommand::flat: return "flat";
    case KickCommand::chip: return "chip";
  }
  return "?";
}

struct Command {
  std::uint64_t sequence = 0;    // per robot, increasing
  std::int64_t created_ns = 0;   // cycle time of the controller cycle that made it
  std::uint16_t robot = 0;       // controller's robot client index
  CommandKind kind = CommandKind::stop;
  KickCommand kick = KickCommand::none;
  std::uint8_t dribble = 0;
  std::uint8_t reserved[3] = {0, 0, 0};
  float vx = 0;                  // mm/s, forward
  float vy = 0;                  // mm/s, left
  float omega = 0;               // rad/s, counter-clockwise
  float kick_speed = 0;          // mm/s, for robots with a kicker
  std::uint32_t duration_us = 0; // > 0: run this command this long before the next (thesis 3.2.3)
  std::array<std::int8_t, 4> motor{};  // per-motor power levels for motor-level links (-7..7)
};

static_assert(std::is_trivially_copyable_v<ObjectState> && std::is_standard_layout_v<ObjectState>);
static_assert(std::is_trivially_copyable_v<WorldFrame> && std::is_standard_layout_v<WorldFrame>);
static_assert(std::is_trivially_copyable_v<Command> && std::is_standard_layout_v<Command>);

}  // namespace archangel::shm
