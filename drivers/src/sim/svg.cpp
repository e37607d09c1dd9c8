#include "archangel/drivers/sim/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "archangel/drivers/recording.hpp"
#include "archangel/drivers/sim/simulator.hpp"

namespace archangel::drivers::sim {

namespace {

constexpr double kSampleSeconds = 0.1;

// Ten colours told apart easily (and by most colour-blind readers), for behaviours in order.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr std::size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];

// The Qt colours of <pen> in SVG.
const char* svg_colour(behaviours::Colour c) {
  using behaviours::Colour;
  switch (c) {
    case Colour::white: return "#ffffff";
    case Colour::black: return "#000000";
    case Colour::red: return "#ff0000";
    case Colour::dark_red: return "#800000";
    case Colour::green: return "#00ff00";
    case Colour::dark_green: return "#008000";
    case Colour::blue: return "#0000ff";
    case Colour::dark_blue: return "#000080";
    case Colour::cyan: return "#00ffff";
    case Colour::dark_cyan: return "#008080";
    case Colour::magenta: return "#ff00ff";
    case Colour::dark_magenta: return "#800080";
    case Colour::yellow: return "#ffff00";
    case Colour::dark_yellow: return "#808000";
    case Colour::gray: return "#a0a0a4";
    case Colour::dark_gray: return "#808080";
    case Colour::light_gray: return "#c0c0c0";
  }
  return "#000000";
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Appends `p` unless it is where the line already is (a robot or ball standing still).
template <typename Point>
void extend(std::vector<Point>& line, Point p) {
  if (!line.empty() && std::fabs(line.back().x - p.x) < 1.0F && std::fabs(line.back().y - p.y) < 1.0F) return;
  line.push_back(p);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}
std::string num(float v) { return num(static_cast<double>(v)); }

}  // namespace

SvgPlot::SvgPlot(const config::SystemConfig& cfg, const behaviours::Table& table) : cfg_(cfg), table_(table) {}

void SvgPlot::fixed(const std::vector<Obstacle>& obstacles) { obstacles_ = obstacles; }

void SvgPlot::cycle(double t, const rt::Controller& controller, const Simulator& sim) {
  if (!fixed_taken_) {
    std::vector<Obstacle> fixed_parts;
    for (const auto& o : sim.obstacles()) fixed_parts.push_back({o.p.x, o.p.y, o.radius, o.solid});
    for (const auto& r : sim.robots()) {
      if (r.is_static) fixed_parts.push_back({r.body.p.x, r.body.p.y, r.body.radius, true});
    }
    fixed(fixed_parts);
  }
  scratch_.clear();
  for (std::size_t i = 0; i < controller.robot_count() && i < sim.robots().size(); ++i) {
    const auto& body = sim.robots()[i].body;
    scratch_.push_back({true, body.p.x, body.p.y, body.theta, controller.robot(i).stopped != 0,
                        &controller.robot(i).decision});
  }
  moment(t, scratch_, true, sim.ball().p.x, sim.ball().p.y);
}

void SvgPlot::moment(double t, const std::vector<RobotAt>& robots, bool ball_seen, float ball_x, float ball_y) {
  fixed_taken_ = true;
  if (robots_.empty()) {  // named as the configuration names them, in its order
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const bool named = i < cfg_.robots.size();
      robots_.push_back({named ? cfg_.robots[i].name : "robot " + std::to_string(i),
                         named ? cfg_.robots[i].team : shm::Team::blue, {}, {}, 0});
    }
  }
  const bool sample = t >= next_sample_;
  if (sample) {
    next_sample_ = t + kSampleSeconds;
    if (ball_seen) {
      const Point ball{ball_x, ball_y};
      // Faster than any kick sends it (10 m/s): the ball was put elsewhere (or lost from sight for
      // a while); the path breaks there.
      const bool jumped = !ball_.empty() && std::hypot(ball.x - ball_.back().back().x, ball.y - ball_.back().back().y) >
                                                10000.0F * static_cast<float>(kSampleSeconds);
      if (ball_.empty() || jumped) ball_.emplace_back();
      extend(ball_.back(), ball);
    }
  }
  for (std::size_t i = 0; i < robots_.size() && i < robots.size(); ++i) {
    const RobotAt& at = robots[i];
    if (at.decision == nullptr) continue;
    const auto& d = *at.decision;
    std::string leaf = "(safe stop: no fresh frame)";
    if (!at.stopped && d.path_length == 0) leaf = "(nothing runs)";
    if (!at.stopped && d.path_length != 0) {
      const std::size_t k = std::min<std::size_t>(d.path_length, d.path.size()) - 1U;
      leaf = std::string(table_.behaviour_name(d.path[k]));
      if (d.state[k] != behaviours::kNoIndex) leaf += " / " + std::string(table_.state_name(d.state[k]));
    }
    const auto seen = std::find(behaviours_.begin(), behaviours_.end(), leaf);
    const std::size_t b = static_cast<std::size_t>(seen - behaviours_.begin());
    if (seen == behaviours_.end()) behaviours_.push_back(leaf);
    Path& path = robots_[i];
    if (at.seen) {
      const Point here{at.x, at.y};
      if (path.segments.empty() || path.segments.back().behaviour != b) {
        // A new stretch starts where the last one ended, so the path has no gaps.
        Segment seg{b, {}};
        if (!path.segments.empty()) seg.points.push_back(path.segments.back().points.back());
        seg.points.push_back(here);
        path.segments.push_back(std::move(seg));
      } else if (sample) {
        extend(path.segments.back().points, here);
      }
      path.end = here;
      path.end_theta = at.theta;
    }
    for (std::uint8_t k = 0; k < d.draw_count && k < d.draw.size(); ++k) {
      const auto& p = d.draw[k];
      const auto same = [&](const behaviours::DrawPrimitive& q) {
        return q.kind == p.kind && q.colour == p.colour && q.a == p.a && q.b == p.b && q.c == p.c && q.d == p.d;
      };
      if (drawn_.size() < kMaxDrawn && std::none_of(drawn_.begin(), drawn_.end(), same)) drawn_.push_back(p);
    }
  }
}

void SvgPlot::fixed_from(const shm::WorldFrame& f) {
  if (fixed_from_frame_) return;
  std::vector<Obstacle> seen;
  for (const auto& o : f.obstacles) {
    if (o.found != 0) seen.push_back({o.x, o.y, cfg_.field.obstacle_radius, true});
  }
  fixed(seen);
  fixed_from_frame_ = true;
}

SvgPlot::RobotAt SvgPlot::seen_in(const shm::WorldFrame* f, const config::RobotConfig* robot, bool stopped,
                                  const behaviours::Decision* decision) {
  RobotAt at;
  at.stopped = stopped;
  at.decision = decision;
  if (f == nullptr || robot == nullptr || robot->id >= capacity::kRobotsPerTeam) return at;
  const shm::ObjectState& o = f->team(robot->team)[robot->id];
  at.seen = o.found != 0;
  at.x = o.x;
  at.y = o.y;
  at.theta = o.theta;
  return at;
}

void SvgPlot::recording(RecordingReader& reader) {
  const std::vector<std::string>& names = reader.robots();
  std::vector<const config::RobotConfig*> configured;  // the recording's robots, by name
  for (const auto& name : names) {
    const auto it = std::find_if(cfg_.robots.begin(), cfg_.robots.end(), [&](const auto& r) { return r.name == name; });
    configured.push_back(it == cfg_.robots.end() ? nullptr : &*it);
  }
  robots_.clear();
  for (std::size_t i = 0; i < names.size(); ++i) {
    robots_.push_back({names[i], configured[i] != nullptr ? configured[i]->team : shm::Team::blue, {}, {}, 0});
  }
  std::vector<rt::RobotReport> reports;
  std::vector<RobotAt> robots;
  std::int64_t start = 0;
  while (reader.next()) {
    if (reader.records() == 1) start = reader.header().wake_ns;
    const shm::WorldFrame* f = reader.frame();
    if (f != nullptr) fixed_from(*f);
    reader.robots(reports);
    robots.clear();
    for (std::size_t i = 0; i < reports.size(); ++i) {
      robots.push_back(seen_in(f, i < configured.size() ? configured[i] : nullptr, reports[i].stopped != 0,
                               &reports[i].decision));
    }
    moment(static_cast<double>(reader.header().wake_ns - start) * 1e-9, robots, f != nullptr && f->ball.found != 0,
           f != nullptr ? f->ball.x : 0, f != nullptr ? f->ball.y : 0);
  }
}

void SvgPlot::replayed(double t, const rt::Controller& controller, const shm::WorldFrame* frame) {
  if (frame != nullptr) fixed_from(*frame);
  scratch_.clear();
  for (std::size_t i = 0; i < controller.robot_count(); ++i) {
    const rt::RobotClient& r = controller.robot(i);
    scratch_.push_back(seen_in(frame, i < cfg_.robots.size() ? &cfg_.robots[i] : nullptr, r.stopped != 0, &r.decision));
  }
  moment(t, scratch_, frame != nullptr && frame->ball.found != 0, frame != nullptr ? frame->ball.x : 0,
         frame != nullptr ? frame->ball.y : 0);
}

std::string SvgPlot::finish(const std::string& title) const {
  const auto& f = cfg_.field;
  const double margin = 250;
  const double legend_h = 70.0 + 45.0 * static_cast<double>(behaviours_.size() + robots_.size());
  const double w = static_cast<double>(f.length) + 2 * margin;
  const double h = static_cast<double>(f.width) + 2 * margin + legend_h;
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" viewBox=\"" + num(-margin) + " " + num(-margin) + " " +
       num(w) + " " + num(h) + "\" width=\"" + num(w / 3) + "\" height=\"" + num(h / 3) + "\">\n";
  std::vector<std::string> lines;  // the title's lines: the first large, the rest smaller below it
  for (std::size_t at = 0; at <= title.size();) {
    const std::size_t end = std::min(title.find('\n', at), title.size());
    lines.push_back(title.substr(at, end - at));
    at = end + 1;
  }
  std::string joined;
  for (const auto& l : lines) joined += (joined.empty() ? "" : "; ") + l;
  s += "<title>" + escaped(joined) + "</title>\n";
  s += "<rect x=\"" + num(-margin) + "\" y=\"" + num(-margin) + "\" width=\"" + num(w) + "\" height=\"" + num(h) +
       "\" fill=\"#ffffff\"/>\n";
  for (std::size_t k = 0; k < lines.size() && k < 3; ++k) {
    s += "<text x=\"0\" y=\"" + num(-margin + 80 + 55 * static_cast<double>(k)) +
         "\" font-family=\"sans-serif\" font-size=\"" + (k == 0 ? "56" : "40") + "\">" + escaped(lines[k]) + "</text>\n";
  }
  // The field in the behaviour frame (origin at a corner, y up): flipped onto the page.
  s += "<g transform=\"matrix(1 0 0 -1 0 " + num(f.width) + ")\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + num(f.length) + "\" height=\"" + num(f.width) +
       "\" fill=\"#eef5ea\" stroke=\"#333333\" stroke-width=\"12\"/>\n";
  s += "<line x1=\"" + num(f.length / 2) + "\" y1=\"0\" x2=\"" + num(f.length / 2) + "\" y2=\"" + num(f.width) +
       "\" stroke=\"#bbbbbb\" stroke-width=\"6\"/>\n";
  for (const double x : {-static_cast<double>(f.goal_depth), static_cast<double>(f.length)}) {
    s += "<rect x=\"" + num(x) + "\" y=\"" + num(f.goal_low()) + "\" width=\"" + num(f.goal_depth) + "\" height=\"" +
         num(f.goal_width) + "\" fill=\"" + (x > 0 ? "#ffe9a8" : "#cfe3ff") + "\" stroke=\"#333333\" stroke-width=\"8\"/>\n";
  }
  if (cfg_.challenge) {
    const auto& ch = *cfg_.challenge;
    for (const auto& r : ch.islands) {
      s += "<rect x=\"" + num(r.x) + "\" y=\"" + num(r.y) + "\" width=\"" + num(r.width) + "\" height=\"" +
           num(r.height) + "\" fill=\"#d9d9d9\" stroke=\"#999999\" stroke-width=\"6\"/>\n";
    }
    for (const auto& r : ch.zones) {
      s += "<rect x=\"" + num(r.x) + "\" y=\"" + num(r.y) + "\" width=\"" + num(r.width) + "\" height=\"" +
           num(r.height) + "\" fill=\"#dcecff\" stroke=\"#6f9fd8\" stroke-width=\"6\"/>\n";
    }
    for (const auto& c : ch.checkpoints) {
      s += "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"" + num(ch.checkpoint_radius) +
           "\" fill=\"none\" stroke=\"#999999\" stroke-width=\"6\" stroke-dasharray=\"20 15\"/>\n";
    }
  }
  for (const auto& o : obstacles_) {
    s += "<circle cx=\"" + num(o.x) + "\" cy=\"" + num(o.y) + "\" r=\"" + num(o.radius) + "\" fill=\"" +
         (o.solid ? "#555555" : "#f2c744") + "\" fill-opacity=\"" + (o.solid ? "0.8" : "0.6") + "\"/>\n";
  }
  for (const auto& stretch : ball_) {
    s += "<polyline fill=\"none\" stroke=\"#000000\" stroke-width=\"4\" stroke-opacity=\"0.45\" points=\"";
    for (const auto& p : stretch) s += num(p.x) + "," + num(p.y) + " ";
    s += "\"/>\n";
  }
  for (const auto& r : robots_) {
    for (const auto& seg : r.segments) {
      s += "<polyline fill=\"none\" stroke=\"" + std::string(kPalette[seg.behaviour % kPaletteSize]) +
           "\" stroke-width=\"14\" stroke-linejoin=\"round\" points=\"";
      for (const auto& p : seg.points) s += num(p.x) + "," + num(p.y) + " ";
      s += "\"/>\n";
    }
    if (r.segments.empty()) continue;  // never seen
    const Point start = r.segments.front().points.front();
    s += "<circle cx=\"" + num(start.x) + "\" cy=\"" + num(start.y) + "\" r=\"" + num(f.robot_radius) +
         "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"8\" stroke-dasharray=\"15 10\"/>\n";
    const char* team = r.team == shm::Team::blue ? "#2f6fd6" : "#e8c21a";
    s += "<circle cx=\"" + num(r.end.x) + "\" cy=\"" + num(r.end.y) + "\" r=\"" + num(f.robot_radius) + "\" fill=\"" +
         team + "\" stroke=\"#222222\" stroke-width=\"8\"/>\n";
    s += "<line x1=\"" + num(r.end.x) + "\" y1=\"" + num(r.end.y) + "\" x2=\"" +
         num(r.end.x + f.robot_radius * std::cos(r.end_theta)) + "\" y2=\"" +
         num(r.end.y + f.robot_radius * std::sin(r.end_theta)) + "\" stroke=\"#222222\" stroke-width=\"12\"/>\n";
  }
  for (const auto& p : drawn_) {
    const std::string pen = std::string("\" fill=\"none\" stroke=\"") + svg_colour(p.colour) +
                            "\" stroke-width=\"6\" stroke-dasharray=\"12 8\"/>\n";
    if (p.kind == behaviours::DrawKind::line) {
      s += "<line x1=\"" + num(p.a) + "\" y1=\"" + num(p.b) + "\" x2=\"" + num(p.c) + "\" y2=\"" + num(p.d) + pen;
    } else if (p.kind == behaviours::DrawKind::rect) {
      s += "<rect x=\"" + num(p.a) + "\" y=\"" + num(p.b) + "\" width=\"" + num(p.c) + "\" height=\"" + num(p.d) + pen;
    }
  }
  s += "</g>\n";
  // The legend, below the field.
  double y = static_cast<double>(f.width) + margin / 2 + 40;
  const auto entry = [&](const std::string& swatch, const std::string& text) {
    s += swatch;
    s += "<text x=\"120\" y=\"" + num(y + 12) + "\" font-family=\"sans-serif\" font-size=\"40\">" + escaped(text) +
         "</text>\n";
    y += 45;
  };
  for (std::size_t b = 0; b < behaviours_.size(); ++b) {
    entry("<line x1=\"0\" y1=\"" + num(y) + "\" x2=\"100\" y2=\"" + num(y) + "\" stroke=\"" +
              kPalette[b % kPaletteSize] + "\" stroke-width=\"14\"/>\n",
          behaviours_[b]);
  }
  for (const auto& r : robots_) {
    entry("<circle cx=\"50\" cy=\"" + num(y) + "\" r=\"18\" fill=\"" +
              (r.team == shm::Team::blue ? "#2f6fd6" : "#e8c21a") + "\"/>\n",
          r.name + " (" + (r.team == shm::Team::blue ? "blue" : "yellow") +
              "): dashed circle where it started, filled where it ended; the ball's path thin grey");
  }
  s += "</svg>\n";
  return s;
}

}  // namespace archangel::drivers::sim
