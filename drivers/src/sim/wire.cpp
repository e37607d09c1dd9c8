#include "archangel/drivers/sim/wire.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <archangel/behaviours/geometry.hpp>
#include <archangel/behaviours/portable_math.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/scheduler.hpp>

#include "grsim_packet.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "scorer.hpp"

namespace archangel::drivers::sim {

namespace {

// A speed from the wire as the simulator takes it: one that is not finite is 0, and none is
// taken beyond +-100 (m/s, rad/s: far beyond any robot's), so that in mm/s it stays finite.
float sane(float v) noexcept { return std::isfinite(v) ? std::clamp(v, -100.0F, 100.0F) : 0.0F; }
float sane(double v) noexcept { return std::isfinite(v) ? static_cast<float>(std::clamp(v, -100.0, 100.0)) : 0.0F; }

// A replacement's position (m) in mm; beyond a kilometre, or not a number, NaN: off any field, so
// the simulator refuses it (and the cast to float stays defined).
float placed_mm(double m) noexcept {
  return std::isfinite(m) && std::fabs(m) <= 1000.0 ? static_cast<float>(m * 1000.0) : std::nanf("");
}
// An angle from the wire (grSim's `dir`, degrees: `full_turn` 360; the simulation protocol's
// orientation, rad: 2 pi) in rad, in [-pi, pi]; NaN when it is not a number, or so large that its
// turn would be only rounding.
float placed_angle(double angle, double full_turn) noexcept {
  if (!std::isfinite(angle) || std::fabs(angle) > 1e9) return std::nanf("");
  return static_cast<float>(std::remainder(angle, full_turn) * (2 * std::numbers::pi / full_turn));
}

// The ball's placement from grSim's BallReplacement or the simulation protocol's TeleportBall
// (the same fields: x, y, vx, vy).
template <typename Ball>
void place_ball_from(const Ball& b, WireBallPlacement& out) noexcept {
  out.given = true;
  if (b.has_x()) out.x = placed_mm(static_cast<double>(b.x()));
  if (b.has_y()) out.y = placed_mm(static_cast<double>(b.y()));
  if (b.has_vx()) out.vx = sane(b.vx()) * 1000.0F;
  if (b.has_vy()) out.vy = sane(b.vy()) * 1000.0F;
}

// The field's geometry goes with a camera's first frame and then at least once a second (grSim
// sends it every 120 frames, 2 s at 60 Hz: a control PC that starts later waits that long).
constexpr std::int64_t kGeometryEveryNs = 1'000'000'000;

// A ball teleported safely: the robots it overlaps moved until 10 mm of the ball's way is clear,
// and those within 500 mm of it, centre to centre, stopped.
constexpr float kSafeClearance = 10;
constexpr float kSafeCloseBy = 500;

// The wire's frame, SSL-Vision's, against the behaviour frame: the origin at the field's centre,
// and (flip) turned half round, so that the behaviour frame's +x is the vision frame's -x. Each
// axis on its own, for a placement that gives one coordinate.
struct WireFrame {
  float cx = 0;
  float cy = 0;
  bool flip = false;
  [[nodiscard]] float sign() const noexcept { return flip ? -1.0F : 1.0F; }
  [[nodiscard]] float x_of(float vision_x) const noexcept { return cx + sign() * vision_x; }
  [[nodiscard]] float y_of(float vision_y) const noexcept { return cy + sign() * vision_y; }
  // An orientation either way (a half turn is its own inverse).
  [[nodiscard]] float turned(float theta) const noexcept {
    return flip ? behaviours::wrap_angle(theta + behaviours::kPi) : theta;
  }
  [[nodiscard]] SslObject vision_object(const RawObject& o) const noexcept {
    SslObject s;
    s.id = o.id;
    s.x = sign() * (o.x - cx);
    s.y = sign() * (o.y - cy);
    s.orientation = turned(o.theta);
    s.confidence = o.confidence;
    return s;
  }
};

// grSim's infrared: the ball at the robot's front, where its kicker reaches it (what the simulator
// kicks: within 20 mm of touching, at most 30 degrees off the heading).
bool ball_at_kicker(const SimRobot& r, const Body& ball) noexcept {
  const Vec d{ball.p.x - r.body.p.x, ball.p.y - r.body.p.y};
  const float dist = std::hypot(d.x, d.y);
  if (!(dist > 1e-3F) || dist >= r.body.radius + ball.radius + 20.0F) return false;
  const auto [s, c] = behaviours::portable::sincos(r.body.theta);
  return (d.x * c + d.y * s) / dist > 0.87F;
}

// Throws when another socket has the commands' port (grSim itself, another served simulator):
// the project's receiver shares a port (SO_REUSEADDR, for multicast), and of two sockets on one
// port only the later gets its unicast datagrams, so both would run and one would hear nothing.
void claim_port(std::uint16_t port) {
  if (port == 0) return;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;  // the receiver's own bind says what is wrong
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool taken = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
  ::close(fd);
  if (taken) {
    throw std::runtime_error("UDP port " + std::to_string(port) +
                             " is taken (grSim, or another served simulator, listens there): stop it, or give "
                             "--commands-port another");
  }
}

// `bytes` as the protocol's message `m` (`what`: "a grSim_Packet"), with its required fields; else
// false and why. ParsePartialFromArray and IsInitialized: ParseFromArray would log each datagram
// that misses a required field on stderr, and a sender of garbage would fill the journal.
template <typename Message>
bool parse(std::span<const unsigned char> bytes, Message& m, const char* what, std::string& why) {
  if (bytes.size() <= static_cast<std::size_t>(INT32_MAX) &&
      m.ParsePartialFromArray(bytes.data(), static_cast<int>(bytes.size())) && m.IsInitialized()) {
    return true;
  }
  why = std::string("not ") + what + " (" + std::to_string(bytes.size()) +
        " bytes that protobuf does not parse as one with its required fields)";
  return false;
}

// Where the next robot command of a datagram is kept, begun as a velocity command of (team, id);
// null when `out` is full (the command is only counted).
WireCommand* next_kept(std::span<WireCommand> out, const WireCommands& got, shm::Team team, std::uint32_t id) noexcept {
  if (got.count >= out.size()) return nullptr;
  WireCommand& c = out[got.count];
  c = WireCommand{};
  c.team = team;
  c.id = id;
  c.command.kind = shm::CommandKind::velocity;
  return &c;
}

// Where the next robot placement of a datagram is kept, begun for robot `id` (no team, at rest);
// null when there is no room (it is only counted). Counts it either way.
WireRobotPlacement* next_placement(WirePlacements& placed, std::uint32_t id) noexcept {
  const std::size_t k = placed.robot_count++;
  if (k >= placed.robots.size()) return nullptr;
  WireRobotPlacement& w = placed.robots[k];
  w = WireRobotPlacement{};
  w.id = id;
  return &w;
}

}  // namespace

std::string WireStats::summary() const {
  return "wire: " + std::to_string(vision_sent) + " SSL-Vision datagrams sent (" + std::to_string(vision_failed) +
         " refused), " + std::to_string(command_datagrams) + " command datagrams (" + std::to_string(malformed) +
         " malformed), " + std::to_string(robot_commands) + " robot commands taken, " + std::to_string(unknown_robots) +
         " for no robot of the challenge, " + std::to_string(replacements) + " replacements (" +
         std::to_string(placements_refused) + " placements refused), " +
         std::to_string(status_sent) + " robot status datagrams sent; SSL simulation protocol: " +
         std::to_string(ssl_datagrams) + " datagrams (" + std::to_string(ssl_malformed) + " malformed), " +
         std::to_string(answers_sent) + " answers sent; simulator control: " + std::to_string(control_datagrams) +
         " datagrams (" + std::to_string(control_malformed) + " malformed), " + std::to_string(teleports) +
         " teleports (" + std::to_string(teleports_refused) + " refused), " + std::to_string(control_answers) +
         " answers sent";
}

bool decode_grsim_packet(std::span<const unsigned char> bytes, std::span<WireCommand> out,
                         WireCommands& got, std::string& why) {
  got = WireCommands{};
  grsim::grSim_Packet p;
  if (!parse(bytes, p, "a grSim_Packet", why)) return false;
  got.replacement = p.has_replacement();
  if (got.replacement) {
    const auto& r = p.replacement();
    WirePlacements& placed = got.placed;
    if (r.has_ball()) place_ball_from(r.ball(), placed.ball);
    for (const auto& rr : r.robots()) {
      if (WireRobotPlacement* w = next_placement(placed, rr.id()); w != nullptr) {
        w->team = rr.yellowteam() ? shm::Team::yellow : shm::Team::blue;
        w->x = placed_mm(rr.x());
        w->y = placed_mm(rr.y());
        w->theta = placed_angle(rr.dir(), 360);
        w->turn_off = rr.has_turnon() && !rr.turnon();
      }
    }
  }
  if (!p.has_commands()) return true;
  const auto& commands = p.commands();
  const shm::Team team = commands.isteamyellow() ? shm::Team::yellow : shm::Team::blue;
  for (const auto& rc : commands.robot_commands()) {
    if (WireCommand* kept = next_kept(out, got, team, rc.id()); kept != nullptr) {
      WireCommand& c = *kept;
      c.command.vx = sane(rc.veltangent()) * 1000.0F;
      c.command.vy = sane(rc.velnormal()) * 1000.0F;
      c.command.omega = sane(rc.velangular());
      const float kx = std::max(sane(rc.kickspeedx()), 0.0F);
      const float kz = std::max(sane(rc.kickspeedz()), 0.0F);
      if (kx > 0 || kz > 0) {
        c.command.kick = kz > 0 ? shm::KickCommand::chip : shm::KickCommand::flat;
        c.command.kick_speed = std::hypot(kx, kz) * 1000.0F;
      }
      c.command.dribble = rc.spinner() ? 1 : 0;
    }
    ++got.count;
  }
  return true;
}

bool decode_ssl_sim_control(std::span<const unsigned char> bytes, shm::Team team, std::span<WireCommand> out,
                            WireCommands& got, std::string& why) {
  got = WireCommands{};
  sslsim::RobotControl p;
  if (!parse(bytes, p, "a RobotControl", why)) return false;
  for (const auto& rc : p.robot_commands()) {
    if (WireCommand* kept = next_kept(out, got, team, rc.id()); kept != nullptr) {
      WireCommand& c = *kept;
      const auto& move = rc.move_command();
      if (move.has_local_velocity()) {
        c.command.vx = sane(move.local_velocity().forward()) * 1000.0F;
        c.command.vy = sane(move.local_velocity().left()) * 1000.0F;
        c.command.omega = sane(move.local_velocity().angular());
      } else if (move.has_global_velocity()) {
        c.global = true;
        c.command.vx = sane(move.global_velocity().x()) * 1000.0F;
        c.command.vy = sane(move.global_velocity().y()) * 1000.0F;
        c.command.omega = sane(move.global_velocity().angular());
      } else if (move.has_wheel_velocity()) {
        c.unsupported = true;
        c.command.kind = shm::CommandKind::stop;
      }
      // No move command: no velocity (the robot stands), as the command's other fields say.
      const float speed = std::max(sane(rc.kick_speed()), 0.0F);
      if (speed > 0) {
        c.command.kick = sane(rc.kick_angle()) > 0 ? shm::KickCommand::chip : shm::KickCommand::flat;
        c.command.kick_speed = speed * 1000.0F;
      }
      c.command.dribble = sane(rc.dribbler_speed()) > 0 ? 1 : 0;
    }
    ++got.count;
  }
  return true;
}

bool decode_ssl_sim_command(std::span<const unsigned char> bytes, WireControl& got, std::string& why) {
  got = WireControl{};
  sslsim::SimulatorCommand p;
  if (!parse(bytes, p, "a SimulatorCommand", why)) return false;
  got.config = p.has_config();
  if (!p.has_control()) return true;
  const auto& c = p.control();
  got.simulation_speed = c.has_simulation_speed();
  WirePlacements& placed = got.placed;
  if (c.has_teleport_ball()) {
    place_ball_from(c.teleport_ball(), placed.ball);
    placed.ball.safely = c.teleport_ball().teleport_safely();
  }
  for (const auto& t : c.teleport_robot()) {
    if (WireRobotPlacement* w = next_placement(placed, t.id().id()); w != nullptr) {
      if (t.id().team() == sslsim::YELLOW) w->team = shm::Team::yellow;
      if (t.id().team() == sslsim::BLUE) w->team = shm::Team::blue;
      if (t.has_x()) w->x = placed_mm(static_cast<double>(t.x()));
      if (t.has_y()) w->y = placed_mm(static_cast<double>(t.y()));
      if (t.has_orientation()) w->theta = placed_angle(static_cast<double>(t.orientation()), 2 * std::numbers::pi);
      w->vx = sane(t.v_x()) * 1000.0F;
      w->vy = sane(t.v_y()) * 1000.0F;
      w->omega = sane(t.v_angular());
      w->turn_off = t.has_present() && !t.present();
    }
  }
  return true;
}

Score serve_challenge(const config::SystemConfig& cfg, const WireOptions& options, WireStats& stats) {
  if (!cfg.challenge) throw std::runtime_error("the configuration has no <challenge>");
  stats = WireStats{};
  Score score;
  score.challenge = detail::kind_name(cfg.challenge->kind);
  score.seed = cfg.simulation.seed;
  score.seconds = options.seconds > 0 ? options.seconds : cfg.challenge->seconds;

  claim_port(options.commands_port);
  UdpReceiver commands(UdpEndpoint{"0.0.0.0", options.commands_port, "0.0.0.0"});
  // The SSL simulation protocol's ports, blue then yellow.
  std::array<std::unique_ptr<UdpReceiver>, 2> ssl;
  if (options.ssl_port != 0) {
    for (std::uint16_t k = 0; k < 2; ++k) {
      const auto port = static_cast<std::uint16_t>(options.ssl_port + k);
      claim_port(port);
      ssl[k] = std::make_unique<UdpReceiver>(UdpEndpoint{"0.0.0.0", port, "0.0.0.0"});
    }
  }
  // The SSL simulation protocol's control port (SimulatorCommand).
  std::unique_ptr<UdpReceiver> control;
  if (options.control_port != 0) {
    claim_port(options.control_port);
    control = std::make_unique<UdpReceiver>(UdpEndpoint{"0.0.0.0", options.control_port, "0.0.0.0"});
  }
  UdpSender vision(options.vision);
  if (options.listening) options.listening(commands.port());

  Simulator sim(cfg);
  detail::Scorer scorer(cfg, sim, score);
  const auto& field = cfg.field;
  const WireFrame frame{field.length / 2, field.width / 2, options.flip};
  SslGeometry geometry;
  geometry.valid = true;
  geometry.field_length = static_cast<std::int32_t>(std::lround(field.length));
  geometry.field_width = static_cast<std::int32_t>(std::lround(field.width));
  geometry.goal_width = static_cast<std::int32_t>(std::lround(field.goal_width));
  geometry.goal_depth = static_cast<std::int32_t>(std::lround(field.goal_depth));
  geometry.ball_radius = field.ball_radius;
  // Which simulated robot a (team, id) drives: only the challenge's controlled ones (the static
  // robots, a goalkeeper, stand).
  const auto robot_of = [&](shm::Team team, std::uint32_t id) -> std::ptrdiff_t {
    const auto& robots = sim.robots();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (robots[i].team == team && robots[i].id == id && !robots[i].is_static) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  };

  // grSim's robot status, per team: to where that team's commands come from, once they have.
  struct StatusOut {
    std::uint32_t from = 0;  // the commands' sender (host order), 0: none yet
    std::unique_ptr<UdpSender> to;
  };
  std::array<StatusOut, 2> status_out;
  std::vector<bool> contact(sim.robots().size(), false);
  // Each robot's kicks as its team's status last said them: a status says a robot kicked, flat or
  // chipped, when it has since.
  struct Said {
    std::uint32_t flat = 0, chip = 0;
  };
  std::vector<Said> said(sim.robots().size());
  const auto say_status = [&](shm::Team team) {
    StatusOut& out = status_out[team == shm::Team::yellow ? 1 : 0];
    if (!out.to) return;
    grsim::Robots_Status st;
    const auto& robots = sim.robots();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (robots[i].team != team || robots[i].is_static || !robots[i].present) continue;
      auto* r = st.add_robots_status();
      r->set_robot_id(static_cast<std::int32_t>(robots[i].id));
      r->set_infrared(contact[i]);
      r->set_flat_kick(robots[i].flat_kicks != said[i].flat);
      r->set_chip_kick(robots[i].chip_kicks != said[i].chip);
      said[i] = Said{robots[i].flat_kicks, robots[i].chip_kicks};
    }
    const std::string bytes = st.SerializeAsString();
    if (out.to->send(bytes.data(), bytes.size())) ++stats.status_sent;
  };

  // A robot command into the simulator: which robot (-1: none of the challenge's controlled ones,
  // counted), a global velocity turned into the robot's frame; a wheel-velocity command stops it.
  const auto apply = [&](const WireCommand& w, std::int64_t now) -> std::ptrdiff_t {
    const std::ptrdiff_t i = robot_of(w.team, w.id);
    if (i < 0) {
      ++stats.unknown_robots;
      return i;
    }
    shm::Command c = w.command;
    if (w.global) {
      const auto [s, co] = behaviours::portable::sincos(sim.robots()[static_cast<std::size_t>(i)].body.theta);
      const float gx = frame.sign() * w.command.vx;  // in the behaviour frame
      const float gy = frame.sign() * w.command.vy;
      c.vx = co * gx + s * gy;
      c.vy = -s * gx + co * gy;
    }
    c.robot = static_cast<std::uint16_t>(i);
    c.created_ns = now;
    sim.command(static_cast<std::size_t>(i), c);
    ++stats.robot_commands;
    return i;
  };

  // Placements (grSim's replacement, after the same packet's commands; the simulation protocol's
  // teleports), each carried out or refused: `refused` is told why (a code and what for a person)
  // of each refused, and the count of those carried out is returned. A robot put somewhere has its
  // command dropped (it stands until its next, as in grSim) and moves at the velocity placed. One
  // taken off (`turn_off`) is off the field, where it was placed or not, until a placement puts it
  // back.
  const auto on_field = [&](Vec p) {
    return p.x >= 0 && p.x <= field.length && p.y >= 0 && p.y <= field.width;  // false for NaN
  };
  const auto place_all = [&](const WirePlacements& placed,
                             const std::function<void(const char* code, const std::string& what, std::uint64_t n)>&
                                 refused) {
    std::uint64_t done = 0;
    if (placed.ball.given) {
      const Body& ball = sim.ball();
      const WireBallPlacement& b = placed.ball;
      const Vec p{b.x ? frame.x_of(*b.x) : ball.p.x, b.y ? frame.y_of(*b.y) : ball.p.y};
      if (on_field(p)) {
        sim.place_ball(p, Vec{b.vx ? frame.sign() * *b.vx : ball.v.x, b.vy ? frame.sign() * *b.vy : ball.v.y});
        if (b.safely) sim.clear_ball(kSafeClearance, kSafeCloseBy);
        ++done;
      } else {
        refused("OUTSIDE_FIELD", "the ball's placement is not on the field", 1);
      }
    }
    if (placed.robot_count > placed.robots.size()) {
      refused("TOO_MANY_ROBOTS",
              std::to_string(placed.robot_count - placed.robots.size()) + " robots placed beyond the first " +
                  std::to_string(placed.robots.size()) + ", which are all that are taken",
              placed.robot_count - placed.robots.size());
    }
    const auto& robots = sim.robots();
    for (std::size_t k = 0; k < std::min(placed.robot_count, placed.robots.size()); ++k) {
      const WireRobotPlacement& w = placed.robots[k];
      const std::string who = "robot " + std::to_string(w.id) + " of team " +
                              (!w.team ? "(none)" : *w.team == shm::Team::yellow ? "yellow" : "blue");
      const auto r = std::find_if(robots.begin(), robots.end(),
                                  [&](const SimRobot& s) { return w.team && s.team == *w.team && s.id == w.id; });
      if (r == robots.end()) {
        refused("INVALID_ROBOT_ID", who + " is not on the field", 1);
        continue;
      }
      if (w.turn_off) {  // off the field: where it was placed does not matter
        sim.take_off(static_cast<std::size_t>(r - robots.begin()));
        ++done;
        continue;
      }
      const Vec p{w.x ? frame.x_of(*w.x) : r->body.p.x, w.y ? frame.y_of(*w.y) : r->body.p.y};
      const float theta = w.theta ? frame.turned(*w.theta) : r->body.theta;
      if (!on_field(p)) {
        refused("OUTSIDE_FIELD", who + ": its placement is not on the field", 1);
        continue;
      }
      if (!std::isfinite(theta)) {
        refused("INVALID_ORIENTATION", who + ": its orientation is not a number", 1);
        continue;
      }
      sim.place_robot(static_cast<std::size_t>(r - robots.begin()), p, theta,
                      Vec{frame.sign() * w.vx, frame.sign() * w.vy}, w.omega);
      ++done;
    }
    return done;
  };

  std::array<unsigned char, 65536> datagram{};
  std::array<WireCommand, 32> taken{};
  std::vector<std::int64_t> next_geometry(8, 0);
  const auto end = static_cast<std::int64_t>(score.seconds * 1e9);
  const std::int64_t t0 = rt::monotonic_ns();
  std::int64_t next_progress = 10'000'000'000LL;
  std::int64_t next_stop_check = 0;
  RawDetection d;
  std::string why;
  while (sim.now_ns() < end) {
    const std::int64_t now = sim.now_ns();
    if (options.should_stop && now >= next_stop_check) {
      next_stop_check = now + 5'000'000;
      if (options.should_stop()) {
        score.stopped = true;
        score.seconds = static_cast<double>(now) * 1e-9;
        break;
      }
    }
    // The physics on the wall clock: wait for this step's time, taking what comes meanwhile.
    rt::sleep_until(t0 + now);
    for (;;) {
      const UdpReceiver::Datagram g = commands.receive(datagram.data(), datagram.size(), 0);
      if (!g.ready) break;
      ++stats.command_datagrams;
      WireCommands got;
      if (g.truncated || !decode_grsim_packet(std::span<const unsigned char>(datagram.data(), g.size), taken, got, why)) {
        ++stats.malformed;
        continue;
      }
      if (options.status_port != 0 && got.count > 0 && g.from != 0) {
        const bool yellow = taken[0].team == shm::Team::yellow;
        StatusOut& out = status_out[yellow ? 1 : 0];
        if (out.from != g.from) {
          in_addr a{};
          a.s_addr = htonl(g.from);
          char text[INET_ADDRSTRLEN] = "";
          ::inet_ntop(AF_INET, &a, text, sizeof text);
          out.to = std::make_unique<UdpSender>(
              UdpEndpoint{text, static_cast<std::uint16_t>(options.status_port + (yellow ? 1 : 0)), "0.0.0.0"});
          out.from = g.from;
        }
      }
      for (std::size_t k = 0; k < std::min(got.count, taken.size()); ++k) (void)apply(taken[k], now);
      stats.unknown_robots += got.count > taken.size() ? got.count - taken.size() : 0;
      if (got.replacement) {
        ++stats.replacements;
        (void)place_all(got.placed,
                        [&](const char*, const std::string&, std::uint64_t n) { stats.placements_refused += n; });
      }
    }
    for (std::size_t team = 0; team < ssl.size(); ++team) {
      if (!ssl[team]) continue;
      for (;;) {
        const UdpReceiver::Datagram g = ssl[team]->receive(datagram.data(), datagram.size(), 0);
        if (!g.ready) break;
        ++stats.ssl_datagrams;
        WireCommands got;
        sslsim::RobotControlResponse answer;
        if (g.truncated || !decode_ssl_sim_control(std::span<const unsigned char>(datagram.data(), g.size),
                                                   team == 1 ? shm::Team::yellow : shm::Team::blue, taken, got, why)) {
          ++stats.ssl_malformed;
          auto* e = answer.add_errors();
          e->set_code("MALFORMED_CONTROL");
          e->set_message(g.truncated ? "a datagram larger than 64 KiB" : why);
        }
        for (std::size_t k = 0; k < std::min(got.count, taken.size()); ++k) {
          const std::ptrdiff_t i = apply(taken[k], now);
          if (i < 0 || taken[k].unsupported) {
            auto* e = answer.add_errors();
            e->set_code(i < 0 ? "INVALID_ROBOT_ID" : "UNSUPPORTED_MOVE_COMMAND");
            e->set_message(i < 0 ? "robot " + std::to_string(taken[k].id) + " of team " +
                                       (team == 1 ? "yellow" : "blue") + " is not on the field"
                                 : "wheel velocities are not simulated: send local or global velocities");
            continue;
          }
          auto* f = answer.add_feedback();
          f->set_id(taken[k].id);
          f->set_dribbler_ball_contact(contact[static_cast<std::size_t>(i)]);
        }
        stats.unknown_robots += got.count > taken.size() ? got.count - taken.size() : 0;
        const std::string bytes = answer.SerializeAsString();
        if (ssl[team]->reply(g, bytes.data(), bytes.size())) ++stats.answers_sent;
      }
    }
    while (control) {
      const UdpReceiver::Datagram g = control->receive(datagram.data(), datagram.size(), 0);
      if (!g.ready) break;
      ++stats.control_datagrams;
      sslsim::SimulatorResponse answer;
      const auto error = [&](const char* code, const std::string& what) {
        auto* e = answer.add_errors();
        e->set_code(code);
        e->set_message(what);
      };
      WireControl got;
      if (g.truncated ||
          !decode_ssl_sim_command(std::span<const unsigned char>(datagram.data(), g.size), got, why)) {
        ++stats.control_malformed;
        error("MALFORMED_COMMAND", g.truncated ? "a datagram larger than 64 KiB" : why);
      } else {
        stats.teleports += place_all(got.placed, [&](const char* code, const std::string& what, std::uint64_t n) {
          stats.teleports_refused += n;
          error(code, what);
        });
        if (got.simulation_speed) {
          error("UNSUPPORTED_SIMULATION_SPEED", "the served world runs on the wall clock: its speed is not set");
        }
        if (got.config) {
          error("UNSUPPORTED_CONFIG", "the simulator's configuration is not simulated: the challenge's sets the world");
        }
      }
      const std::string bytes = answer.SerializeAsString();
      if (control->reply(g, bytes.data(), bytes.size())) ++stats.control_answers;
    }
    sim.step();
    scorer.tick();
    bool changed[2] = {false, false};
    for (std::size_t i = 0; i < contact.size(); ++i) {
      const SimRobot& r = sim.robots()[i];
      const bool now_in_front = r.present && ball_at_kicker(r, sim.ball());
      if (now_in_front == contact[i] && r.flat_kicks == said[i].flat && r.chip_kicks == said[i].chip) continue;
      contact[i] = now_in_front;
      changed[r.team == shm::Team::yellow ? 1 : 0] = true;
    }
    if (changed[0]) say_status(shm::Team::blue);
    if (changed[1]) say_status(shm::Team::yellow);
    while (sim.poll_vision(d)) {
      SslScene scene;
      scene.camera_id = d.camera;
      scene.frame_number = static_cast<std::uint32_t>(d.frame_number);
      scene.t_capture = static_cast<double>(d.capture_ns) * 1e-9;
      scene.t_sent = static_cast<double>(sim.now_ns()) * 1e-9;
      for (std::uint8_t k = 0; k < d.ball_count && k < d.balls.size(); ++k) scene.balls.push_back(frame.vision_object(d.balls[k]));
      for (std::uint8_t k = 0; k < d.blue_count && k < d.blue.size(); ++k) scene.blue.push_back(frame.vision_object(d.blue[k]));
      for (std::uint8_t k = 0; k < d.yellow_count && k < d.yellow.size(); ++k) {
        scene.yellow.push_back(frame.vision_object(d.yellow[k]));
      }
      if (d.camera >= next_geometry.size() || sim.now_ns() >= next_geometry[d.camera]) {
        scene.with_geometry = true;
        if (d.camera < next_geometry.size()) next_geometry[d.camera] = sim.now_ns() + kGeometryEveryNs;
      }
      scene.geometry = geometry;
      const std::string bytes = encode_ssl(scene);
      if (vision.send(bytes.data(), bytes.size())) {
        ++stats.vision_sent;
      } else {
        ++stats.vision_failed;
      }
    }
    if (options.progress && sim.now_ns() >= next_progress) {
      next_progress += 10'000'000'000LL;
      const double total = score.seconds;
      score.seconds = static_cast<double>(sim.now_ns()) * 1e-9;
      options.progress(score.seconds, score);
      score.seconds = total;
    }
  }
  return score;
}

}  // namespace archangel::drivers::sim
