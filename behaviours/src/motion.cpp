#include "archangel/behaviours/motion.hpp"

#include <algorithm>
#include <cmath>

#include "archangel/behaviours/portable_math.hpp"

namespace archangel::behaviours {

MotionParams motion_params(const config::RobotKindConfig& kind, const config::FieldConfig& field) {
  MotionParams p;
  p.drive = kind.drive;
  p.radius = kind.radius;
  p.max_speed = kind.max_speed;
  p.max_omega = kind.max_omega;
  p.turn_gain = kind.turn_gain;
  p.min_turn_radius = kind.min_turn_radius;
  p.fields = kind.fields;
  p.braking = 0.65F * kind.max_accel;  // plan with a margin below what the robot can do
  p.field_length = field.length;
  p.field_width = field.width;
  p.robot_radius = field.robot_radius;
  p.obstacle_radius = field.obstacle_radius;
  p.ball_radius = field.ball_radius;
  return p;
}

namespace {

constexpr float kMinClearance = 10;

// Speed of the push at clearance c for a field of range R and gain (the push at R / 2).
float push(float c, float range, float gain) noexcept {
  if (range <= 0 || c >= range) return 0;
  c = std::max(c, kMinClearance);
  return gain * range * (1.0F / c - 1.0F / range);
}

constexpr float kSafety = 60;  // mm kept free in front of an avoided object (latency, velocity-estimate lag)

// Caps the speed towards an object at what the robot can still brake from before touching it:
// v . n <= sqrt(2 a (clearance - safety)); moving past it (the tangential part) stays free.
void brake_towards(Vec& v, Vec p, Vec object, float clearance, float braking) noexcept {
  Vec n = object - p;
  const float len = norm(n);
  if (len < 1e-3F) return;
  n = n * (1.0F / len);
  const float closing = dot(v, n);
  if (closing <= 0) return;
  const float allowed = std::sqrt(2.0F * braking * std::max(clearance - kSafety, 0.0F));
  if (closing > allowed) v = v - n * (closing - allowed);
}

struct Field {
  Vec p;
  Vec towards_goal;  // unit, or zero
  float goal_distance;
  float self_radius;
  float tangential;
  Vec moving;  // unit of the robot's measured velocity, or zero
  Vec sum;
  // `reach`: the obstacle's radius. An obstacle wholly beyond the goal along the way there cannot
  // be hit before the robot stops, so it does not repel: otherwise a goal close to an obstacle
  // (a set-up point behind the ball) would lie inside its repulsion and never be reached.
  // `inward` (a wall's, unit): the push's direction when the robot is seen on or beyond the wall's
  // line (vision noise at a wall, a vision field wider than the behaviour field), where away from
  // `from` would push it further out.
  void repel(Vec from, float clearance, float range, float gain, float reach, Vec inward = {}) noexcept {
    const float m = push(clearance, range, gain);
    if (m <= 0) return;
    if (dot(from - p, towards_goal) - (self_radius + reach) > goal_distance) return;
    Vec n = p - from;
    if (norm2(inward) > 0 && dot(n, inward) <= 0) {
      n = inward;
    } else {
      const float len = norm(n);
      if (len < 1e-3F) return;
      n = n * (1.0F / len);
    }
    // Slide towards the goal's side; when the obstacle is right on the way, the side the robot
    // is already moving to decides, so noise cannot flip it from one cycle to the next.
    Vec t = perp(n);
    if (dot(t, towards_goal) + 0.5F * dot(t, moving) < 0) t = t * -1.0F;
    // Only slide sideways when the obstacle is ahead; behind us the push alone is enough.
    const float ahead = dot(n * -1.0F, towards_goal) > 0 ? tangential : 0.0F;
    sum += (n + t * ahead) * m;
  }
};

}  // namespace

PathPlanner make_planner(const MotionParams& params) {
  return PathPlanner(params.field_length, params.field_width, params.radius, 60.0F);
}

MotionOutput plan_motion(const MotionParams& prm, const Intent& in, const shm::WorldFrame& f, shm::Team team,
                         std::uint32_t id, PathPlanner* planner, float lookahead_s) noexcept {
  MotionOutput out;
  if (id >= capacity::kRobotsPerTeam) return out;
  const shm::ObjectState& self = f.team(team)[id];
  if (self.found == 0) return out;
  // Latency compensation: the robot moves on while the frame travels and the command is sent.
  const float ahead = std::clamp(lookahead_s, 0.0F, 0.2F);
  const Vec p{self.x + self.vx * ahead, self.y + self.vy * ahead};
  const float theta = wrap_angle(self.theta + self.omega * ahead);

  // The robot's own speeds and acceleration are in world mm; the frame is `scale` times the world.
  // A goto's maxSpeed is the behaviour author's, in the behaviour frame.
  const float scale = shm::scale_of(f);
  float max_speed = prm.max_speed * scale;
  const float braking = prm.braking * scale;
  if ((in.control & flag::kMaxSpeedSet) != 0) max_speed = std::min(max_speed, in.max_speed);
  const auto avoid = [&](std::uint8_t set, std::uint8_t on, bool fallback) {
    return (in.control & set) != 0 ? (in.control & on) != 0 : fallback;
  };
  const bool avoid_ball = avoid(flag::kAvoidBallSet, flag::kAvoidBall, prm.fields.avoid_ball);
  const bool avoid_obstacles = avoid(flag::kAvoidObstaclesSet, flag::kAvoidObstacles, prm.fields.avoid_obstacles);
  const bool avoid_robots = avoid(flag::kAvoidRobotsSet, flag::kAvoidRobots, prm.fields.avoid_robots);

  Vec v{};
  if (in.motion == Intent::Motion::go_to && in.unresolved == 0) {
    const Vec e = Vec{in.x, in.y} - p;
    const float dist = norm(e);
    if (dist > in.tolerance) {
      out.moving = 1;
      out.aim_x = in.x;
      out.aim_y = in.y;
      Vec dir = e * (1.0F / dist);
      v = e * prm.fields.attraction_gain;
      if (planner != nullptr) {
        // What the robot must keep clear of, for the planner.
        std::array<Disc, PathPlanner::kMaxDiscs> discs{};
        std::size_t n = 0;
        if (avoid_obstacles) {
          for (const auto& o : f.obstacles) {
            if (o.found != 0 && n < discs.size()) discs[n++] = {{o.x, o.y}, prm.obstacle_radius};
          }
        }
        if (avoid_robots) {
          for (int t = 0; t < 2; ++t) {
            const auto& robots = t == 0 ? f.blue : f.yellow;
            const auto which = t == 0 ? shm::Team::blue : shm::Team::yellow;
            for (std::size_t i = 0; i < robots.size(); ++i) {
              if (robots[i].found == 0 || (which == team && i == id) || n >= discs.size()) continue;
              discs[n++] = {{robots[i].x, robots[i].y}, prm.robot_radius};
            }
          }
        }
        if (avoid_ball && f.ball.found != 0 && n < discs.size()) discs[n++] = {{f.ball.x, f.ball.y}, prm.ball_radius};
        const auto way = planner->plan(p, {in.x, in.y}, discs.data(), n);
        if (!way.direct && way.found) {
          const Vec w = way.waypoint - p;
          const float wl = norm(w);
          if (wl > 1.0F) {
            out.planned = 1;
            out.aim_x = way.waypoint.x;
            out.aim_y = way.waypoint.y;
            dir = w * (1.0F / wl);
            v = dir * (prm.fields.attraction_gain * dist);  // speed from the distance still to go
          }
        }
      }
      const Vec measured{self.vx, self.vy};
      const float measured_speed = norm(measured);
      const Vec moving = measured_speed > 50.0F ? measured * (1.0F / measured_speed) : Vec{};
      Field field{p, dir, dist, prm.radius, prm.fields.tangential, moving, {}};
      const auto& cfg = prm.fields;
      if (avoid_obstacles) {
        for (const auto& o : f.obstacles) {
          if (o.found == 0) continue;
          const Vec c{o.x, o.y};
          field.repel(c, norm(p - c) - prm.radius - prm.obstacle_radius, cfg.obstacle_range, cfg.obstacle_gain,
                      prm.obstacle_radius);
        }
      }
      if (avoid_robots) {
        for (int t = 0; t < 2; ++t) {
          const auto& robots = t == 0 ? f.blue : f.yellow;
          const auto which = t == 0 ? shm::Team::blue : shm::Team::yellow;
          for (std::size_t i = 0; i < robots.size(); ++i) {
            if (robots[i].found == 0 || (which == team && i == id)) continue;
            const Vec c{robots[i].x, robots[i].y};
            field.repel(c, norm(p - c) - prm.radius - prm.robot_radius, cfg.robot_range, cfg.robot_gain,
                        prm.robot_radius);
          }
        }
      }
      if (avoid_ball && f.ball.found != 0) {
        const Vec c{f.ball.x, f.ball.y};
        field.repel(c, norm(p - c) - prm.radius - prm.ball_radius, cfg.ball_range, cfg.ball_gain, prm.ball_radius);
      }
      // Walls: the nearest point of each side of the field.
      field.repel({0, p.y}, p.x - prm.radius, cfg.wall_range, cfg.wall_gain, 0, {1, 0});
      field.repel({prm.field_length, p.y}, prm.field_length - p.x - prm.radius, cfg.wall_range, cfg.wall_gain, 0,
                  {-1, 0});
      field.repel({p.x, 0}, p.y - prm.radius, cfg.wall_range, cfg.wall_gain, 0, {0, 1});
      field.repel({p.x, prm.field_width}, prm.field_width - p.y - prm.radius, cfg.wall_range, cfg.wall_gain, 0,
                  {0, -1});
      v += field.sum;
      // Saturate first: the braking filter below removes only what exceeds a speed the robot
      // can actually have; applied to the unsaturated attraction it would turn the direction.
      const float raw = norm(v);
      if (raw > max_speed) v = v * (max_speed / raw);
      // Never faster towards anything avoided than the robot can brake from before contact.
      if (avoid_obstacles) {
        for (const auto& o : f.obstacles) {
          if (o.found == 0) continue;
          const Vec c{o.x, o.y};
          brake_towards(v, p, c, norm(p - c) - prm.radius - prm.obstacle_radius, braking);
        }
      }
      if (avoid_robots) {
        for (int t = 0; t < 2; ++t) {
          const auto& robots = t == 0 ? f.blue : f.yellow;
          const auto which = t == 0 ? shm::Team::blue : shm::Team::yellow;
          for (std::size_t i = 0; i < robots.size(); ++i) {
            if (robots[i].found == 0 || (which == team && i == id)) continue;
            const Vec c{robots[i].x, robots[i].y};
            brake_towards(v, p, c, norm(p - c) - prm.radius - prm.robot_radius, braking);
          }
        }
      }
      if (avoid_ball && f.ball.found != 0) {
        const Vec c{f.ball.x, f.ball.y};
        brake_towards(v, p, c, norm(p - c) - prm.radius - prm.ball_radius, braking);
      }
      brake_towards(v, p, {p.x - 1, p.y}, p.x - prm.radius, braking);
      brake_towards(v, p, {p.x + 1, p.y}, prm.field_length - p.x - prm.radius, braking);
      brake_towards(v, p, {p.x, p.y - 1}, p.y - prm.radius, braking);
      brake_towards(v, p, {p.x, p.y + 1}, prm.field_width - p.y - prm.radius, braking);
      // Never faster than the robot can brake to a stop at the goal (v^2 = 2 a d).
      const float limit = std::min(max_speed, std::sqrt(2.0F * braking * std::max(dist - in.tolerance, 0.0F)));
      const float speed = norm(v);
      if (speed > limit) v = v * (limit / speed);
    }
  }

  // Heading.
  bool has_target_heading = false;
  float target_heading = theta;
  if (in.has_face != 0) {
    const Vec d = Vec{in.face_x, in.face_y} - p;
    if (norm2(d) > 1.0F) {
      target_heading = fast_atan2(d.y, d.x) + (in.face_direction == TurnDirection::away_from ? kPi : 0.0F);
      has_target_heading = true;
    }
  } else if (in.has_heading != 0) {
    target_heading = in.heading;
    has_target_heading = true;
  }

  out.world_vx = v.x;
  out.world_vy = v.y;
  const auto [s, c] = portable::sincos(theta);
  if (prm.drive == config::Drive::holonomic) {
    out.vx = (c * v.x + s * v.y) / scale;  // in the robot's own units
    out.vy = (-s * v.x + c * v.y) / scale;
    if (has_target_heading) {
      out.omega = std::clamp(prm.turn_gain * wrap_angle(target_heading - theta), -prm.max_omega, prm.max_omega);
    }
    return out;
  }
  // Differential drive: steer towards the wanted velocity; reverse when it points behind.
  const float speed = norm(v);
  if (speed > 1.0F) {
    float travel = fast_atan2(v.y, v.x);
    float error = wrap_angle(travel - theta);
    float sign = 1.0F;
    if (std::fabs(error) > kPi / 2) {
      sign = -1.0F;
      error = wrap_angle(error + kPi);
    }
    // Keep rolling while turning hard, so a tank that cannot turn on the spot can still steer.
    const float forward = speed * std::max(portable::cos(error), 0.3F) / scale;  // the robot's own units
    out.vx = sign * forward;
    out.omega = std::clamp(prm.turn_gain * error, -prm.max_omega, prm.max_omega);
  } else if (has_target_heading) {
    out.omega = std::clamp(prm.turn_gain * wrap_angle(target_heading - theta), -prm.max_omega, prm.max_omega);
  }
  if (prm.min_turn_radius > 0) {
    const float limit = std::fabs(out.vx) / prm.min_turn_radius;
    out.omega = std::clamp(out.omega, -limit, limit);
  }
  return out;
}

}  // namespace archangel::behaviours
