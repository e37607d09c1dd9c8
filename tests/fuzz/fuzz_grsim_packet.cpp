// Fuzz target: what `archangel sim --serve` reads on grSim's command port (decode_grsim_packet),
// held to protobuf's parser of the same bytes: it takes exactly what parses as a grSim_Packet with
// its required fields, counts every robot command, keeps no more than its room, and what it keeps
// is a command the simulator can carry out (finite velocities, a kick only with a speed above 0).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <archangel/drivers/sim/wire.hpp>

#include "grsim_packet.pb.h"

using namespace archangel;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::array<drivers::sim::GrSimRobotCommand, 4> kept{};
  drivers::sim::GrSimPacketCommands got;
  std::string why;
  const bool ok = drivers::sim::decode_grsim_packet({data, size}, kept, got, why);
  archangel::grsim::grSim_Packet theirs;
  const bool parsed = theirs.ParseFromArray(data, static_cast<int>(size));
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
    if (!std::isfinite(c.command.vx) || !std::isfinite(c.command.vy) || !std::isfinite(c.command.omega) ||
        !std::isfinite(c.command.kick_speed) || c.command.kick_speed < 0) {
      std::abort();
    }
    if ((c.command.kick != shm::KickCommand::none) != (c.command.kick_speed > 0)) std::abort();
    if (c.command.kind != shm::CommandKind::velocity) std::abort();
  }
  return 0;
}
