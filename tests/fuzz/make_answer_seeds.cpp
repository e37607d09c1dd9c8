// Writes a seed corpus for fuzz_sim_answer: answers as a simulator sends them (feedback for a team's
// robots, with and without the ball; errors with a code and a message; the custom feedback), built
// with protobuf.
#include <cstdio>
#include <fstream>
#include <string>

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
  return 0;
}
