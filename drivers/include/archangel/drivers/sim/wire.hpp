#pragma once
// The field simulator behind grSim's protocol and the SSL simulation protocol (`archangel sim
// --serve`): a challenge's world
// stepped on the wall clock, its cameras' frames sent as SSL-Vision datagrams (detection, and
// geometry with each camera's first frame and then once a second), and its robots driven by the
// grSim_Packet commands that come to a UDP port, or by the SSL simulation protocol's RobotControl
// (the ER-Force simulator's) on a team's port. So a control PC's own configuration
// (config/control-pc.xml: `archangel run`, or `archangel vision` and the daemon) runs closed-loop
// on real UDP, without grSim, and the challenge scores what it did.
//
// The vision frame is SSL-Vision's: the origin at the field's centre, mm, the geometry the
// behaviour field's own size, so that a daemon fitting its scale (<vision scale="0">) fits 1.
// SSL-Vision has no obstacles: the challenge's obstacles and treasures are not sent. A robot keeps
// its last command until the next (as grSim's do). grSim's robot status (Robots_Status: a robot
// touching the ball, its infrared) goes to the address the commands come from when it changes; its
// kick flags stay false. Not for a real-time thread: protobuf allocates.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/drivers/udp.hpp>

namespace archangel::drivers::sim {

struct WireOptions {
  UdpEndpoint vision{"127.0.0.1", 10020, "0.0.0.0"};  // where the SSL-Vision datagrams go
  std::uint16_t commands_port = 20011;                // where grSim_Packet commands come (0: any free port)
  // Where grSim's robot status goes, as grSim sends it: to the address the commands come from, at
  // this port for the blue team and the next for yellow (grSim's 30011, 30012); 0: not sent.
  std::uint16_t status_port = 30011;
  // Where the SSL simulation protocol's RobotControl comes: this port for the blue team and the next
  // for yellow (the ER-Force simulator's 10301, 10302); each is answered from its port with a
  // RobotControlResponse (the robots' ball contact, an error for a robot that is not there). 0: none.
  std::uint16_t ssl_port = 10301;
  double seconds = 0;                                 // 0: the challenge's own duration
  // Called every 10 s of the run with the score so far.
  std::function<void(double seconds, const Score&)> progress;
  // Asked every few ms; true ends the run there (SIGINT): `stopped` says so.
  std::function<bool()> should_stop;
  // Called once the sockets are open, with the port commands come to (tests: a free port).
  std::function<void(std::uint16_t commands_port)> listening;
};

// What came and went on the wire.
struct WireStats {
  std::uint64_t vision_sent = 0;         // SSL-Vision datagrams sent
  std::uint64_t vision_failed = 0;       // refused by the system (no route, a full buffer)
  std::uint64_t command_datagrams = 0;   // datagrams on the commands port
  std::uint64_t malformed = 0;           // of them, not a grSim_Packet with its required fields
  std::uint64_t robot_commands = 0;      // robot commands taken
  std::uint64_t unknown_robots = 0;      // commands for a robot the challenge has not, or one that stands
  std::uint64_t replacements = 0;        // grSim_Replacement packets (not carried out: counted)
  std::uint64_t status_sent = 0;         // Robots_Status datagrams sent (a robot's ball contact changed)
  std::uint64_t ssl_datagrams = 0;       // datagrams on the SSL simulation protocol's ports
  std::uint64_t ssl_malformed = 0;       // of them, not a RobotControl
  std::uint64_t answers_sent = 0;        // RobotControlResponse datagrams sent
  [[nodiscard]] std::string summary() const;
};

// One robot command from the wire as the simulator takes it: velocities in mm/s and rad/s (the
// protocols' m/s), in the robot's frame (or, `global`, the field's: the simulator turns them into
// the robot's), a kick by its type and speed, the dribbler on or off.
struct WireCommand {
  shm::Team team = shm::Team::blue;
  std::uint32_t id = 0;
  shm::Command command;
  bool global = false;       // SSL simulation protocol: MoveGlobalVelocity
  bool unsupported = false;  // SSL simulation protocol: wheel velocities, which are not simulated
};
// What a datagram holds: its robot commands (at most `out.size()` kept, all counted in `count`) and
// whether it carried a replacement (grSim).
struct WireCommands {
  std::size_t count = 0;
  bool replacement = false;
};
// A datagram on grSim's command port: body velocities (veltangent, velnormal, velangular), a kick
// when kickspeedx or kickspeedz is above 0 (flat, or chip with a lift), the spinner. False when it is
// not a grSim_Packet (`why` says what is wrong).
[[nodiscard]] bool decode_grsim_packet(std::span<const unsigned char> bytes, std::span<WireCommand> out,
                                       WireCommands& got, std::string& why);
// A datagram on a team's port of the SSL simulation protocol (RobotControl): local or global
// velocities, kick_speed with kick_angle (degrees; above 0 a chip), dribbler_speed. False when it
// is not a RobotControl (`why` says what is wrong).
[[nodiscard]] bool decode_ssl_sim_control(std::span<const unsigned char> bytes, shm::Team team,
                                          std::span<WireCommand> out, WireCommands& got, std::string& why);

// Runs the challenge of `cfg` (it must hold a <challenge>) in real time behind the wire, until its
// time or should_stop. Throws std::runtime_error when a socket cannot be opened (the port is taken).
[[nodiscard]] Score serve_challenge(const config::SystemConfig& cfg, const WireOptions& options, WireStats& stats);

}  // namespace archangel::drivers::sim
