#include "archangel/drivers/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include <archangel/behaviours/portable_math.hpp>

namespace archangel::drivers::sim {

using behaviours::dot;
using behaviours::norm;
using behaviours::norm2;
using behaviours::perp;
using behaviours::wrap_angle;

namespace {

constexpr float kMaxBallSpeed = 8000;

float clampf(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }

// Distance from point c to the segment [a, b].
float segment_distance(Vec c, Vec a, Vec b) {
  const Vec ab = b - a;
  const float len2 = norm2(ab);
  float t = len2 > 0 ? dot(c - a, ab) / len2 : 0.0F;
  t = clampf(t, 0, 1);
  return norm(c - (a + ab * t));
}

}  // namespace

Simulator::Simulator(const config::SystemConfig& cfg)
    : cfg_(cfg), random_(cfg.simulation.seed), arrival_(cfg.simulation.seed ^ 0xA2217A1000000000ULL) {
  tick_ns_ = 1'000'000'000LL / std::max<std::uint32_t>(cfg_.simulation.physics_hz, 1);
  capture_period_ns_ = 1'000'000'000LL / std::max<std::uint32_t>(cfg_.simulation.vision_hz, 1);
  const auto add_robot = [&](const config::RobotConfig& rc, bool is_static) {
    SimRobot r;
    r.team = rc.team;
    r.id = rc.id;
    r.is_static = is_static;
    if (const auto* k = cfg_.kind(rc.kind)) {
      r.kind = *k;
    } else {
      r.kind.radius = cfg_.field.robot_radius;
    }
    r.body.p = {rc.start.x, rc.start.y};
    r.body.theta = rc.start_orientation;
    r.body.radius = r.kind.radius;
    r.command.kind = shm::CommandKind::stop;
    robots_.push_back(r);
  };
  for (const auto& rc : cfg_.robots) add_robot(rc, false);
  if (cfg_.challenge) {
    const auto& ch = *cfg_.challenge;
    for (const auto& rc : ch.static_robots) add_robot(rc, true);
    for (const auto& o : ch.obstacles) {
      obstacles_.push_back({{o.x, o.y}, cfg_.field.obstacle_radius, static_cast<std::uint32_t>(obstacles_.size()), true});
    }
    if (ch.ball) {
      ball_present_ = true;
      ball_.p = {ch.ball->x, ch.ball->y};
    }
    place_random(ch.random_obstacles, true, cfg_.field.obstacle_radius);
    place_random(ch.treasures, false, cfg_.field.obstacle_radius);
    if (!ch.ball && ch.ball_region) {
      ball_present_ = true;
      ball_.p = free_point(*ch.ball_region, 300);
    }
  }
  ball_.radius = cfg_.field.ball_radius;
  touching_.assign(robots_.size(), std::vector<std::uint8_t>(obstacles_.size(), 0));
  place_cameras();
}

void Simulator::place_cameras() {
  const auto& s = cfg_.simulation;
  constexpr float kEverywhere = 1e30F;
  if (s.cameras <= 1) {
    cameras_[0] = {{s.camera_x, s.camera_y}, s.camera_height, -kEverywhere, kEverywhere, -kEverywhere, kEverywhere, {}};
    camera_count_ = 1;
    return;
  }
  // Cells: columns along the field's length, two rows (one for two cameras).
  const std::uint32_t n = std::min<std::uint32_t>(s.cameras, static_cast<std::uint32_t>(cameras_.size()));
  const std::uint32_t rows = n == 2 ? 1 : 2;
  const std::uint32_t cols = n / rows;
  const float w = cfg_.field.length / static_cast<float>(cols);
  const float h = cfg_.field.width / static_cast<float>(rows);
  // The calibration errors come from their own stream of the seed, so the placements and the
  // noise of a seed do not depend on them.
  Random errors(s.seed ^ 0xCA11B2A7E0000000ULL);
  camera_count_ = n;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t c = k % cols;
    const std::uint32_t r = k / cols;
    Camera& cam = cameras_[k];
    cam.at = {w * (static_cast<float>(c) + 0.5F), h * (static_cast<float>(r) + 0.5F)};
    cam.height = s.camera_height;
    cam.x0 = c == 0 ? -kEverywhere : w * static_cast<float>(c) - s.camera_overlap_mm;
    cam.x1 = c + 1 == cols ? kEverywhere : w * static_cast<float>(c + 1) + s.camera_overlap_mm;
    cam.y0 = r == 0 ? -kEverywhere : h * static_cast<float>(r) - s.camera_overlap_mm;
    cam.y1 = r + 1 == rows ? kEverywhere : h * static_cast<float>(r + 1) + s.camera_overlap_mm;
    const auto sigma = static_cast<double>(s.camera_calibration_mm);
    cam.error = {static_cast<float>(errors.normal() * sigma), static_cast<float>(errors.normal() * sigma)};
    cam.next_capture_ns = static_cast<std::int64_t>(k) * s.camera_skew_us * 1000 % std::max<std::int64_t>(capture_period_ns_, 1);
  }
}

Vec Simulator::free_point(const config::Rect& r, float clearance) noexcept {
  Vec best{r.x + r.width / 2, r.y + r.height / 2};
  float best_gap = -1;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const Vec p{static_cast<float>(random_.uniform(static_cast<double>(r.x), static_cast<double>(r.x + r.width))),
                static_cast<float>(random_.uniform(static_cast<double>(r.y), static_cast<double>(r.y + r.height)))};
    float gap = 1e9F;
    for (const auto& rb : robots_) {
      if (rb.present) gap = std::min(gap, norm(p - rb.body.p));
    }
    for (const auto& o : obstacles_) gap = std::min(gap, norm(p - o.p));
    if (ball_present_) gap = std::min(gap, norm(p - ball_.p));
    if (gap >= clearance) return p;
    if (gap > best_gap) {
      best_gap = gap;
      best = p;
    }
  }
  return best;
}

void Simulator::place_random(const config::RandomObjects& spec, bool solid, float radius) {
  for (std::uint32_t i = 0; i < spec.count && obstacles_.size() < capacity::kObstacles; ++i) {
    const Vec p = free_point(spec.region, spec.min_separation);
    obstacles_.push_back({p, radius, static_cast<std::uint32_t>(obstacles_.size()), solid});
  }
}

void Simulator::place_ball(Vec p, Vec v) noexcept {
  ball_present_ = true;
  ball_.p = p;
  ball_.v = v;
}

void Simulator::clear_ball(float clearance, float close_by) noexcept {
  for (auto& r : robots_) {
    if (!r.present) continue;
    Body& b = r.body;
    const Vec d = b.p - ball_.p;
    const float dist = norm(d);
    const float min = b.radius + ball_.radius + clearance;
    if (dist < min) {
      // Straight away from the ball; from its centre, backwards along its heading.
      const auto [s, c] = behaviours::portable::sincos(b.theta);
      const Vec away = dist > 1e-3F ? d * (1.0F / dist) : Vec{-c, -s};
      b.p = ball_.p + away * min;
    }
    if (dist < close_by) {
      b.v = {};
      b.omega = 0;
    }
  }
}

bool Simulator::ball_in_their_goal() const noexcept {
  const auto& f = cfg_.field;
  return ball_present_ && ball_.p.x > f.length && ball_.p.y >= f.goal_low() && ball_.p.y <= f.goal_high();
}

void Simulator::place_robot(std::size_t robot, Vec p, float theta, Vec v, float omega) noexcept {
  SimRobot& r = robots_[robot];
  r.present = true;
  r.body.p = p;
  r.body.theta = theta;
  r.body.v = v;
  r.body.omega = omega;
  r.command = shm::Command{};
  r.command.robot = static_cast<std::uint16_t>(robot);
}

void Simulator::take_off(std::size_t robot) noexcept {
  SimRobot& r = robots_[robot];
  place_robot(robot, r.body.p, r.body.theta);
  r.present = false;
  r.touching_ball = false;
  r.kicking = false;
  std::fill(touching_[robot].begin(), touching_[robot].end(), std::uint8_t{0});
}

bool Simulator::ball_in_our_goal() const noexcept {
  const auto& f = cfg_.field;
  return ball_present_ && ball_.p.x < 0 && ball_.p.y >= f.goal_low() && ball_.p.y <= f.goal_high();
}

void Simulator::step() noexcept {
  const float dt = static_cast<float>(tick_ns_) * 1e-9F;
  for (auto& r : robots_) step_robot(r, dt);
  collide_robots();
  step_ball(dt);
  now_ns_ += tick_ns_;
  for (std::size_t k = 0; k < camera_count_; ++k) {
    if (now_ns_ >= cameras_[k].next_capture_ns) {
      capture(k);
      cameras_[k].next_capture_ns += capture_period_ns_;
    }
  }
}

void Simulator::step_robot(SimRobot& r, float dt) noexcept {
  Body& b = r.body;
  if (!r.present) return;
  if (r.is_static) {
    b.v = {};
    b.omega = 0;
    return;
  }
  const auto& k = r.kind;
  const auto [s, c] = behaviours::portable::sincos(b.theta);
  Vec target{};
  float target_omega = 0;
  if (r.command.kind != shm::CommandKind::stop) {
    const float vy = k.drive == config::Drive::differential ? 0.0F : r.command.vy;
    target = {c * r.command.vx - s * vy, s * r.command.vx + c * vy};
    target_omega = r.command.omega;
  }
  const float speed = norm(target);
  if (speed > k.max_speed) target = target * (k.max_speed / speed);
  target_omega = clampf(target_omega, -k.max_omega, k.max_omega);
  Vec dv = target - b.v;
  const float dv_len = norm(dv);
  const float max_dv = k.max_accel * dt;
  if (dv_len > max_dv) dv = dv * (max_dv / dv_len);
  b.v += dv;
  const float dw = clampf(target_omega - b.omega, -k.max_alpha * dt, k.max_alpha * dt);
  b.omega += dw;
  if (k.drive == config::Drive::differential) {
    const Vec heading{c, s};
    b.v = heading * dot(b.v, heading);  // tracks do not slide sideways
  }
  b.p += b.v * dt;
  b.theta = wrap_angle(b.theta + b.omega * dt);
}

void Simulator::collide_robots() noexcept {
  const auto& f = cfg_.field;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Body& b = robots_[i].body;
    if (robots_[i].is_static || !robots_[i].present) continue;
    // Walls.
    if (b.p.x < b.radius) {
      b.p.x = b.radius;
      b.v.x = std::max(b.v.x, 0.0F);
    }
    if (b.p.x > f.length - b.radius) {
      b.p.x = f.length - b.radius;
      b.v.x = std::min(b.v.x, 0.0F);
    }
    if (b.p.y < b.radius) {
      b.p.y = b.radius;
      b.v.y = std::max(b.v.y, 0.0F);
    }
    if (b.p.y > f.width - b.radius) {
      b.p.y = f.width - b.radius;
      b.v.y = std::min(b.v.y, 0.0F);
    }
    // Solid obstacles; touches are counted when contact starts.
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      const auto& ob = obstacles_[o];
      if (!ob.solid) continue;
      const Vec d = b.p - ob.p;
      const float dist = norm(d);
      const float min = b.radius + ob.radius;
      if (dist < min + 1.0F) {
        if (touching_[i][o] == 0) {
          touching_[i][o] = 1;
          ++robots_[i].obstacle_touches;
        }
      } else if (dist > min + 5.0F) {
        touching_[i][o] = 0;
      }
      if (dist < min && dist > 1e-3F) {
        const Vec n = d * (1.0F / dist);
        b.p = ob.p + n * min;
        const float vn = dot(b.v, n);
        if (vn < 0) b.v = b.v - n * vn;
      }
    }
  }
  // Robot against robot: split the overlap between the movable ones.
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    for (std::size_t j = i + 1; j < robots_.size(); ++j) {
      if (!robots_[i].present || !robots_[j].present) continue;
      Body& a = robots_[i].body;
      Body& c = robots_[j].body;
      const Vec d = a.p - c.p;
      const float dist = norm(d);
      const float min = a.radius + c.radius;
      if (dist >= min || dist < 1e-3F) continue;
      const Vec n = d * (1.0F / dist);
      const float overlap = min - dist;
      const bool sa = robots_[i].is_static;
      const bool sc = robots_[j].is_static;
      if (sa && sc) continue;
      const float share_a = sa ? 0.0F : (sc ? 1.0F : 0.5F);
      a.p += n * (overlap * share_a);
      c.p += n * (-overlap * (1.0F - share_a));
      const float van = dot(a.v, n);
      if (!sa && van < 0) a.v = a.v - n * van;
      const float vcn = dot(c.v, n);
      if (!sc && vcn > 0) c.v = c.v - n * vcn;
    }
  }
}

void Simulator::step_ball(float dt) noexcept {
  if (!ball_present_) return;
  const auto& f = cfg_.field;
  const auto& s = cfg_.simulation;
  Body& b = ball_;
  const float speed = norm(b.v);
  const float slow = s.ball_rolling_friction * dt;
  b.v = speed <= slow ? Vec{} : b.v * ((speed - slow) / speed);
  b.p += b.v * dt;
  const float r = b.radius;
  const float e = s.wall_restitution;
  // Side walls of the field.
  if (b.p.y < r && b.p.x >= 0 && b.p.x <= f.length) {
    b.p.y = r;
    b.v.y = std::fabs(b.v.y) * e;
  }
  if (b.p.y > f.width - r && b.p.x >= 0 && b.p.x <= f.length) {
    b.p.y = f.width - r;
    b.v.y = -std::fabs(b.v.y) * e;
  }
  // Goal lines: a wall, except the goal mouth, which leads into a pocket of the goal's depth.
  for (int side = 0; side < 2; ++side) {
    const float line = side == 0 ? 0.0F : f.length;
    const float out = side == 0 ? -1.0F : 1.0F;   // pointing out of the field
    const float past = (b.p.x - line) * out;       // > 0: beyond the goal line
    if (past <= 0) {
      const bool in_mouth = b.p.y - r >= f.goal_low() && b.p.y + r <= f.goal_high();
      if (past + r > 0 && !in_mouth) {  // touching the line outside the mouth: bounce
        b.p.x = line - out * r;
        b.v.x = -out * std::fabs(b.v.x) * e;
      }
    } else {  // in the pocket: the net absorbs the ball
      constexpr float kNet = 0.1F;
      if (past + r > f.goal_depth) {
        b.p.x = line + out * (f.goal_depth - r);
        b.v.x = -out * std::fabs(b.v.x) * kNet;
      }
      if (b.p.y - r < f.goal_low()) {
        b.p.y = f.goal_low() + r;
        b.v.y = std::fabs(b.v.y) * kNet;
      }
      if (b.p.y + r > f.goal_high()) {
        b.p.y = f.goal_high() - r;
        b.v.y = -std::fabs(b.v.y) * kNet;
      }
    }
  }
  // Robots push and kick the ball.
  for (auto& rb : robots_) {
    if (!rb.present) continue;  // taken off: its contact and kick ended then
    const Body& body = rb.body;
    const Vec d = b.p - body.p;
    const float dist = norm(d);
    const float min = r + body.radius;
    if (dist < min + 1.0F) {
      if (!rb.touching_ball) ++rb.ball_touches;
      rb.touching_ball = true;
    } else if (dist > min + 5.0F) {
      rb.touching_ball = false;
    }
    const auto [hs, hc] = behaviours::portable::sincos(body.theta);
    const Vec heading{hc, hs};
    const bool kicks = rb.kind.kicker && rb.command.kick != shm::KickCommand::none && dist < min + 20.0F &&
                       dist > 1e-3F && dot(d * (1.0F / dist), heading) > 0.87F;
    if (kicks) {
      b.v = heading * std::min(rb.command.kick_speed, kMaxBallSpeed) + body.v;
      if (!rb.kicking) ++(rb.command.kick == shm::KickCommand::chip ? rb.chip_kicks : rb.flat_kicks);
    }
    rb.kicking = kicks;
    if (dist >= min) continue;
    const Vec n = dist > 1e-3F ? d * (1.0F / dist) : heading;
    b.p = body.p + n * min;
    const Vec contact = body.v + perp(n) * (body.omega * body.radius);
    const float vn = dot(b.v - contact, n);
    if (vn < 0) b.v = b.v - n * ((1.0F + s.ball_restitution) * vn);
  }
  for (const auto& o : obstacles_) {
    if (!o.solid) continue;
    const Vec d = b.p - o.p;
    const float dist = norm(d);
    const float min = r + o.radius;
    if (dist >= min || dist < 1e-3F) continue;
    const Vec n = d * (1.0F / dist);
    b.p = o.p + n * min;
    const float vn = dot(b.v, n);
    if (vn < 0) b.v = b.v - n * ((1.0F + e) * vn);
  }
  const float v = norm(b.v);
  if (v > kMaxBallSpeed) b.v = b.v * (kMaxBallSpeed / v);
}

bool Simulator::ball_hidden(const Camera& camera) const noexcept {
  const auto& s = cfg_.simulation;
  const Vec cam = camera.at;
  const float rise = camera.height - ball_.radius;
  if (rise <= 0) return false;
  const float share = std::clamp((s.robot_height - ball_.radius) / rise, 0.0F, 1.0F);
  const Vec top = ball_.p + (cam - ball_.p) * share;  // where the line of sight leaves robot height
  for (const auto& r : robots_) {
    if (r.present && segment_distance(r.body.p, ball_.p, top) < r.body.radius) return true;
  }
  return false;
}

void Simulator::capture(std::size_t k) noexcept {
  const auto& s = cfg_.simulation;
  const auto seen = [&]() { return random_.uniform() >= static_cast<double>(s.dropout); };
  const auto noisy = [&](float v, float sigma) { return v + static_cast<float>(random_.normal() * static_cast<double>(sigma)); };
  // One camera's detection (synchronised cameras capture at one tick, in camera order).
  Camera& cam = cameras_[k];
  RawDetection d;
  d.capture_ns = now_ns_;
  d.frame_number = ++cam.frames;
  d.camera = static_cast<std::uint32_t>(k);
  const auto x = [&](Vec p) { return noisy(p.x, s.position_noise_mm) + cam.error.x; };
  const auto y = [&](Vec p) { return noisy(p.y, s.position_noise_mm) + cam.error.y; };
  if (ball_present_ && cam.sees(ball_.p) && seen() && !(s.occlusion && ball_hidden(cam))) {
    d.balls[0].x = x(ball_.p);
    d.balls[0].y = y(ball_.p);
    d.balls[0].confidence = 0.95F;
    d.ball_count = 1;
  }
  for (const auto& r : robots_) {
    if (!r.present || !cam.sees(r.body.p) || !seen()) continue;
    RawObject o;
    o.x = x(r.body.p);
    o.y = y(r.body.p);
    o.theta = wrap_angle(noisy(r.body.theta, s.orientation_noise_rad));
    o.id = r.id;
    o.has_theta = 1;
    if (r.team == shm::Team::blue && d.blue_count < d.blue.size()) d.blue[d.blue_count++] = o;
    if (r.team == shm::Team::yellow && d.yellow_count < d.yellow.size()) d.yellow[d.yellow_count++] = o;
  }
  for (const auto& ob : obstacles_) {
    if (!cam.sees(ob.p) || !seen() || d.obstacle_count >= d.obstacles.size()) continue;
    RawObject& o = d.obstacles[d.obstacle_count++];
    o.x = x(ob.p);
    o.y = y(ob.p);
    o.id = ob.id;
  }
  if (pending_size_ == kPending) {  // the consumer fell behind: drop the frame due first
    take_pending(due_first());
  }
  const std::size_t slot = (pending_head_ + pending_size_) % kPending;
  pending_[slot] = d;
  std::int64_t latency_ns = static_cast<std::int64_t>(s.vision_latency_us) * 1000;
  if (s.vision_jitter_us > 0) {
    latency_ns += static_cast<std::int64_t>(arrival_.uniform() * static_cast<double>(s.vision_jitter_us) * 1000.0);
  }
  deliver_at_[slot] = now_ns_ + latency_ns;
  ++pending_size_;
}

// Of the pending frames, the one due first (of equals, the one captured first: without jitter the
// frames arrive in the order they were captured).
std::size_t Simulator::due_first() const noexcept {
  std::size_t first = pending_head_;
  for (std::size_t k = 1; k < pending_size_; ++k) {
    const std::size_t slot = (pending_head_ + k) % kPending;
    if (deliver_at_[slot] < deliver_at_[first]) first = slot;
  }
  return first;
}

// Takes one pending frame out: those queued before it move up a place, so all keep their order.
void Simulator::take_pending(std::size_t slot) noexcept {
  for (std::size_t at = slot; at != pending_head_;) {
    const std::size_t before = (at + kPending - 1) % kPending;
    pending_[at] = pending_[before];
    deliver_at_[at] = deliver_at_[before];
    at = before;
  }
  pending_head_ = (pending_head_ + 1) % kPending;
  --pending_size_;
}

bool Simulator::poll_vision(RawDetection& out) noexcept {
  if (pending_size_ == 0) return false;
  const std::size_t slot = due_first();
  if (deliver_at_[slot] > now_ns_) return false;
  out = pending_[slot];
  take_pending(slot);
  return true;
}

}  // namespace archangel::drivers::sim
