// Writes a seed corpus for fuzz_sim_answer: answers as a simulator sends them (feedback for a team's
// robots, with and without the ball; errors with a code and a message; the custom feedback), built
// with protobuf; grSim's robot status for a team; and what a served simulator reads (fuzz_wire_commands).
#include <cstdio>
#include <fstream>
#include <string>

#include "grsim_packet.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_answer_seeds DIR\n");
    return 2;
  }
  int n = 0;
  const auto write = [&](const archangel::sslsim::RobotControlResponse& r) {
    std::ofstream(std::string(argv[1]) + "/seed-" + std::to_string(n++) + ".bin", std::ios::binary)
        << r.SerializeAsString();
  };
  archangel::sslsim::RobotControlResponse r;
  write(r);
  for (std::uint32_t id = 0; id < 8; ++id) {
    auto* f = r.add_feedback();
    f->set_id(id);
    f->set_dribbler_ball_contact(id % 3 == 1);
    if (id == 5) f->set_custom(std::string("\x0a\x05type/\x12\x02\x08\x01", 11));
    write(r);
  }
  auto* e = r.add_errors();
  e->set_code("INVALID_ROBOT_ID");
  e->set_message("robot 9 of team blue is not on the field");
  write(r);
  r.add_errors()->set_code("SECOND");
  write(r);
  r.clear_feedback();
  write(r);
  archangel::grsim::Robots_Status status;
  for (std::int32_t id = 0; id < 6; ++id) {
    auto* st = status.add_robots_status();
    st->set_robot_id(id);
    st->set_infrared(id % 2 == 0);
    st->set_flat_kick(id == 1);
    st->set_chip_kick(id == 4);
    std::ofstream(std::string(argv[1]) + "/status-" + std::to_string(id) + ".bin", std::ios::binary)
        << status.SerializeAsString();
  }
  // What a control PC sends a served simulator (fuzz_wire_commands: a first byte of 0, then a
  // grSim_Packet; of 1, then a RobotControl; of 2, then a SimulatorCommand): a team's robot commands, moving, kicking flat and
  // chipping, and a replacement of the ball and a robot; the same over the SSL simulation protocol, with a global velocity
  // and wheel velocities.
  const auto wire = [&](const std::string& name, char which, const std::string& bytes) {
    std::ofstream(std::string(argv[1]) + "/" + name + ".bin", std::ios::binary) << which << bytes;
  };
  archangel::grsim::grSim_Packet packet;
  auto* commands = packet.mutable_commands();
  commands->set_timestamp(12.5);
  commands->set_isteamyellow(false);
  for (std::uint32_t id = 0; id < 3; ++id) {
    auto* c = commands->add_robot_commands();
    c->set_id(id);
    c->set_kickspeedx(id == 1 ? 4.0F : 0.0F);
    c->set_kickspeedz(id == 2 ? 2.0F : 0.0F);
    c->set_veltangent(0.8F);
    c->set_velnormal(-0.2F);
    c->set_velangular(1.5F);
    c->set_spinner(id == 0);
    c->set_wheelsspeed(false);
    wire("packet-" + std::to_string(id), '\0', packet.SerializeAsString());
  }
  auto* ball = packet.mutable_replacement()->mutable_ball();
  ball->set_x(0.5);
  ball->set_y(-0.25);
  ball->set_vx(1.0);
  auto* placed = packet.mutable_replacement()->add_robots();
  placed->set_x(-1.0);
  placed->set_y(0.3);
  placed->set_dir(135);
  placed->set_id(1);
  placed->set_yellowteam(true);
  placed->set_turnon(true);
  wire("packet-replacement", '\0', packet.SerializeAsString());
  archangel::sslsim::RobotControl control;
  for (std::uint32_t id = 0; id < 3; ++id) {
    auto* c = control.add_robot_commands();
    c->set_id(id);
    auto* move = c->mutable_move_command();
    if (id == 0) {
      auto* v = move->mutable_local_velocity();
      v->set_forward(0.8F);
      v->set_left(-0.2F);
      v->set_angular(1.5F);
      c->set_kick_speed(4.0F);
    } else if (id == 1) {
      auto* v = move->mutable_global_velocity();
      v->set_x(0.3F);
      v->set_y(0.4F);
      v->set_angular(-1.0F);
      c->set_kick_speed(2.0F);
      c->set_kick_angle(45.0F);
    } else {
      auto* w = move->mutable_wheel_velocity();
      w->set_front_right(1);
      w->set_back_right(1);
      w->set_back_left(1);
      w->set_front_left(1);
      c->set_dribbler_speed(100.0F);
    }
    wire("control-" + std::to_string(id), '\1', control.SerializeAsString());
  }
  // The control port's SimulatorCommand: the ball's teleport, a robot's of each team (one with a
  // velocity, one taken off the field), a simulation speed; and a configuration.
  archangel::sslsim::SimulatorCommand command;
  auto* teleport_ball = command.mutable_control()->mutable_teleport_ball();
  teleport_ball->set_x(0.2F);
  teleport_ball->set_vy(-1.0F);
  auto* blue = command.mutable_control()->add_teleport_robot();
  blue->mutable_id()->set_id(2);
  blue->mutable_id()->set_team(archangel::sslsim::BLUE);
  blue->set_x(-0.5F);
  blue->set_y(0.1F);
  blue->set_orientation(1.0F);
  blue->set_v_x(0.5F);
  auto* yellow = command.mutable_control()->add_teleport_robot();
  yellow->mutable_id()->set_id(1);
  yellow->mutable_id()->set_team(archangel::sslsim::YELLOW);
  yellow->set_present(false);
  command.mutable_control()->set_simulation_speed(1.0F);
  wire("simulator-command", '\2', command.SerializeAsString());
  archangel::sslsim::SimulatorCommand config;
  config.mutable_config();
  wire("simulator-config", '\2', config.SerializeAsString());
  return 0;
}
