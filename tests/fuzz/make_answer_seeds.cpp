// Writes a seed corpus for fuzz_sim_answer: answers as a simulator sends them (feedback for a team's
// robots, with and without the ball; errors with a code and a message; the custom feedback), built
// with protobuf; and grSim's robot status for a team.
#include <cstdio>
#include <fstream>
#include <string>

#include "grsim_packet.pb.h"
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
  return 0;
}
