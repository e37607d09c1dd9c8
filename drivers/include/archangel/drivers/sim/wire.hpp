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
// behaviour field's own size, so that a daemon fitting its scale (<vision scale="0">) fits 1;
// turned half round with `flip`, for a daemon that attacks towards -x.
// SSL-Vision has no obstacles: the challenge's obstacles and treasures are not sent. A robot keeps
// its last command until the next (as grSim's do). grSim's replacements are carried out: the ball
// put where it says (a coordinate it leaves out keeps the ball's own, as grSim does), a robot put
// there at rest, turned as it says, its command dropped, or taken off the field (`turnon` false: no
// camera sees it and nothing touches it) until one puts it back; and so are the SSL simulation
// protocol's teleports (SimulatorCommand, on its control port), each datagram answered with what
// was refused. grSim's robot status (Robots_Status: a robot touching the ball, its infrared, and
// whether it kicked, flat or chipped) goes to the address the commands come from when it changes.
// Not for a real-time thread: protobuf allocates.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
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
  // Where the SSL simulation protocol's SimulatorCommand comes (its 10300): the ball's and the
  // robots' teleports, each datagram answered from its port with a SimulatorResponse (an error for
  // each teleport refused, and for a simulation speed or configuration, which are not simulated).
  // 0: none.
  std::uint16_t control_port = 10300;
  // The vision frame turned half round: the behaviour frame's +x (the goal the challenge attacks)
  // is SSL-Vision's -x, for a configuration with <vision flip="true">. Positions, orientations and
  // velocities on the wire (the vision, placements, global velocities) are in that frame.
  bool flip = false;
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
  std::uint64_t replacements = 0;        // grSim_Replacement packets carried out
  std::uint64_t placements_refused = 0;  // of their placements, for a robot not on the field or to a point
                                         // off the field (or not a number)
  std::uint64_t status_sent = 0;         // Robots_Status datagrams sent (a robot's ball contact changed, or it kicked)
  std::uint64_t ssl_datagrams = 0;       // datagrams on the SSL simulation protocol's ports
  std::uint64_t ssl_malformed = 0;       // of them, not a RobotControl
  std::uint64_t answers_sent = 0;        // RobotControlResponse datagrams sent
  std::uint64_t control_datagrams = 0;   // datagrams on the simulation protocol's control port
  std::uint64_t control_malformed = 0;   // of them, not a SimulatorCommand
  std::uint64_t teleports = 0;           // teleports carried out (a ball's or a robot's)
  std::uint64_t teleports_refused = 0;   // for a robot the challenge has not, or to a point off the field
  std::uint64_t control_answers = 0;     // SimulatorResponse datagrams sent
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
// Placements: grSim's replacement, or the SSL simulation protocol's teleports, in the vision
// frame (mm, rad; mm/s, rad/s). The ball's: each coordinate and velocity only when given (the
// ball keeps its own of the others). A robot's: where and how turned, each only when given (grSim
// gives all; its `dir`, degrees, as rad), and the velocity it is put at (grSim: at rest; the
// simulation protocol: what it gives, else 0); `team` none when the teleport names none;
// `turn_off` when it says so (grSim's `turnon`, the protocol's `present`, false).
struct WireBallPlacement {
  bool given = false;
  std::optional<float> x, y, vx, vy;
  bool safely = false;  // the simulation protocol's `teleport_safely`: the robots there moved out of the way
};
struct WireRobotPlacement {
  std::optional<shm::Team> team;
  std::uint32_t id = 0;
  std::optional<float> x, y, theta;
  float vx = 0;
  float vy = 0;
  float omega = 0;
  bool turn_off = false;
};
// The ball's placement and at most `robots.size()` robots' (all counted in `robot_count`).
struct WirePlacements {
  WireBallPlacement ball;
  std::array<WireRobotPlacement, 2 * capacity::kRobotsPerTeam> robots{};
  std::size_t robot_count = 0;
};
// What a datagram holds: its robot commands (at most `out.size()` kept, all counted in `count`) and
// whether it carried a replacement (grSim), with its placements.
struct WireCommands {
  std::size_t count = 0;
  bool replacement = false;
  WirePlacements placed;
};
// What a SimulatorCommand holds (the SSL simulation protocol's control port): its teleports, and
// whether it asks for what is not simulated (a simulation speed, a configuration).
struct WireControl {
  WirePlacements placed;
  bool simulation_speed = false;
  bool config = false;
};
// A datagram on grSim's command port: body velocities (veltangent, velnormal, velangular), a kick
// when kickspeedx or kickspeedz is above 0 (flat, or chip with a lift), the spinner; and its
// replacement's placements (a position or direction that is not a number is kept as it is, for the
// simulator to refuse; a ball's velocity is kept finite). False when it is not a grSim_Packet
// (`why` says what is wrong).
[[nodiscard]] bool decode_grsim_packet(std::span<const unsigned char> bytes, std::span<WireCommand> out,
                                       WireCommands& got, std::string& why);
// A datagram on a team's port of the SSL simulation protocol (RobotControl): local or global
// velocities, kick_speed with kick_angle (degrees; above 0 a chip), dribbler_speed. False when it
// is not a RobotControl (`why` says what is wrong).
[[nodiscard]] bool decode_ssl_sim_control(std::span<const unsigned char> bytes, shm::Team team,
                                          std::span<WireCommand> out, WireCommands& got, std::string& why);
// A datagram on the SSL simulation protocol's control port (SimulatorCommand): teleport_ball and
// teleport_robot as placements (a position that is not a number kept for the simulator to refuse,
// velocities kept finite), and whether it asks for a simulation speed or a configuration. False
// when it is not a SimulatorCommand (`why` says what is wrong).
[[nodiscard]] bool decode_ssl_sim_command(std::span<const unsigned char> bytes, WireControl& got, std::string& why);

// Runs the challenge of `cfg` (it must hold a <challenge>) in real time behind the wire, until its
// time or should_stop. Throws std::runtime_error when a socket cannot be opened (the port is taken).
[[nodiscard]] Score serve_challenge(const config::SystemConfig& cfg, const WireOptions& options, WireStats& stats);

}  // namespace archangel::drivers::sim
