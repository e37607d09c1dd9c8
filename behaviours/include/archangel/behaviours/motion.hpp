#pragma once
// Motion: turns an engine Intent into a velocity in the robot frame, with potential-field obstacle
// avoidance (thesis 3.2.5, after Khatib 1986) and, around obstacles in the way, the grid path
// planner of planner.hpp (thesis 3.2.3). noexcept, no allocation.
//
// Field model, for a robot at p heading for g:
//   attraction  v = attraction_gain * (g - p), saturated at the speed limit;
//   repulsion   each obstacle, other robot, wall and (if avoided) the ball within `range` of the
//               robot's edge pushes it away with speed gain * R * (1/c - 1/R), c the clearance
//               (surface to surface, at least 10 mm), R the range — `gain` is the push at half the
//               range — plus `tangential` times that speed sideways, towards the goal, so the robot
//               slides around an obstacle instead of stopping in front of it; a wall pushes
//               inwards, also a robot seen beyond its line;
//   the sum is capped at the speed limit (the kind's, or a goto's maxSpeed if lower) and at the
//   speed from which the robot can still brake to a stop at the goal (v = sqrt(2 a d)). An
//   obstacle wholly beyond the goal along the way does not repel (it cannot be hit before the robot
//   stops; otherwise a goal near an obstacle would lie inside its field and never be reached).
//   Finally the speed towards every avoided object and wall is capped so the robot can still brake
//   before touching it (v . n <= sqrt(2 a (clearance - 60 mm)), a = 65 % of the acceleration limit): passing by stays free.
//   Inside the goto tolerance the robot stops translating. Heading: face the turn's point, else take the
//   goto's orientation, else (differential drives) the direction of travel, else keep it.
// A differential drive cannot move sideways: it steers towards the wanted velocity, drives forward
// with cos(heading error) of it (backwards when the goal is behind), and with min_turn_radius > 0
// it cannot turn faster than forward speed / min_turn_radius (the IR tanks, thesis 4.3.2).
// Units: positions, radii and the fields are the behaviour frame's. The kind's speeds and
// acceleration (and min_turn_radius) are the robot's own, in world mm: with vision scaled by s
// (shm::WorldFrame::scale, grSim's field fitted onto the thesis's), motion plans with them times s
// and gives the velocity divided by s, so the robot drives as it would on a field of the
// behaviour frame's size, whatever the scale.
#include <archangel/config/system.hpp>
#include <archangel/shm/messages.hpp>

#include "archangel/behaviours/engine.hpp"
#include "archangel/behaviours/planner.hpp"

namespace archangel::behaviours {

struct MotionParams {
  config::Drive drive = config::Drive::holonomic;
  float radius = 90;
  float max_speed = 1000;
  float max_omega = 6;
  float turn_gain = 6;
  float min_turn_radius = 0;
  float braking = 1600;  // mm/s^2 the approach profile plans with (a share of the kind's acceleration)
  config::PotentialFieldConfig fields;
  // The world's objects (thesis 3.2.2 radii) and walls.
  float field_length = 2740;
  float field_width = 1520;
  float robot_radius = 90;
  float obstacle_radius = 100;
  float ball_radius = 40;
};

[[nodiscard]] MotionParams motion_params(const config::RobotKindConfig& kind, const config::FieldConfig& field);

struct MotionOutput {
  float vx = 0;     // mm/s, robot frame: forward (the robot's own mm: divided by the frame's scale)
  float vy = 0;     // mm/s, left
  float omega = 0;  // rad/s, counter-clockwise
  float world_vx = 0;  // the same translation in the field frame (behaviour mm/s), for reports
  float world_vy = 0;
  float aim_x = 0;   // where the robot heads: the goal, or the planner's waypoint
  float aim_y = 0;
  std::uint8_t moving = 0;   // a goto outside its tolerance
  std::uint8_t planned = 0;  // the straight way was blocked and the planner chose the way
  std::uint8_t reserved[2] = {0, 0};
};

// `planner` (one per robot, may be null): when the straight way to the goal is blocked, head for
// the planner's waypoint instead of the goal, which gets the robot out of the field's local
// minima (pockets between obstacles and walls).
// `lookahead_s`: how old the frame is when the command takes effect (frame age plus actuation
// delay); motion plans from where the robot will be by then, predicted with its measured velocity.
[[nodiscard]] MotionOutput plan_motion(const MotionParams& params, const Intent& intent, const shm::WorldFrame& frame,
                                       shm::Team team, std::uint32_t id, PathPlanner* planner = nullptr,
                                       float lookahead_s = 0) noexcept;

// A robot kind's planner for this field.
[[nodiscard]] PathPlanner make_planner(const MotionParams& params);

}  // namespace archangel::behaviours
