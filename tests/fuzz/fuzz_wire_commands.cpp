// Fuzz target: what `archangel sim --serve` reads from the wire, held to protobuf's parser of the
// same bytes: grSim_Packet on grSim's command port (decode_grsim_packet) and RobotControl on a port of
// the SSL simulation protocol (decode_ssl_sim_control), by the first byte's low bit. Each takes exactly
// what parses as its message with its required fields, counts every robot command, keeps no more
// than its room, and what it keeps is a command the simulator can carry out (finite velocities, a
// kick only with a speed above 0).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <archangel/drivers/sim/wire.hpp>

#include "grsim_packet.pb.h"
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
  if ((data[0] & 1U) != 0) {
    ssl_sim_control(data + 1, size - 1);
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
