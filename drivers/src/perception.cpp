#include "archangel/drivers/perception.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

#include <archangel/behaviours/geometry.hpp>
#include <archangel/behaviours/portable_math.hpp>

namespace archangel::drivers {

PerceptualFilter::PerceptualFilter(const config::PerceptionConfig& cfg) noexcept : cfg_(cfg) {}

void PerceptualFilter::reset() noexcept {
  ball_ = Track{};
  blue_.fill(Track{});
  yellow_.fill(Track{});
  obstacles_.fill(Track{});
  frames_ = 0;
  latest_capture_ns_ = 0;
  doubled_ = DoubledViews{};
  offsets_.fill(CameraOffset{});
  learnt_.fill(0);
  cameras_seen_ = 0;
}

namespace {
// Whether an object seen at `from_ns` can have moved `distance` mm by `to_ns` (50 mm for noise).
bool moves_on(std::int64_t from_ns, std::int64_t to_ns, float distance, float max_speed) noexcept {
  const double dt = static_cast<double>(to_ns - from_ns) * 1e-9;
  return !(dt > 0 && static_cast<double>(distance) > static_cast<double>(max_speed) * dt + 50.0);
}
}  // namespace

float PerceptualFilter::observe(Track& tr, const RawObject& o, std::uint32_t camera, std::int64_t t,
                                float max_speed) noexcept {
  const std::uint32_t camera_bit = camera < kAlignedCameras ? 1U << camera : 0U;
  if (tr.count > 0 && t - tr.last_seen_ns > static_cast<std::int64_t>(cfg_.lost_timeout_us) * 1000) {
    // Seen again after it was lost: what it did meanwhile is not known, so its velocity and turn
    // rate are fitted to what is seen from now on (a line through the samples before the gap
    // would give a robot carried across the field, or standing where it stopped, the mean
    // velocity of the gap).
    tr.count = 0;
  }
  if (tr.count > 0) {
    const std::uint32_t last = (tr.head + kHistory - 1) % kHistory;
    const std::int64_t since = t - tr.t[last];
    // A view older than the track's newest sample (a camera whose frames come later than the
    // others'): what it says of the past is not where the object is now, so it is left out.
    if (since <= -kSameInstantNs) return 0;
    if (since < kSameInstantNs) {
      if (const float apart = behaviours::portable::hypot(o.x - tr.x[last], o.y - tr.y[last]); apart > kOneObjectMm) {
        // Views of one instant too far apart to be one object (two robots wearing one pattern, a
        // false ball): not their mean, a place where neither is, but the one nearer where the
        // object was before (when there is no before, the more confident: a false pattern is
        // mostly a poor fit; the first of equals). The sample before is in the ring also when the
        // first view's jump from it started a new track.
        const bool after_jump = tr.count == 1 && tr.count_before_jump > 0;
        const auto take = [&] {
          tr.x[last] = o.x;
          tr.y[last] = o.y;
          tr.views = 1;
          tr.id = o.id;
          tr.confidence = o.confidence;
          tr.cams[last] = camera_bit;
          if (o.has_theta != 0) tr.th[last] = tr.theta = o.theta;
          tr.theta_views = o.has_theta != 0 ? 1 : 0;
        };
        if (tr.count < 2 && !after_jump) {
          if (o.confidence > tr.confidence) take();
          return apart;
        }
        const std::uint32_t before = (tr.head + kHistory - 2) % kHistory;
        const float from_before = behaviours::portable::hypot(o.x - tr.x[before], o.y - tr.y[before]);
        if (from_before >= behaviours::portable::hypot(tr.x[last] - tr.x[before], tr.y[last] - tr.y[before])) return apart;
        // After a jump, this view goes on from the sample before only if it could have moved there.
        if (after_jump && !moves_on(tr.t[before], t, from_before, max_speed)) return apart;
        take();
        if (after_jump) {  // the jump was the other view's: the track goes on
          tr.count = std::min<std::uint32_t>(tr.count_before_jump + 1, kHistory);
          tr.count_before_jump = 0;
        }
        fit(tr);
        return apart;
      }
      // Another camera's view of the same instant (cameras that are not synchronised capture a
      // little apart; as separate samples, a few mm between their views over microseconds would
      // be a velocity of km/s): the sample is the mean of the views. A camera's first view of this
      // sample against the others' mean says how far its calibration is off theirs.
      if (cfg_.align_cameras && camera_bit != 0 && tr.cams[last] != 0 && (tr.cams[last] & camera_bit) == 0) {
        learn_offset(camera, tr.cams[last], o.x - tr.x[last], o.y - tr.y[last]);
      }
      tr.cams[last] |= camera_bit;
      const float n = static_cast<float>(tr.views);
      tr.x[last] = (tr.x[last] * n + o.x) / (n + 1);
      tr.y[last] = (tr.y[last] * n + o.y) / (n + 1);
      if (tr.views < 255) ++tr.views;
      tr.confidence = std::max(tr.confidence, o.confidence);
      if (o.has_theta != 0) {
        // The orientations' mean on the circle (3.1 and -3.1 rad are 0.08 apart, not 6.2).
        const float m = static_cast<float>(tr.theta_views);
        tr.th[last] = tr.theta_views == 0 ? o.theta
                                          : behaviours::wrap_angle(tr.th[last] +
                                                                   behaviours::wrap_angle(o.theta - tr.th[last]) / (m + 1));
        tr.theta = tr.th[last];
        if (tr.theta_views < 255) ++tr.theta_views;
      }
      fit(tr);  // the merged sample moves the line
      return 0;
    }
  }
  tr.count_before_jump = 0;
  if (tr.count > 0) {
    const std::uint32_t last = (tr.head + kHistory - 1) % kHistory;
    // A jump faster than anything can move is a new object (a ball put back by hand): start over.
    if (!moves_on(tr.t[last], t, behaviours::portable::hypot(o.x - tr.x[last], o.y - tr.y[last]), max_speed)) {
      tr.count_before_jump = tr.count;
      tr.count = 0;
    } else if (cfg_.align_cameras && camera_bit != 0 && std::has_single_bit(tr.cams[last]) &&
               (tr.cams[last] & camera_bit) == 0 && t - tr.t[last] <= kAlignWithinNs) {
      // Cameras that are not synchronised see an object in turn, not at one instant: this view
      // against where the newest sample's camera, by its own last two samples, says the object
      // is now says the same as a view of one instant. (Not the fitted line: through samples of
      // cameras that disagree, a few ms apart, its slope is their disagreement.) A view off by
      // more than calibrations are (a kick between the samples) is not taken.
      const std::uint32_t other = tr.cams[last];
      for (std::uint32_t k = 2; k <= std::min<std::uint32_t>(tr.count, 12); ++k) {
        const std::uint32_t before = (tr.head + kHistory - k) % kHistory;
        if (tr.cams[before] != other) continue;
        const std::int64_t base = tr.t[last] - tr.t[before];
        if (base < kAlignWithinNs / 4 || base > 5 * kAlignWithinNs) break;
        const float ahead = static_cast<float>(static_cast<double>(t - tr.t[last]) / static_cast<double>(base));
        const float rx = o.x - (tr.x[last] + (tr.x[last] - tr.x[before]) * ahead);
        const float ry = o.y - (tr.y[last] + (tr.y[last] - tr.y[before]) * ahead);
        if (behaviours::portable::hypot(rx, ry) < kOneObjectMm) learn_offset(camera, other, rx, ry);
        break;
      }
    }
  }
  tr.id = o.id;
  if (o.has_theta != 0) tr.theta = o.theta;
  tr.t[tr.head] = t;
  tr.x[tr.head] = o.x;
  tr.y[tr.head] = o.y;
  tr.th[tr.head] = tr.theta;  // a view without an orientation: the last one's (no turn)
  tr.cams[tr.head] = camera_bit;
  tr.head = (tr.head + 1) % kHistory;
  tr.views = 1;
  tr.theta_views = o.has_theta != 0 ? 1 : 0;
  tr.confidence = o.confidence;
  if (tr.count < kHistory) ++tr.count;
  tr.last_seen_ns = t;
  fit(tr);
  return 0;
}

// The offset goes a share of the way to what this view says: at first the mean of what the views
// have said, as if ten had said 0 before them (so that one odd view, two robots of one pattern
// side by side, moves it little), later 2 % a view, so that it follows a camera that is knocked
// (in a few seconds of views in the overlaps) and averages noise of a few mm away. The mean of
// the cameras' offsets is then taken off them all.
void PerceptualFilter::learn_offset(std::uint32_t camera, std::uint32_t others, float dx, float dy) noexcept {
  CameraOffset& c = offsets_[camera];
  const float gain = std::max(1.0F / static_cast<float>(learnt_[camera] + 11), 0.02F);
  c.x = std::clamp(c.x + gain * dx, -kOneObjectMm, kOneObjectMm);
  c.y = std::clamp(c.y + gain * dy, -kOneObjectMm, kOneObjectMm);
  ++learnt_[camera];
  ++c.pairs;
  for (std::uint32_t m = others; m != 0; m &= m - 1) ++offsets_[static_cast<unsigned>(std::countr_zero(m))].pairs;
  float mx = 0;
  float my = 0;
  for (std::uint32_t m = cameras_seen_; m != 0; m &= m - 1) {
    const CameraOffset& k = offsets_[static_cast<unsigned>(std::countr_zero(m))];
    mx += k.x;
    my += k.y;
  }
  const int n = std::popcount(cameras_seen_);
  if (n < 2) return;
  mx /= static_cast<float>(n);
  my /= static_cast<float>(n);
  for (std::uint32_t m = cameras_seen_; m != 0; m &= m - 1) {
    CameraOffset& k = offsets_[static_cast<unsigned>(std::countr_zero(m))];
    k.x -= mx;
    k.y -= my;
  }
}

void PerceptualFilter::doubled(DoubledViews::Object object, std::uint32_t id, float apart_mm) noexcept {
  ++doubled_.count;
  const std::uint64_t bit = DoubledViews::bit(object, id);
  if ((doubled_.seen & bit) != 0) return;
  doubled_.apart_mm[DoubledViews::index(object, id)] = apart_mm;
  doubled_.seen |= bit;
}

std::string describe_doubled(DoubledViews::Object object, std::uint32_t id, float apart_mm) {
  char apart[40] = "";
  if (apart_mm > 0) std::snprintf(apart, sizeof apart, " (%.2f m apart)", static_cast<double>(apart_mm) / 1000.0);
  const std::string twice = std::string(" seen in two places at once") + apart + ": ";
  const std::string n = std::to_string(id);
  switch (object) {
    case DoubledViews::blue:
    case DoubledViews::yellow:
      return std::string(object == DoubledViews::blue ? "blue" : "yellow") + " robot " + n + twice +
             "do two robots wear its pattern? The view nearer where it was is taken (at first sight, the more "
             "confident)";
    case DoubledViews::obstacle:
      return "obstacle " + n + twice + "the view nearer where it was is taken (at first sight, the more confident)";
    case DoubledViews::ball: break;
  }
  return "the ball" + twice + "something on or near the field looks like a ball to a camera; the view nearer where "
         "it was is taken (at first sight, the more confident)";
}

std::vector<std::string> doubled_news(std::uint64_t seen, const float* apart_mm, std::uint64_t& said) {
  std::vector<std::string> out;
  const std::uint64_t fresh = seen & ~said;
  if (fresh == 0) return out;
  for (unsigned b = 0; b < DoubledViews::kObjects; ++b) {
    if (((fresh >> b) & 1U) == 0) continue;
    const auto object = b == 0 ? DoubledViews::ball : static_cast<DoubledViews::Object>(1U + (b - 1U) / 16U);
    out.push_back(describe_doubled(object, b == 0 ? 0U : (b - 1U) % 16U, apart_mm[b]));
  }
  said |= fresh;
  return out;
}

std::string describe_camera_offsets(const CameraOffsets& offsets) {
  std::string out;
  for (std::uint32_t k = 0; k < offsets.size(); ++k) {
    if (offsets[k].pairs == 0) continue;
    char one[96];
    std::snprintf(one, sizeof one, "camera %u %+.0f/%+.0f mm from %llu views", k, static_cast<double>(offsets[k].x),
                  static_cast<double>(offsets[k].y), static_cast<unsigned long long>(offsets[k].pairs));
    out += (out.empty() ? "" : ", ") + std::string(one);
  }
  if (out.empty()) return {};
  return out + " (x/y, learnt from what two cameras see at once; taken off their views)";
}

FarCameras far_cameras(const CameraOffsets& offsets) noexcept {
  FarCameras out;
  for (std::uint32_t k = 0; k < offsets.size(); ++k) {
    const float off = behaviours::portable::hypot(offsets[k].x, offsets[k].y);
    if (offsets[k].pairs < kSettledPairs || !(off > kFarCameraOffsetMm)) continue;
    out.mask |= 1U << k;
    out.worst_mm = std::max(out.worst_mm, off);
  }
  return out;
}

std::vector<std::string> camera_offset_news(const CameraOffsets& offsets, std::uint32_t& said, std::uint32_t cameras) {
  std::vector<std::string> out;
  const std::uint32_t fresh = far_cameras(offsets).mask & ~said;
  if (fresh != 0 && far_pair(fresh, cameras)) {
    const auto a = static_cast<unsigned>(std::countr_zero(fresh));
    const auto b = static_cast<unsigned>(31 - std::countl_zero(fresh));
    const float dx = offsets[b].x - offsets[a].x;
    const float dy = offsets[b].y - offsets[a].y;
    said |= fresh;
    char line[512];
    std::snprintf(line, sizeof line,
                  "cameras %u and %u disagree by %.0f mm where they overlap (camera %u sees an object x %+.0f, "
                  "y %+.0f mm from where camera %u sees it, from %llu views seen by both at once): calibrate one of "
                  "them again; with two cameras it cannot be told which is off, so meanwhile half the difference is "
                  "taken off each one's views (a shift only: a camera turned against the other stays off away from "
                  "where they overlap)",
                  a, b, static_cast<double>(behaviours::portable::hypot(dx, dy)), b, static_cast<double>(dx),
                  static_cast<double>(dy), a, static_cast<unsigned long long>(std::min(offsets[a].pairs, offsets[b].pairs)));
    out.emplace_back(line);
    return out;
  }
  for (std::uint32_t k = 0; k < offsets.size(); ++k) {
    const auto& o = offsets[k];
    const float off = behaviours::portable::hypot(o.x, o.y);
    if ((fresh >> k & 1U) == 0) continue;
    said |= 1U << k;
    char line[320];
    std::snprintf(line, sizeof line,
                  "camera %u's calibration is %.0f mm off the cameras' mean (x %+.0f, y %+.0f mm, from %llu views "
                  "seen by two cameras at once): calibrate it again; meanwhile the offset is taken off its views "
                  "(a shift only: a camera turned against the others stays off away from where they overlap)",
                  k, static_cast<double>(off), static_cast<double>(o.x), static_cast<double>(o.y),
                  static_cast<unsigned long long>(o.pairs));
    out.emplace_back(line);
  }
  return out;
}

// Velocity and turn rate: slopes of the least-squares lines through the last samples (x, y and
// the orientation against time). The orientation is unwrapped from the newest sample back, a
// step at a time, so a robot turning through pi is not seen to spin the other way (and the
// numbers stay small however long it has turned); a step of more than pi between two samples is
// taken the short way. The turn rate of one sample to the next would be the orientation's noise
// times the frame rate: 0.01 rad at 30 Hz is 0.4 rad/s, which the motion's latency look-ahead
// then turns into a heading error several times the noise.
//
// The window is `velocity_window` frames of a camera, not samples: walking back from the newest
// sample, it ends with the sample that makes some camera's count of samples `velocity_window`. One
// camera, or cameras that capture together (whose views of one instant are one sample), give
// `velocity_window` samples. Cameras that capture in turn give a sample each: four seeing an
// object, 4 ms apart, would make 6 samples span 20..50 ms instead of 83 ms at 60 Hz, and the
// velocity's error from the positions' noise 3.5x as large; with the window per camera the fit takes
// all of their samples of those 83 ms.
std::uint32_t PerceptualFilter::window(const Track& tr) const noexcept {
  const std::uint32_t limit = std::min<std::uint32_t>(tr.count, kHistory);
  const std::uint32_t frames = std::min<std::uint32_t>(cfg_.velocity_window, kHistory);
  const std::uint32_t newest = (tr.head + kHistory - 1) % kHistory;
  // Mostly the same cameras see the object sample after sample: then it is `frames` samples.
  std::uint32_t same = 0;
  while (same < limit && tr.cams[(newest + kHistory - same) % kHistory] == tr.cams[newest]) {
    if (++same == frames) return frames;
  }
  if (same == limit) return limit;
  // Samples per camera id < 32, and one count for the views of cameras without a bit.
  std::array<std::uint8_t, kAlignedCameras + 1> samples{};
  for (std::uint32_t k = 0; k < limit; ++k) {
    std::uint32_t cams = tr.cams[(newest + kHistory - k) % kHistory];
    bool full = false;
    if (cams == 0) full = ++samples[kAlignedCameras] >= frames;
    for (; cams != 0; cams &= cams - 1) full = ++samples[static_cast<std::size_t>(std::countr_zero(cams))] >= frames || full;
    if (full) return k + 1;
  }
  return limit;
}

void PerceptualFilter::fit(Track& tr) const noexcept {
  const std::uint32_t n = window(tr);
  if (n < 2) {
    tr.vx = tr.vy = tr.omega = 0;
    return;
  }
  const std::uint32_t newest = (tr.head + kHistory - 1) % kHistory;
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atx = Eigen::Vector2d::Zero();
  Eigen::Vector2d aty = Eigen::Vector2d::Zero();
  Eigen::Vector2d atth = Eigen::Vector2d::Zero();
  double turned = 0;  // the orientation of sample i less the newest's, unwrapped
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t i = (newest + kHistory - k) % kHistory;
    if (k > 0) {
      const std::uint32_t later = (i + 1) % kHistory;
      turned += static_cast<double>(behaviours::wrap_angle(tr.th[i] - tr.th[later]));
    }
    const double dt = static_cast<double>(tr.t[i] - tr.t[newest]) * 1e-9;
    const Eigen::Vector2d row(1.0, dt);
    ata += row * row.transpose();
    atx += row * tr.x[i];
    aty += row * tr.y[i];
    atth += row * turned;
  }
  if (std::fabs(ata.determinant()) < 1e-12) {
    tr.vx = tr.vy = tr.omega = 0;
    return;
  }
  const Eigen::Matrix2d inv = ata.inverse();
  tr.vx = static_cast<float>((inv * atx)(1));
  tr.vy = static_cast<float>((inv * aty)(1));
  tr.omega = static_cast<float>((inv * atth)(1));
}

void PerceptualFilter::add(const RawDetection& d) noexcept {
  ++frames_;
  if (d.capture_ns > latest_capture_ns_) latest_capture_ns_ = d.capture_ns;
  // This camera's views, its learnt offset taken off.
  const bool aligned = cfg_.align_cameras && d.camera < kAlignedCameras;
  if (d.camera < kAlignedCameras) cameras_seen_ |= 1U << d.camera;
  const float ox = aligned ? offsets_[d.camera].x : 0.0F;
  const float oy = aligned ? offsets_[d.camera].y : 0.0F;
  const auto view = [&](RawObject o) {
    o.x -= ox;
    o.y -= oy;
    return o;
  };
  // Robots by team and id, obstacles by id.
  const auto objects = [&](const auto& list, std::uint8_t count, auto& tracks, DoubledViews::Object kind) {
    for (std::uint8_t i = 0; i < count && i < list.size(); ++i) {
      const RawObject o = view(list[i]);
      if (o.id >= tracks.size()) continue;
      if (const float apart = observe(tracks[o.id], o, d.camera, d.capture_ns, cfg_.max_robot_speed); apart > 0) {
        doubled(kind, o.id, apart);
      }
    }
  };
  objects(d.blue, d.blue_count, blue_, DoubledViews::blue);
  objects(d.yellow, d.yellow_count, yellow_, DoubledViews::yellow);
  objects(d.obstacles, d.obstacle_count, obstacles_, DoubledViews::obstacle);
  // The ball: the detection nearest the tracked one (or the most confident when there is none:
  // none seen yet, or the ball lost, its hold past, so that where it was no longer counts).
  if (d.ball_count > 0) {
    RawObject best{};
    float best_score = 0;
    const std::int64_t hold_ns = static_cast<std::int64_t>(std::max(cfg_.lost_timeout_us, cfg_.ball_hold_us)) * 1000;
    const bool tracked = ball_.count > 0 && d.capture_ns - ball_.last_seen_ns <= hold_ns;
    const std::uint32_t last = (ball_.head + kHistory - 1) % kHistory;
    for (std::size_t i = 0; i < d.ball_count && i < d.balls.size(); ++i) {
      const RawObject b = view(d.balls[i]);
      const float score = tracked ? -behaviours::portable::hypot(b.x - ball_.x[last], b.y - ball_.y[last]) : b.confidence;
      if (i == 0 || score > best_score) {
        best = b;
        best_score = score;
      }
    }
    if (const float apart = observe(ball_, best, d.camera, d.capture_ns, cfg_.max_ball_speed); apart > 0) {
      doubled(DoubledViews::ball, 0, apart);
    }
  }
}

void PerceptualFilter::fill(shm::ObjectState& out, const Track& tr, std::int64_t now, std::uint32_t lost_us) const noexcept {
  out = {};
  if (tr.count == 0) return;
  const std::int64_t age = now - tr.last_seen_ns;
  if (age > static_cast<std::int64_t>(lost_us) * 1000) return;
  const std::uint32_t last = (tr.head + kHistory - 1) % kHistory;
  out.found = 1;
  out.id = tr.id;
  out.x = tr.x[last];
  out.y = tr.y[last];
  out.theta = tr.theta;
  out.vx = tr.vx;
  out.vy = tr.vy;
  out.omega = tr.omega;
}

shm::WorldFrame PerceptualFilter::frame(std::int64_t now_ns) const noexcept {
  shm::WorldFrame f;
  f.frame_number = frames_;
  f.capture_time_ns = latest_capture_ns_;
  for (std::size_t i = 0; i < blue_.size(); ++i) fill(f.blue[i], blue_[i], now_ns, cfg_.lost_timeout_us);
  for (std::size_t i = 0; i < yellow_.size(); ++i) fill(f.yellow[i], yellow_[i], now_ns, cfg_.lost_timeout_us);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) fill(f.obstacles[i], obstacles_[i], now_ns, cfg_.lost_timeout_us);
  // The ball is held (found, zero velocity, marked occluded) for the hold time after it vanishes.
  fill(f.ball, ball_, now_ns, std::max(cfg_.lost_timeout_us, cfg_.ball_hold_us));
  if (f.ball.found != 0 && now_ns - ball_.last_seen_ns > static_cast<std::int64_t>(cfg_.lost_timeout_us) * 1000 / 4) {
    f.ball.occluded = 1;
    f.ball.vx = f.ball.vy = 0;
  }
  return f;
}

}  // namespace archangel::drivers
