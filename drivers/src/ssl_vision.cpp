#include "archangel/drivers/ssl_vision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ssl_vision_wrapper.pb.h"

namespace archangel::drivers {

struct SslDecoder::Impl {
  ssl::SSL_WrapperPacket packet;  // reused: parsing into it keeps its buffers
};

SslDecoder::SslDecoder(const VisionTransform& t) : impl_(std::make_unique<Impl>()), t_(t) {}
SslDecoder::~SslDecoder() = default;

float SslDecoder::scale() const noexcept {
  if (t_.scale > 0) return t_.scale;
  if (geometry_.valid && geometry_.field_length > 0) return t_.length / static_cast<float>(geometry_.field_length);
  return 1;
}

namespace {

// Into the behaviour frame. False when the result is no place on any field: a coordinate or an
// orientation that is not finite, or beyond shm::kMaxMagnitude once scaled (finite numbers in the
// packet can overflow with the scale a hostile geometry packet sets).
bool transform(const VisionTransform& t, float scale, float x, float y, float theta, bool has_theta, float confidence,
               std::uint32_t id, RawObject& o) {
  o = RawObject{};
  const float sx = t.flip ? -x : x;
  const float sy = t.flip ? -y : y;
  o.x = sx * scale + t.length / 2;
  o.y = sy * scale + t.width / 2;
  float th = theta + (t.flip ? std::numbers::pi_v<float> : 0.0F);
  th = std::remainder(th, 2 * std::numbers::pi_v<float>);
  o.theta = th;
  o.has_theta = has_theta ? 1 : 0;
  o.confidence = confidence;
  o.id = id;
  return shm::plausible(o.x) && shm::plausible(o.y) && shm::plausible(o.theta);
}

template <typename Robots, std::size_t N>
std::uint8_t robots(const Robots& in, std::array<RawObject, N>& out, const VisionTransform& t, float scale,
                    std::uint64_t& dropped) {
  std::uint8_t n = 0;
  for (const auto& r : in) {
    if (!r.has_robot_id() || r.robot_id() >= N || n >= N ||
        !transform(t, scale, r.x(), r.y(), r.has_orientation() ? r.orientation() : 0.0F, r.has_orientation(),
                   r.confidence(), r.robot_id(), out[n])) {
      ++dropped;
      continue;
    }
    ++n;
  }
  return n;
}

}  // namespace

SslDecoder::Result SslDecoder::decode(const void* data, std::size_t size, std::int64_t arrival_ns, RawDetection& out) {
  ++stats_.packets;
  auto& p = impl_->packet;
  // ParsePartial + IsInitialized: the same check as ParseFromArray without protobuf logging every
  // bad packet to stderr.
  if (size > static_cast<std::size_t>(INT32_MAX) || !p.ParsePartialFromArray(data, static_cast<int>(size)) ||
      !p.IsInitialized() || (!p.has_detection() && !p.has_geometry())) {
    ++stats_.malformed;
    return Result::malformed;
  }
  if (p.has_geometry()) {
    ++stats_.geometry;
    const auto& f = p.geometry().field();
    SslGeometry g;
    g.valid = f.field_length() > 0 && f.field_width() > 0;
    g.field_length = f.field_length();
    g.field_width = f.field_width();
    g.goal_width = f.goal_width();
    g.goal_depth = f.goal_depth();
    g.boundary_width = f.boundary_width();
    g.ball_radius = f.has_ball_radius() ? f.ball_radius() : 0.0F;
    g.updates = geometry_.updates;
    if (g.valid && (g.field_length != geometry_.field_length || g.field_width != geometry_.field_width ||
                    g.goal_width != geometry_.goal_width || g.goal_depth != geometry_.goal_depth)) {
      ++g.updates;
    }
    if (g.valid) geometry_ = g;
  }
  if (!p.has_detection()) return Result::nothing;
  const auto& d = p.detection();
  if (!std::isfinite(d.t_capture()) || !std::isfinite(d.t_sent())) {
    ++stats_.malformed;
    return Result::malformed;
  }
  if (t_.scale <= 0 && !geometry_.valid) {
    ++stats_.unfitted;
    return Result::nothing;
  }
  ++stats_.detections;
  if (d.camera_id() < 32) stats_.cameras |= 1u << d.camera_id();
  const float s = scale();
  out = RawDetection{};
  // The sender's own delay from capture to send; a clock that runs backwards or a delay of more
  // than a second is not believed.
  const double delay = std::clamp(d.t_sent() - d.t_capture(), 0.0, 1.0);
  out.capture_ns = arrival_ns - static_cast<std::int64_t>(delay * 1e9);
  out.camera = d.camera_id();
  out.frame_number = d.frame_number();
  // Balls: the most confident ones first, as many as a detection holds.
  std::array<std::pair<float, int>, 64> order{};
  std::size_t nb = 0;
  for (int i = 0; i < d.balls_size() && nb < order.size(); ++i) {
    const auto& b = d.balls(i);
    if (!std::isfinite(b.x()) || !std::isfinite(b.y())) continue;
    order[nb++] = {b.confidence(), i};
  }
  if (static_cast<std::size_t>(d.balls_size()) > nb) stats_.dropped_objects += static_cast<std::size_t>(d.balls_size()) - nb;
  // Insertion sort, stable (equals keep the sender's order): std::stable_sort takes a heap buffer
  // for every packet with a ball, and a few balls need no more than this.
  for (std::size_t k = 1; k < nb; ++k) {
    const auto item = order[k];
    std::size_t j = k;
    for (; j > 0 && order[j - 1].first < item.first; --j) order[j] = order[j - 1];
    order[j] = item;
  }
  for (std::size_t k = 0; k < nb; ++k) {
    if (out.ball_count >= out.balls.size()) {
      stats_.dropped_objects += nb - k;
      break;
    }
    const auto& b = d.balls(order[k].second);
    if (transform(t_, s, b.x(), b.y(), 0, false, b.confidence(), 0, out.balls[out.ball_count])) {
      ++out.ball_count;
    } else {
      ++stats_.dropped_objects;
    }
  }
  out.blue_count = robots(d.robots_blue(), out.blue, t_, s, stats_.dropped_objects);
  out.yellow_count = robots(d.robots_yellow(), out.yellow, t_, s, stats_.dropped_objects);
  return Result::detection;
}

namespace {

std::string mm(double v) { return std::to_string(std::lround(v)); }

std::string scale_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 100 ? "%.3g" : "%.0f", v);  // 0.228, 1.5, 2740
  return buf;
}

}  // namespace

std::optional<GeometryNews> geometry_news(const SslGeometry& g, const VisionTransform& t, std::uint32_t& said) {
  if (!g.valid || g.updates == said) return std::nullopt;
  said = g.updates;
  const auto length = static_cast<double>(t.length);
  const auto width = static_cast<double>(t.width);
  const auto scale = static_cast<double>(t.scale);
  const std::string field =
      "the vision field is " + mm(g.field_length) + " x " + mm(g.field_width) + " mm (geometry packet)";
  const std::string ours = mm(length) + " x " + mm(width) + " mm";
  const double fit = length / g.field_length;
  const auto off = [](double a, double b) { return std::fabs(a - b) > 0.1 * b; };
  GeometryNews n;
  if (scale <= 0) {
    if (fit < 1e-3 || fit > 1e3) {
      n.warning = true;
      n.line = field + ": the behaviour field, " + ours + ", would take a scale of " + scale_text(fit) +
               ", outside 0.001 to 1000: is the geometry packet right? <vision scale> gives one instead of the fit";
      return n;
    }
    n.line = field + ": fitted onto the behaviour field, " + ours + ", at scale " + scale_text(fit);
    if (const double w = g.field_width * fit; off(w, width)) {
      n.line += "; its width is " + mm(w) + " mm there, the behaviour field's " + mm(width) +
                " (the fields are not the same shape)";
    }
    return n;
  }
  const double l = g.field_length * scale;
  const double w = g.field_width * scale;
  if (off(l, length) || off(w, width)) {
    n.warning = true;
    n.line = field + ": at <vision scale=\"" + scale_text(scale) + "\"> it is " + mm(l) + " x " + mm(w) +
             " mm in the behaviour frame, whose <field> is " + ours + ": scale=\"" + scale_text(fit) +
             "\" puts its length onto it, scale=\"0\" fits it from the geometry";
  } else {
    n.line = field + ": at scale " + scale_text(scale) + ", the behaviour field's " + ours;
  }
  return n;
}

std::string encode_ssl(const SslScene& scene) {
  ssl::SSL_WrapperPacket p;
  auto* d = p.mutable_detection();
  d->set_frame_number(scene.frame_number);
  d->set_t_capture(scene.t_capture);
  d->set_t_sent(scene.t_sent);
  d->set_camera_id(scene.camera_id);
  for (const auto& b : scene.balls) {
    auto* x = d->add_balls();
    x->set_confidence(b.confidence);
    x->set_x(b.x);
    x->set_y(b.y);
    x->set_pixel_x(b.x);
    x->set_pixel_y(b.y);
  }
  const auto add = [](auto* robot, const SslObject& r) {
    robot->set_confidence(r.confidence);
    robot->set_robot_id(r.id);
    robot->set_x(r.x);
    robot->set_y(r.y);
    robot->set_orientation(r.orientation);
    robot->set_pixel_x(r.x);
    robot->set_pixel_y(r.y);
  };
  for (const auto& r : scene.blue) add(d->add_robots_blue(), r);
  for (const auto& r : scene.yellow) add(d->add_robots_yellow(), r);
  if (scene.with_geometry) {
    auto* f = p.mutable_geometry()->mutable_field();
    f->set_field_length(scene.geometry.field_length);
    f->set_field_width(scene.geometry.field_width);
    f->set_goal_width(scene.geometry.goal_width);
    f->set_goal_depth(scene.geometry.goal_depth);
    f->set_boundary_width(scene.geometry.boundary_width);
    if (scene.geometry.ball_radius > 0) f->set_ball_radius(scene.geometry.ball_radius);
  }
  return p.SerializeAsString();
}

}  // namespace archangel::drivers
