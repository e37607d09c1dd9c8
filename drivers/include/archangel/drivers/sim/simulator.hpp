#pragma once
// The field simulator: a seeded 2D world stepped at a fixed physics rate.
//  - robots: holonomic or differential drives with speed, acceleration and turn limits; a
//    differential drive has no sideways velocity; static robots (a goalkeeper) do not move;
//  - ball: rolling friction, bounces off walls, robots and obstacles (restitution), pushed along
//    by a robot driving into it (dribbling by pushing), kicked by robots with a kicker;
//  - walls around the field with a goal mouth and pocket at each end (the ball can go in);
//  - static obstacles (solid) and treasures (seen by vision as obstacles, not solid);
//  - vision: frames at a rate, delivered after a latency (with vision_jitter_us, each up to that
//    much later again, so that frames of cameras close in time come out of order), with position
//    and orientation noise, per-object dropouts, and the ball hidden behind robots from an angled
//    camera (thesis 4.2); or, as SSL-Vision and grSim see a field, several overhead cameras in a grid, each its own
//    detection of its cell and an overlap into its neighbours' (the objects there seen twice or
//    four times), each with a fixed calibration error, and the ball hidden from each on its own.
// Coordinates: the behaviour frame (mm, rad). Deterministic for a seed.
#include <array>
#include <cstdint>
#include <vector>

#include <archangel/behaviours/geometry.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/sim/random.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers::sim {

using behaviours::Vec;

struct Body {
  Vec p;
  Vec v;
  float theta = 0;
  float omega = 0;
  float radius = 0;
};

struct SimRobot {
  Body body;
  shm::Team team = shm::Team::blue;
  std::uint32_t id = 0;
  bool is_static = false;
  // On the field. One taken off (grSim's `turnon`, the simulation protocol's `present`, false)
  // neither moves nor touches anything, and no camera sees it, until it is put back.
  bool present = true;
  config::RobotKindConfig kind;
  shm::Command command;  // what it is executing
  std::uint32_t obstacle_touches = 0;
  std::uint32_t ball_touches = 0;  // contacts with the ball (each counted when it starts)
  bool touching_ball = false;
  // Kicks its kicker fired, by type (each counted on the first step it sped the ball: it fires on
  // every step the ball is still at it).
  std::uint32_t flat_kicks = 0;
  std::uint32_t chip_kicks = 0;
  bool kicking = false;
};

struct SimObstacle {
  Vec p;
  float radius = 100;
  std::uint32_t id = 0;
  bool solid = true;  // treasures are not
};

class Simulator {
 public:
  // Robots: every configured robot (controlled), then the challenge's static robots. Obstacles and
  // treasures: the challenge's fixed ones and its random ones for this seed.
  explicit Simulator(const config::SystemConfig& cfg);

  [[nodiscard]] std::int64_t now_ns() const noexcept { return now_ns_; }
  [[nodiscard]] std::int64_t tick_ns() const noexcept { return tick_ns_; }
  void step() noexcept;

  void command(std::size_t robot, const shm::Command& c) noexcept { robots_[robot].command = c; }

  // A vision frame whose delivery time has come; false when none is due.
  [[nodiscard]] bool poll_vision(RawDetection& out) noexcept;

  [[nodiscard]] std::vector<SimRobot>& robots() noexcept { return robots_; }
  [[nodiscard]] const std::vector<SimRobot>& robots() const noexcept { return robots_; }
  [[nodiscard]] const std::vector<SimObstacle>& obstacles() const noexcept { return obstacles_; }
  [[nodiscard]] const Body& ball() const noexcept { return ball_; }
  void place_ball(Vec p, Vec v = {}) noexcept;
  // Room for the ball where it is (the simulation protocol's `teleport_safely`): each robot on the
  // field that it overlaps moved straight away from it until they are `clearance` apart, and each
  // robot within `close_by` of it (centre to centre) stopped.
  void clear_ball(float clearance, float close_by) noexcept;
  // Puts a robot at `p`, turned to `theta`, moving at `v` and `omega`, its command dropped (it
  // stands until its next); one taken off is put back on the field so.
  void place_robot(std::size_t robot, Vec p, float theta, Vec v = {}, float omega = 0) noexcept;
  // Takes a robot off the field (`present` false): it stops, its command is dropped and it touches
  // nothing until `place_robot` puts it back.
  void take_off(std::size_t robot) noexcept;
  [[nodiscard]] bool ball_in_their_goal() const noexcept;
  [[nodiscard]] bool ball_in_our_goal() const noexcept;
  [[nodiscard]] Random& random() noexcept { return random_; }
  // The cameras (<simulation cameras>) and each one's calibration error, mm, in the behaviour frame.
  [[nodiscard]] std::size_t camera_count() const noexcept { return camera_count_; }
  [[nodiscard]] Vec camera_error(std::size_t camera) const noexcept { return cameras_[camera].error; }
  [[nodiscard]] const config::SystemConfig& config() const noexcept { return cfg_; }
  // Uniformly random point in `r` at least `clearance` from every robot, obstacle and the ball.
  [[nodiscard]] Vec free_point(const config::Rect& r, float clearance) noexcept;

 private:
  void step_robot(SimRobot& r, float dt) noexcept;
  void collide_robots() noexcept;
  void step_ball(float dt) noexcept;
  void capture(std::size_t camera) noexcept;
  // A camera: where it hangs, what it sees (its cell and the overlap; unbounded at the field's
  // edges) and its calibration error.
  struct Camera {
    Vec at;
    float height = 0;
    float x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    Vec error;
    std::int64_t next_capture_ns = 0;
    std::uint64_t frames = 0;
    [[nodiscard]] bool sees(Vec p) const noexcept { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
  };
  void place_cameras();
  [[nodiscard]] std::size_t due_first() const noexcept;
  void take_pending(std::size_t slot) noexcept;
  [[nodiscard]] bool ball_hidden(const Camera& camera) const noexcept;
  void place_random(const config::RandomObjects& spec, bool solid, float radius);

  config::SystemConfig cfg_;
  Random random_;
  Random arrival_;  // the frames' jitter (vision_jitter_us): its own stream, so noise is as without it
  std::vector<SimRobot> robots_;
  std::vector<SimObstacle> obstacles_;
  Body ball_;
  bool ball_present_ = false;
  std::int64_t now_ns_ = 0;
  std::int64_t tick_ns_ = 1'000'000;
  std::int64_t capture_period_ns_ = 0;
  std::array<Camera, 8> cameras_{};
  std::size_t camera_count_ = 1;
  static constexpr std::size_t kPending = 64;
  std::array<RawDetection, kPending> pending_{};
  std::array<std::int64_t, kPending> deliver_at_{};
  std::size_t pending_head_ = 0;
  std::size_t pending_size_ = 0;
  std::vector<std::vector<std::uint8_t>> touching_;  // [robot][obstacle]
};

}  // namespace archangel::drivers::sim
