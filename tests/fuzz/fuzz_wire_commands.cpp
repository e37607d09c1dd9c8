// Fuzz target: what `archangel sim --serve` reads from the wire, held to protobuf's parser of the
// same bytes: grSim_Packet on grSim's command port (decode_grsim_packet), RobotControl on a team's port
// of the SSL simulation protocol (decode_ssl_sim_control) and SimulatorCommand on its control port
// (decode_ssl_sim_command), by the first byte modulo 3 (0, 1, 2). Each takes exactly
// what parses as its message with its required fields, counts every robot command, keeps no more
// than its room, and what it keeps is a command the simulator can carry out (finite velocities, a
// kick only with a speed above 0); placements (grSim's replacement, the protocol's teleports) are all
// counted, each coordinate where given, and what is kept is finite or NaN for the simulator to refuse.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <archangel/drivers/sim/wire.hpp>

#include "grsim_packet.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"

using namespace archangel;

namespace {

// What both decoders keep must be something the simulator can carry out.
void check_kept(const drivers::sim::WireCommand& c) {
  if (!std::isfinite(c.command.vx) || !std::isfinite(c.command.vy) || !std::isfinite(c.command.omega) ||
      !std::isfinite(c.command.kick_speed) || c.command.kick_speed < 0) {
    std::abort();
  }
  if ((c.command.kick != shm::KickCommand::none) != (c.command.kick_speed > 0)) std::abort();
}

// A ball's placement: each coordinate exactly where given, its velocity finite.
template <typename Ball>
void check_ball(const drivers::sim::WireBallPlacement& got, bool given, const Ball& b) {
  if (got.given != given) std::abort();
  if (!given) return;
  if (got.x.has_value() != b.has_x() || got.y.has_value() != b.has_y() || got.vx.has_value() != b.has_vx() ||
      got.vy.has_value() != b.has_vy()) {
    std::abort();
  }
  if (!std::isfinite(got.vx.value_or(0)) || !std::isfinite(got.vy.value_or(0))) std::abort();
}

// A robot's placement: an orientation a number in [-pi, pi] or NaN (refused), a position finite
// or NaN (refused), a velocity finite.
void check_robot(const drivers::sim::WireRobotPlacement& w) {
  if (w.theta && std::isfinite(*w.theta) && std::fabs(*w.theta) > 3.1416F) std::abort();
  if ((w.x && std::isinf(*w.x)) || (w.y && std::isinf(*w.y))) std::abort();
  if (!std::isfinite(w.vx) || !std::isfinite(w.vy) || !std::isfinite(w.omega)) std::abort();
}

// The simulation protocol's control port: every teleport counted, those kept for their id and the
// team named, what is asked that is not simulated told.
void ssl_sim_command(const std::uint8_t* data, std::size_t size) {
  drivers::sim::WireControl got;
  std::string why;
  const bool ok = drivers::sim::decode_ssl_sim_command({data, size}, got, why);
  archangel::sslsim::SimulatorCommand theirs;
  if (ok != (theirs.ParsePartialFromArray(data, static_cast<int>(size)) && theirs.IsInitialized())) std::abort();
  if (!ok) {
    if (why.empty()) std::abort();
    return;
  }
  const auto& c = theirs.control();
  if (got.config != theirs.has_config() || got.simulation_speed != c.has_simulation_speed()) std::abort();
  check_ball(got.placed.ball, c.has_teleport_ball(), c.teleport_ball());
  if (got.placed.ball.safely != c.teleport_ball().teleport_safely()) std::abort();
  if (got.placed.robot_count != static_cast<std::size_t>(c.teleport_robot_size())) std::abort();
  for (std::size_t i = 0; i < got.placed.robot_count && i < got.placed.robots.size(); ++i) {
    const auto& w = got.placed.robots[i];
    const auto& t = c.teleport_robot(static_cast<int>(i));
    if (w.id != t.id().id()) std::abort();
    const bool named = t.id().team() == archangel::sslsim::BLUE || t.id().team() == archangel::sslsim::YELLOW;
    if (w.team.has_value() != named) std::abort();
    if (w.x.has_value() != t.has_x() || w.y.has_value() != t.has_y() || w.theta.has_value() != t.has_orientation()) {
      std::abort();
    }
    check_robot(w);
    if (w.turn_off != (t.has_present() && !t.present())) std::abort();
  }
}

void ssl_sim_control(const std::uint8_t* data, std::size_t size) {
  std::array<drivers::sim::WireCommand, 4> kept{};
  drivers::sim::WireCommands got;
  std::string why;
  const bool ok = drivers::sim::decode_ssl_sim_control({data, size}, shm::Team::yellow, kept, got, why);
  archangel::sslsim::RobotControl theirs;
  if (ok != (theirs.ParsePartialFromArray(data, static_cast<int>(size)) && theirs.IsInitialized())) std::abort();
  if (!ok) {
    if (why.empty()) std::abort();
    return;
  }
  if (got.count != static_cast<std::size_t>(theirs.robot_commands_size()) || got.replacement) std::abort();
  for (std::size_t i = 0; i < got.count && i < kept.size(); ++i) {
    const auto& c = kept[i];
    const auto& t = theirs.robot_commands(static_cast<int>(i));
    if (c.id != t.id() || c.team != shm::Team::yellow) std::abort();
    check_kept(c);
    if (c.global != t.move_command().has_global_velocity()) std::abort();
    if (c.unsupported != t.move_command().has_wheel_velocity()) std::abort();
    if (c.unsupported && c.command.kind != shm::CommandKind::stop) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if (data[0] % 3 == 1) {
    ssl_sim_control(data + 1, size - 1);
    return 0;
  }
  if (data[0] % 3 == 2) {
    ssl_sim_command(data + 1, size - 1);
    return 0;
  }
  ++data;
  --size;
  std::array<drivers::sim::WireCommand, 4> kept{};
  drivers::sim::WireCommands got;
  std::string why;
  const bool ok = drivers::sim::decode_grsim_packet({data, size}, kept, got, why);
  archangel::grsim::grSim_Packet theirs;
  const bool parsed = (theirs.ParsePartialFromArray(data, static_cast<int>(size)) && theirs.IsInitialized());
  if (ok != parsed) std::abort();
  if (!ok) {
    if (why.empty()) std::abort();
    return 0;
  }
  if (got.replacement != theirs.has_replacement()) std::abort();
  // A replacement's placements: the ball's coordinates exactly where given, its velocity finite;
  // every robot's counted, those kept for their team and id, a direction a number or NaN in
  // [-pi, pi].
  const auto& r = theirs.replacement();
  check_ball(got.placed.ball, r.has_ball(), r.ball());
  if (got.placed.ball.safely) std::abort();  // grSim's replacement has no teleport_safely
  if (got.placed.robot_count != static_cast<std::size_t>(r.robots_size())) std::abort();
  for (std::size_t i = 0; i < got.placed.robot_count && i < got.placed.robots.size(); ++i) {
    const auto& w = got.placed.robots[i];
    const auto& t = r.robots(static_cast<int>(i));
    if (w.id != t.id() || w.team != (t.yellowteam() ? shm::Team::yellow : shm::Team::blue)) std::abort();
    if (!w.x || !w.y || !w.theta) std::abort();  // grSim gives each
    check_robot(w);
    if (w.vx != 0 || w.vy != 0 || w.omega != 0) std::abort();  // at rest
    if (w.turn_off != (t.has_turnon() && !t.turnon())) std::abort();
  }
  const int commands = theirs.has_commands() ? theirs.commands().robot_commands_size() : 0;
  if (got.count != static_cast<std::size_t>(commands)) std::abort();
  for (std::size_t i = 0; i < got.count && i < kept.size(); ++i) {
    const auto& c = kept[i];
    const auto& t = theirs.commands().robot_commands(static_cast<int>(i));
    if (c.id != t.id()) std::abort();
    if (c.team != (theirs.commands().isteamyellow() ? shm::Team::yellow : shm::Team::blue)) std::abort();
    check_kept(c);
    if (c.command.kind != shm::CommandKind::velocity || c.global || c.unsupported) std::abort();
  }
  return 0;
}
