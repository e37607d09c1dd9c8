#include "archangel/config/system.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "archangel/config/xml.hpp"

namespace archangel::config {

const RobotKindConfig* SystemConfig::kind(const std::string& name) const noexcept {
  for (const auto& k : kinds) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

namespace {

namespace fs = std::filesystem;
using Range = AttributeReader::Range;

constexpr Range kCoordinate{-1e6, 1e6, "a coordinate in mm"};
constexpr Range kLength{0, 1e6, "a length in mm"};
constexpr Range kPositiveLength{1, 1e6, "a length in mm"};
constexpr Range kSpeed{1, 1e5, "a speed in mm/s"};
constexpr Range kAccel{1, 1e6, "an acceleration in mm/s^2"};
constexpr Range kRate{0.01, 1e4, "a rate in rad/s"};
constexpr Range kGain{0, 1e6, "a gain"};
constexpr Range kUnit{0, 1, "a value"};
constexpr Range kAngle{-360, 360, "an angle in degrees"};
constexpr Range kTolerance{0.1, 180, "an angle in degrees"};
constexpr Range kSeconds{0.001, 86400, "a duration in seconds"};
constexpr std::uint32_t kIncludeDepth = 8;
// Files read for one configuration, counting a file included again each time: a file that
// includes the next one ten times, eight deep, would be 10^8 reads.
constexpr std::uint32_t kIncludeReads = 256;

constexpr float deg(double d) { return static_cast<float>(d * std::numbers::pi / 180.0); }

void num(AttributeReader& a, std::string_view n, float& out, const Range& r) {
  if (auto v = a.number(n, false, r)) out = static_cast<float>(*v);
}
void num(AttributeReader& a, std::string_view n, double& out, const Range& r) {
  if (auto v = a.number(n, false, r)) out = *v;
}
void angle(AttributeReader& a, std::string_view n, float& out_rad, const Range& r) {
  if (auto v = a.number(n, false, r)) out_rad = deg(*v);
}
template <typename U>
void whole(AttributeReader& a, std::string_view n, U& out, std::uint64_t min, std::uint64_t max, std::string_view what) {
  if (auto v = a.unsigned_number(n, false, max, what)) {
    if (*v < min) {
      a.diagnostics().error(a.element().attribute(n)->value_loc, "out-of-range",
                            "'" + std::string(n) + "' of <" + a.element().name + "> is " + std::to_string(*v) +
                                ": expected at least " + std::to_string(min));
      return;
    }
    out = static_cast<U>(*v);
  }
}
// Times are written in milliseconds (`_ms`) or microseconds (`_us`) and stored in microseconds.
void millis(AttributeReader& a, std::string_view n, std::uint32_t& out_us, std::uint32_t min_ms = 0) {
  constexpr std::uint64_t kUnset = UINT64_MAX;
  std::uint64_t ms = kUnset;
  whole(a, n, ms, min_ms, 3'600'000, "a time in milliseconds");
  if (ms != kUnset) out_us = static_cast<std::uint32_t>(ms * 1000u);
}
void flag(AttributeReader& a, std::string_view n, bool& out) {
  if (auto v = a.boolean(n, false)) out = *v;
}
void str_attr(AttributeReader& a, std::string_view n, std::string& out) {
  if (const auto* x = a.optional(n)) out = x->value;
}
void rect(AttributeReader& a, Rect& r) {
  num(a, "x", r.x, kCoordinate);
  num(a, "y", r.y, kCoordinate);
  num(a, "width", r.width, kLength);
  num(a, "height", r.height, kLength);
}

template <typename E, std::size_t N>
void choice(AttributeReader& a, std::string_view n, E& out, const std::array<EnumName<E>, N>& names) {
  if (auto v = a.enumeration<E>(n, false, names)) out = *v;
}

constexpr std::array<EnumName<shm::Team>, 2> kTeams{{{"blue", shm::Team::blue}, {"yellow", shm::Team::yellow}}};
constexpr std::array<EnumName<Drive>, 2> kDrives{{{"holonomic", Drive::holonomic}, {"differential", Drive::differential}}};
constexpr std::array<EnumName<OverrunPolicy>, 2> kOverrun{{{"skip", OverrunPolicy::skip}, {"resync", OverrunPolicy::resync}}};
constexpr std::array<EnumName<LinkType>, 7> kLinks{{{"none", LinkType::none},
                                                    {"sim", LinkType::sim},
                                                    {"grsim", LinkType::grsim},
                                                    {"serial", LinkType::serial},
                                                    {"power_functions", LinkType::power_functions},
                                                    {"rcx", LinkType::rcx},
                                                    {"ssl_sim", LinkType::ssl_sim}}};
constexpr std::array<EnumName<ChallengeKind>, 5> kChallenges{{{"racetrack", ChallengeKind::racetrack},
                                                              {"treasure_hunt", ChallengeKind::treasure_hunt},
                                                              {"obstacle_run", ChallengeKind::obstacle_run},
                                                              {"goal_scoring", ChallengeKind::goal_scoring},
                                                              {"passing", ChallengeKind::passing}}};

constexpr std::array<EnumName<VisionSource>, 3> kVisionSources{
    {{"udp", VisionSource::udp}, {"shm", VisionSource::shm}, {"sim", VisionSource::sim}}};
constexpr std::array<EnumName<RouDiMode>, 2> kRouDi{{{"in_process", RouDiMode::in_process}, {"external", RouDiMode::external}}};

void cpu_attr(AttributeReader& a, std::string_view n, int& out) {
  if (const auto* cpu = a.optional(n)) {
    std::string why;
    const auto v = parse_number(cpu->value, why);
    if (!v || *v < -1 || *v > 1023 || std::floor(*v) != *v) {
      a.diagnostics().error(cpu->value_loc, "out-of-range", "'" + std::string(n) + "' of <" + a.element().name + "> is " +
                                                                quote(cpu->value) + ": expected a CPU number, or -1 for none");
    } else {
      out = static_cast<int>(*v);
    }
  }
}

void ipv4_attr(AttributeReader& a, std::string_view n, std::string& out) {
  if (const auto* x = a.optional(n)) {
    in_addr addr{};
    if (inet_pton(AF_INET, x->value.c_str(), &addr) != 1) {
      a.diagnostics().error(x->value_loc, "bad-value", "'" + std::string(n) + "' of <" + a.element().name + "> is " +
                                                           quote(x->value) + ": expected an IPv4 address such as 224.5.23.2");
    } else {
      out = x->value;
    }
  }
}

class Loader {
 public:
  Loader(Diagnostics& diags, SystemConfig& cfg, const LoadOptions& options = {})
      : d_(diags), cfg_(cfg), options_(options) {}

  void file(const std::string& path, std::uint32_t depth, Location from) {
    std::error_code ec;  // a path that cannot be resolved is reported when it is opened
    std::string canonical = fs::weakly_canonical(path, ec).string();
    if (ec) canonical = fs::path(path).lexically_normal().string();
    if (std::find(stack_.begin(), stack_.end(), canonical) != stack_.end()) {
      d_.error(from, "include-cycle", "configuration file '" + path + "' includes itself");
      return;
    }
    if (depth > kIncludeDepth) {
      d_.error(from, "too-deep", "includes nested deeper than " + std::to_string(kIncludeDepth));
      return;
    }
    if (++reads_ > kIncludeReads) {
      if (reads_ == kIncludeReads + 1) {
        d_.error(from, "too-many-includes",
                 "more than " + std::to_string(kIncludeReads) +
                     " files read for one configuration (a file included again is read again): expected fewer "
                     "<include> elements");
      }
      return;
    }
    std::string content;
    auto doc = read_xml_file(path, d_, &content);
    if (!doc) {
      // Which <include> named it: the file's own error says only its path.
      if (depth > 0) d_.note(from, "included-from", "'" + path + "' is included here");
      return;
    }
    stack_.push_back(canonical);
    add_file(path, content);
    document(*doc, fs::path(path).parent_path().string(), depth);
    stack_.pop_back();
  }

  void text(const std::string& name, const std::string& content, const std::string& base) {
    const auto file = d_.add_file(name);
    add_file(name, content);
    if (auto doc = parse_xml(content, file, d_)) document(*doc, base, 0);
  }

 private:
  void add_file(const std::string& name, std::string_view content) {
    cfg_.files.push_back(name);
    cfg_.source_hash = fold_file_hash(cfg_.source_hash, fnv1a64(content));
  }

  static std::string resolve(const std::string& base, const std::string& p) {
    if (p.empty() || fs::path(p).is_absolute() || base.empty()) return p;
    return (fs::path(base) / p).lexically_normal().string();
  }

  // A path that is not there is said where it is named (loading it later says only the path), as a
  // warning (a command given other behaviours instead does not need it, and says nothing).
  void warn_if_missing(const XmlAttribute& given, const std::string& resolved, const char* what) {
    std::error_code ec;
    if (!options_.behaviours || given.value.empty() || fs::exists(resolved, ec)) return;
    const bool relative = !fs::path(given.value).is_absolute();
    d_.warning(given.value_loc, "missing-path",
               std::string(what) + " '" + given.value + "'" + (relative ? " is '" + resolved + "', which" : "") +
                   " does not exist" + (relative ? " (a relative path is relative to the file that names it)" : "") +
                   missing_path_hint(resolved));
  }

  void no_text(const XmlElement& e) {
    if (!e.text.empty()) {
      d_.error(e.text_loc, "unexpected-text",
               "unexpected text " + quote(e.text) + " in <" + e.name + ">: expected only elements and comments");
    }
  }

  // `expected` names the elements that may be there, each as <name>.
  void unknown(const XmlElement& c, const XmlElement& parent, std::string_view expected) {
    std::vector<std::string_view> names;
    for (std::size_t open = expected.find('<'); open != std::string_view::npos; open = expected.find('<', open + 1)) {
      const std::size_t close = expected.find('>', open);
      if (close == std::string_view::npos) break;
      names.push_back(expected.substr(open + 1, close - open - 1));
    }
    d_.error(c.loc, "unknown-element",
             "unknown element <" + c.name + "> in <" + parent.name + ">: expected " + std::string(expected) +
                 d_.did_you_mean(c.loc, c.name, names, Spelling::element));
  }

  void leaf(const XmlDocument& doc, const XmlElement& e) {
    no_text(e);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const auto& c = doc.child(e, i);
      d_.error(c.loc, "unknown-element", "unexpected element <" + c.name + "> in <" + e.name + ">: expected it empty");
    }
  }

  void document(const XmlDocument& doc, const std::string& base, std::uint32_t depth) {
    const XmlElement& root = doc.root();
    if (root.name != "archangel") {
      d_.error(root.loc, "unknown-element", "unexpected root element <" + root.name + ">: expected <archangel>");
      return;
    }
    AttributeReader ra(root, d_);
    ra.finish();
    no_text(root);
    for (std::size_t i = 0; i < root.children.size(); ++i) {
      const XmlElement& e = doc.child(root, i);
      AttributeReader a(e, d_);
      if (e.name == "include") {
        const auto* f = a.required("file");
        a.finish();
        leaf(doc, e);
        if (f != nullptr) file(resolve(base, f->value), depth + 1, f->value_loc);
        continue;
      }
      if (e.name == "field") {
        auto& f = cfg_.field;
        num(a, "length", f.length, kPositiveLength);
        num(a, "width", f.width, kPositiveLength);
        num(a, "goal_width", f.goal_width, kLength);
        num(a, "goal_depth", f.goal_depth, kLength);
        num(a, "robot_radius", f.robot_radius, kPositiveLength);
        num(a, "obstacle_radius", f.obstacle_radius, kPositiveLength);
        num(a, "ball_radius", f.ball_radius, kPositiveLength);
        num(a, "kicker_kickoff_x", f.our_kicker_kickoff.x, kCoordinate);
        num(a, "kicker_kickoff_y", f.our_kicker_kickoff.y, kCoordinate);
        num(a, "goalkeeper_kickoff_x", f.our_goalkeeper_kickoff.x, kCoordinate);
        num(a, "goalkeeper_kickoff_y", f.our_goalkeeper_kickoff.y, kCoordinate);
        if (f.goal_width > f.width) {
          d_.error(e.loc, "out-of-range", "<field> goal_width is wider than the field: expected at most its width");
        }
        leaf(doc, e);
      } else if (e.name == "task_manager") {
        auto& t = cfg_.task_manager;
        num(a, "weight_applicability", t.weight_applicability, {0, 100, "a weight"});
        num(a, "weight_reward", t.weight_reward, {0, 100, "a weight"});
        num(a, "hysteresis", t.hysteresis, {0, 100, "an activation difference"});
        leaf(doc, e);
      } else if (e.name == "perception") {
        auto& p = cfg_.perception;
        millis(a, "lost_timeout_ms", p.lost_timeout_us, 1);
        millis(a, "ball_hold_ms", p.ball_hold_us);
        whole(a, "velocity_window", p.velocity_window, 2, 64, "a number of frames");
        num(a, "max_ball_speed", p.max_ball_speed, kSpeed);
        num(a, "max_robot_speed", p.max_robot_speed, kSpeed);
        flag(a, "align_cameras", p.align_cameras);
        leaf(doc, e);
      } else if (e.name == "control") {
        auto& c = cfg_.control;
        whole(a, "period_us", c.period_us, 100, 1'000'000, "a period in microseconds");
        millis(a, "vision_timeout_ms", c.vision_timeout_us, 1);
        millis(a, "standstill_warning_ms", c.standstill_warning_us, 100);
        choice(a, "overrun", c.overrun, kOverrun);
        whole(a, "priority", c.priority, 1, 99, "a SCHED_FIFO priority");
        whole(a, "sender_priority", c.sender_priority, 1, 99, "a SCHED_FIFO priority");
        cpu_attr(a, "cpu", c.cpu);
        cpu_attr(a, "sender_cpu", c.sender_cpu);
        leaf(doc, e);
      } else if (e.name == "vision") {
        auto& v = cfg_.vision;
        v.loc = e.loc;
        choice(a, "source", v.source, kVisionSources);
        ipv4_attr(a, "address", v.address);
        whole(a, "port", v.port, 1, 65535, "a UDP port");
        ipv4_attr(a, "interface", v.interface);
        ipv4_attr(a, "sender", v.sender);
        if (const auto* x = a.optional("sender"); x != nullptr && !v.sender.empty()) {
          in_addr addr{};
          (void)inet_pton(AF_INET, v.sender.c_str(), &addr);
          if (IN_MULTICAST(ntohl(addr.s_addr)) || addr.s_addr == 0) {
            a.diagnostics().error(x->value_loc, "bad-value",
                                  "'sender' of <vision> is " + quote(x->value) +
                                      ": expected the vision system's own (unicast) address, such as 192.168.1.20");
            v.sender.clear();
          }
        }
        num(a, "scale", v.scale, {0, 1000, "a scale (behaviour mm per vision mm, 0: fit)"});
        if (const auto* x = a.optional("scale"); x != nullptr && v.scale > 0 && v.scale < 1e-3F) {
          a.diagnostics().error(x->value_loc, "out-of-range",
                                "'scale' of <vision> is " + quote(x->value) +
                                    ": expected 0 (fit the field) or a scale from 0.001 to 1000");
          v.scale = 1;
        }
        flag(a, "flip", v.flip);
        whole(a, "max_datagram", v.max_datagram, 512, 65536, "a size in bytes");
        std::uint64_t silent_ms = v.camera_silent_us / 1000;
        whole(a, "camera_silent_ms", silent_ms, VisionConfig::kCameraSilentMinMs,
              VisionConfig::kCameraSilentMaxMs, "a time in milliseconds");
        v.camera_silent_us = static_cast<std::uint32_t>(silent_ms * 1000);
        leaf(doc, e);
      } else if (e.name == "shm") {
        choice(a, "roudi", cfg_.shm.roudi, kRouDi);
        if (auto n = a.identifier("app_name", false)) cfg_.shm.app_name = *n;
        leaf(doc, e);
      } else if (e.name == "simulation") {
        auto& s = cfg_.simulation;
        whole(a, "seed", s.seed, 0, UINT64_MAX, "a seed");
        whole(a, "physics_hz", s.physics_hz, 100, 100'000, "a rate in Hz");
        whole(a, "vision_hz", s.vision_hz, 1, 1000, "a frame rate in Hz");
        millis(a, "vision_latency_ms", s.vision_latency_us);
        millis(a, "vision_jitter_ms", s.vision_jitter_us);
        num(a, "position_noise_mm", s.position_noise_mm, kLength);
        angle(a, "orientation_noise_deg", s.orientation_noise_rad, {0, 90, "an angle in degrees"});
        num(a, "dropout", s.dropout, kUnit);
        flag(a, "occlusion", s.occlusion);
        num(a, "camera_x", s.camera_x, kCoordinate);
        num(a, "camera_y", s.camera_y, kCoordinate);
        num(a, "camera_height", s.camera_height, kPositiveLength);
        whole(a, "cameras", s.cameras, 1, 8, "a number of cameras");
        if (s.cameras != 1 && s.cameras % 2 != 0) {
          a.diagnostics().error(a.element().attribute("cameras")->value_loc, "bad-value",
                                "'cameras' of <simulation> is " + std::to_string(s.cameras) +
                                    ": expected 1 (one angled camera) or 2, 4, 6 or 8 (overhead cameras in a grid)");
          s.cameras = 1;
        }
        num(a, "camera_overlap_mm", s.camera_overlap_mm, kLength);
        num(a, "camera_calibration_mm", s.camera_calibration_mm, {0, 1000, "a length in mm"});
        millis(a, "camera_skew_ms", s.camera_skew_us);
        num(a, "robot_height", s.robot_height, kPositiveLength);
        num(a, "ball_rolling_friction", s.ball_rolling_friction, {0, 1e5, "a deceleration in mm/s^2"});
        num(a, "ball_restitution", s.ball_restitution, kUnit);
        num(a, "wall_restitution", s.wall_restitution, kUnit);
        leaf(doc, e);
      } else if (e.name == "robot_kind") {
        robot_kind(doc, e, a);
      } else if (e.name == "robot") {
        robot(doc, e, a, cfg_.robots, true);
      } else if (e.name == "behaviours") {
        // replace="true": instead of the paths named so far (by the files this one includes), as
        // a challenge variant runs a part of its base challenge's set.
        bool replace = false;
        flag(a, "replace", replace);
        if (replace) cfg_.behaviour_paths.clear();
        if (const auto* p = a.required("path")) {
          cfg_.behaviour_paths.push_back(resolve(base, p->value));
          warn_if_missing(*p, cfg_.behaviour_paths.back(), "<behaviours path>");
        }
        leaf(doc, e);
      } else if (e.name == "table") {
        if (const auto* p = a.required("file")) {
          cfg_.table_file = resolve(base, p->value);
          warn_if_missing(*p, cfg_.table_file, "<table file>");
        }
        leaf(doc, e);
      } else if (e.name == "challenge") {
        challenge(doc, e, a);
      } else {
        unknown(e, root,
                "<include>, <field>, <task_manager>, <perception>, <control>, <simulation>, <vision>, <shm>, "
                "<robot_kind>, <robot>, "
                "<behaviours>, <table> or <challenge>");
        continue;
      }
      a.finish();
    }
  }

  void robot_kind(const XmlDocument& doc, const XmlElement& e, AttributeReader& a) {
    const auto name = a.identifier("name", true);
    if (!name) return;
    auto it = std::find_if(cfg_.kinds.begin(), cfg_.kinds.end(), [&](const auto& k) { return k.name == *name; });
    if (it == cfg_.kinds.end()) {
      cfg_.kinds.emplace_back();
      it = cfg_.kinds.end() - 1;
      it->name = *name;
    }
    RobotKindConfig& k = *it;
    k.loc = e.loc;
    choice(a, "drive", k.drive, kDrives);
    num(a, "radius", k.radius, kPositiveLength);
    num(a, "max_speed", k.max_speed, kSpeed);
    num(a, "max_accel", k.max_accel, kAccel);
    num(a, "max_omega", k.max_omega, kRate);
    num(a, "max_alpha", k.max_alpha, kRate);
    num(a, "min_turn_radius", k.min_turn_radius, kLength);
    num(a, "turn_gain", k.turn_gain, {0.01, 1000, "a gain in 1/s"});
    num(a, "goto_tolerance", k.goto_tolerance, kLength);
    flag(a, "kicker", k.kicker);
    num(a, "kick_speed", k.kick_speed, {0, 1e5, "a speed in mm/s"});
    millis(a, "kick_ms", k.kick_duration_us);
    no_text(e);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc.child(e, i);
      AttributeReader ca(c, d_);
      if (c.name == "offsets") {
        static constexpr std::array<std::string_view, 6> kNames{"closeBehind", "behind",  "farBehind",
                                                                "closeInFront", "inFront", "farInFront"};
        for (std::size_t k2 = 0; k2 < kNames.size(); ++k2) num(ca, kNames[k2], k.offsets[k2], kLength);
      } else if (c.name == "probability") {
        static constexpr std::array<std::string_view, 5> kNames{"veryLow", "low", "medium", "high", "veryHigh"};
        for (std::size_t k2 = 0; k2 < kNames.size(); ++k2) num(ca, kNames[k2], k.probability[k2], kUnit);
        angle(ca, "alignment_tolerance_deg", k.alignment_tolerance_rad, kTolerance);
        angle(ca, "facing_tolerance_deg", k.facing_tolerance_rad, kTolerance);
      } else if (c.name == "potential_fields") {
        auto& f = k.fields;
        num(ca, "attraction_gain", f.attraction_gain, {0.01, 1000, "a gain in 1/s"});
        num(ca, "obstacle_gain", f.obstacle_gain, kGain);
        num(ca, "obstacle_range", f.obstacle_range, kLength);
        num(ca, "robot_gain", f.robot_gain, kGain);
        num(ca, "robot_range", f.robot_range, kLength);
        num(ca, "ball_gain", f.ball_gain, kGain);
        num(ca, "ball_range", f.ball_range, kLength);
        num(ca, "wall_gain", f.wall_gain, kGain);
        num(ca, "wall_range", f.wall_range, kLength);
        num(ca, "tangential", f.tangential, {0, 10, "a share"});
        flag(ca, "avoid_ball", f.avoid_ball);
        flag(ca, "avoid_obstacles", f.avoid_obstacles);
        flag(ca, "avoid_robots", f.avoid_robots);
      } else {
        unknown(c, e, "<offsets>, <probability> or <potential_fields>");
        continue;
      }
      ca.finish();
      leaf(doc, c);
    }
  }

  void link(const XmlDocument& doc, const XmlElement& e, LinkConfig& l) {
    AttributeReader a(e, d_);
    choice(a, "type", l.type, kLinks);
    str_attr(a, "device", l.device);
    ipv4_attr(a, "address", l.address);
    if (e.attribute("port") != nullptr) l.port_set = true;
    whole(a, "port", l.port, 1, 65535, "a UDP port");
    if (e.attribute("status_port") != nullptr) l.status_port_set = true;
    whole(a, "status_port", l.status_port, 0, 65535, "a UDP port (0: not read)");
    whole(a, "baud", l.baud, 50, 4'000'000, "a baud rate");
    whole(a, "channel", l.channel, 0, 15, "a channel");
    whole(a, "sequencing", l.sequencing, 0, 64, "a queue length");
    millis(a, "interval_ms", l.interval_us, 1);
    millis(a, "keep_alive_ms", l.keep_alive_us, 1);
    millis(a, "stop_after_ms", l.stop_after_us, 1);
    str_attr(a, "sender", l.sender);
    a.finish();
    leaf(doc, e);
    // A robot named again (an override after an include) changes only what its <link> says, so the
    // type or the channel checked here may come from the earlier one: point at the attribute when
    // this element has it, else at the element.
    const auto where = [&](const char* attribute) {
      const XmlAttribute* x = e.attribute(attribute);
      return x != nullptr ? x->value_loc : e.loc;
    };
    const bool device = l.type == LinkType::serial || l.type == LinkType::power_functions || l.type == LinkType::rcx;
    if (device && l.device.empty()) {
      std::string_view type = "?";
      for (const auto& n : kLinks) {
        if (n.value == l.type) type = n.name;
      }
      d_.error(e.loc, "missing-attribute", "<link type=\"" + std::string(type) +
                                               "\"> needs 'device' (a tty such as /dev/ttyUSB0, or a LIRC device /dev/lircN)");
    }
    if (l.type == LinkType::power_functions && l.channel > 3) {
      d_.error(where("channel"), "out-of-range",
               "'channel' of a Power Functions <link> is " + std::to_string(l.channel) +
                   ": expected 0..3 (the receiver's channels 1..4)");
    }
  }

  // A robot the controller drives (<robot>), or one that only stands on the field (<static_robot>,
  // controlled false), which has no behaviour root and no link.
  void robot(const XmlDocument& doc, const XmlElement& e, AttributeReader& a, std::vector<RobotConfig>& list,
             bool controlled) {
    const auto name = a.identifier("name", true);
    if (!name) return;
    auto it = std::find_if(list.begin(), list.end(), [&](const auto& r) { return r.name == *name; });
    if (it == list.end()) {
      list.emplace_back();
      it = list.end() - 1;
      it->name = *name;
    }
    RobotConfig& r = *it;
    r.loc = e.loc;
    choice(a, "team", r.team, kTeams);
    whole(a, "id", r.id, 0, capacity::kRobotsPerTeam - 1, "a robot id");
    str_attr(a, "kind", r.kind);
    if (controlled) str_attr(a, "root", r.root);
    num(a, "x", r.start.x, kCoordinate);
    num(a, "y", r.start.y, kCoordinate);
    angle(a, "orientation", r.start_orientation, kAngle);
    no_text(e);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& c = doc.child(e, i);
      if (controlled && c.name == "link") {
        link(doc, c, r.link);
      } else if (controlled) {
        unknown(c, e, "<link>");
      } else {
        d_.error(c.loc, "unknown-element",
                 "unexpected element <" + c.name + "> in <" + e.name + ">: expected it empty (a static robot is not driven)");
      }
    }
  }

  void challenge(const XmlDocument& doc, const XmlElement& e, AttributeReader& a) {
    if (!cfg_.challenge) cfg_.challenge.emplace();
    ChallengeConfig& c = *cfg_.challenge;
    c.loc = e.loc;
    if (auto n = a.identifier("name", false)) c.name = *n;
    choice(a, "type", c.kind, kChallenges);
    num(a, "seconds", c.seconds, kSeconds);
    millis(a, "replace_delay_ms", c.replace_delay_us);
    millis(a, "stuck_ball_ms", c.stuck_ball_us);
    num(a, "checkpoint_radius", c.checkpoint_radius, kPositiveLength);
    no_text(e);
    for (std::size_t i = 0; i < e.children.size(); ++i) {
      const XmlElement& x = doc.child(e, i);
      AttributeReader xa(x, d_);
      const auto point = [&](Vec2& p) {
        num(xa, "x", p.x, kCoordinate);
        num(xa, "y", p.y, kCoordinate);
        if (x.attribute("x") == nullptr || x.attribute("y") == nullptr) {
          d_.error(x.loc, "missing-attribute", "<" + x.name + "> needs 'x' and 'y'");
        }
      };
      const auto random = [&](RandomObjects& r) {
        whole(xa, "count", r.count, 0, capacity::kObstacles, "a count");
        rect(xa, r.region);
        num(xa, "min_separation", r.min_separation, kLength);
      };
      if (x.name == "ball") {
        Vec2 p;
        point(p);
        c.ball = p;
      } else if (x.name == "ball_region") {
        Rect r;
        rect(xa, r);
        c.ball_region = r;
      } else if (x.name == "obstacle") {
        Vec2 p;
        point(p);
        c.obstacles.push_back(p);
      } else if (x.name == "random_obstacles") {
        random(c.random_obstacles);
      } else if (x.name == "treasures") {
        random(c.treasures);
        num(xa, "radius", c.treasure_radius, kPositiveLength);
        millis(xa, "dwell_ms", c.dwell_us);
      } else if (x.name == "checkpoint") {
        Vec2 p;
        point(p);
        c.checkpoints.push_back(p);
      } else if (x.name == "island") {
        Rect r;
        rect(xa, r);
        c.islands.push_back(r);
      } else if (x.name == "zone") {
        Rect r;
        rect(xa, r);
        c.zones.push_back(r);
      } else if (x.name == "static_robot") {
        robot(doc, x, xa, c.static_robots, false);
      } else if (x.name == "passing_side") {
        PassingSide s;
        str_attr(xa, "robot", s.robot);
        no_text(x);
        for (std::size_t k = 0; k < x.children.size(); ++k) {
          const XmlElement& q = doc.child(x, k);
          AttributeReader qa(q, d_);
          if (q.name == "half") {
            rect(qa, s.half);
          } else if (q.name == "dribble_quadrant") {
            rect(qa, s.dribble_quadrant);
          } else {
            unknown(q, x, "<half> or <dribble_quadrant>");
            continue;
          }
          qa.finish();
          leaf(doc, q);
        }
        c.passing.push_back(s);
        xa.finish();
        continue;
      } else {
        unknown(x, e,
                "<ball>, <ball_region>, <obstacle>, <random_obstacles>, <treasures>, <checkpoint>, <island>, <zone>, "
                "<static_robot> or <passing_side>");
        continue;
      }
      xa.finish();
      if (x.name != "static_robot") leaf(doc, x);
    }
  }

  Diagnostics& d_;
  SystemConfig& cfg_;
  LoadOptions options_;
  std::vector<std::string> stack_;
  std::uint32_t reads_ = 0;  // files read so far, the top one included
};

// A kicker sends the ball along the robot's heading, and <shot_on_goal checkFacingGoal> holds at
// probability "high" with the heading up to facing_tolerance * (1 - high) off the line from the
// robot through the ball. Kicked with that error from the far end of the field, the ball passes
// the goal mouth (less the ball's radius) beside the centre: such a tolerance lets shots go past
// the post (the Lego kind's 30 degrees, 9 at "high", did so for a kicker in the simulator, and
// the shots rebounded into our own goal).
void check_kicker_facing(const RobotKindConfig& k, const FieldConfig& f, Diagnostics& d) {
  if (!k.kicker) return;
  constexpr std::size_t kHigh = 3;  // in probability[]: veryLow, low, medium, high, veryHigh
  const double high = static_cast<double>(k.probability[kHigh]);
  const double off = static_cast<double>(k.facing_tolerance_rad) * (1.0 - high);
  const bool sideways = off >= std::numbers::pi / 2;  // "high" itself lets a kick go anywhere
  const double wide = sideways ? 0 : static_cast<double>(f.length) * std::tan(off);
  const double room = static_cast<double>(f.goal_width) / 2 - static_cast<double>(f.ball_radius);
  if (!sideways && wide <= room) return;
  const auto whole = [](double v) { return std::to_string(static_cast<long long>(std::lround(v))); };
  const auto tenth = [](double v) {
    const long long t = std::llround(v * 10);
    return std::to_string(t / 10) + (t % 10 != 0 ? "." + std::to_string(t % 10) : "");
  };
  const double deg = 180.0 / std::numbers::pi;
  d.warning(k.loc, "kicker-facing",
            "robot kind '" + k.name + "' has a kicker, which kicks along its heading, and facing_tolerance_deg " +
                tenth(static_cast<double>(k.facing_tolerance_rad) * deg) +
                ": at <shot_on_goal probability=\"high\"> the heading may be " + tenth(off * deg) +
                " degrees off the line through the ball, so a kick aimed at the goal's centre from the far end of the "
                "field passes " + (sideways ? std::string("the goal line anywhere") : whole(wide) + " mm beside it") +
                ", past the " + whole(room) +
                " mm the mouth leaves the ball: such shots go past the post (the shipped ssl kind has 8 degrees)");
}

// Cross-checks once everything is read.
void validate(SystemConfig& cfg, Diagnostics& d) {
  std::set<std::pair<int, std::uint32_t>> ids;
  if (cfg.robots.size() > capacity::kRobotClients) {
    d.error(cfg.robots[capacity::kRobotClients].loc, "too-many-robots",
            std::to_string(cfg.robots.size()) + " robots: expected at most " + std::to_string(capacity::kRobotClients));
  }
  const auto check_robot = [&](const RobotConfig& r, bool controlled) {
    if (!ids.insert({static_cast<int>(r.team), r.id}).second) {
      d.error(r.loc, "duplicate-name",
              "robot '" + r.name + "': another robot already has team " +
                  (r.team == shm::Team::blue ? "blue" : "yellow") + " and id " + std::to_string(r.id));
    }
    // A static robot without a kind has the field's robot_radius; one with a kind, that kind's radius.
    if (r.kind.empty()) {
      if (!controlled) return;
      d.error(r.loc, "missing-attribute", "robot '" + r.name + "' needs 'kind' (a <robot_kind> name)");
    } else if (cfg.kind(r.kind) == nullptr) {
      std::string known;
      std::vector<std::string_view> names;
      for (const auto& k : cfg.kinds) {
        known += (known.empty() ? "" : ", ") + k.name;
        names.emplace_back(k.name);
      }
      d.error(r.loc, "unknown-kind",
              "robot '" + r.name + "' has kind '" + r.kind + "', which no <robot_kind> defines (known: " +
                  (known.empty() ? std::string("none") : known) + ")" + d.did_you_mean(r.loc, r.kind, names));
    }
  };
  for (const auto& r : cfg.robots) check_robot(r, true);
  if (cfg.challenge) {
    for (const auto& r : cfg.challenge->static_robots) check_robot(r, false);
    for (const auto& s : cfg.challenge->passing) {
      const bool known = std::any_of(cfg.robots.begin(), cfg.robots.end(), [&](const auto& r) { return r.name == s.robot; });
      if (!known) {
        std::vector<std::string_view> names;
        for (const auto& r : cfg.robots) names.emplace_back(r.name);
        d.error(cfg.challenge->loc, "unknown-robot",
                "<passing_side> names robot '" + s.robot + "', which is not configured" +
                    d.did_you_mean(cfg.challenge->loc, s.robot, names));
      }
    }
  }
  for (const auto& k : cfg.kinds) {
    if (k.drive == Drive::holonomic && k.min_turn_radius > 0) {
      d.warning(k.loc, "ignored-setting", "robot kind '" + k.name + "': min_turn_radius has no effect on a holonomic drive");
    }
    check_kicker_facing(k, cfg.field, d);
  }
}

}  // namespace

std::optional<SystemConfig> load_config(const std::string& path, Diagnostics& diags, const LoadOptions& options) {
  SystemConfig cfg;
  const std::size_t before = diags.errors();
  Loader(diags, cfg, options).file(path, 0, {});
  validate(cfg, diags);
  if (diags.errors() != before) return std::nullopt;
  return cfg;
}

std::optional<SystemConfig> parse_config(const std::string& name, const std::string& text, const std::string& base_dir,
                                         Diagnostics& diags) {
  SystemConfig cfg;
  const std::size_t before = diags.errors();
  Loader(diags, cfg).text(name, text, base_dir);
  validate(cfg, diags);
  if (diags.errors() != before) return std::nullopt;
  return cfg;
}

}  // namespace archangel::config
