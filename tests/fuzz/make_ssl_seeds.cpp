// Writes a seed corpus for fuzz_ssl_packet: detections and geometry as ssl-vision and grSim send
// them (several cameras, both teams, many balls), built with the project's encoder.
#include <cstdio>
#include <fstream>
#include <string>

#include <archangel/drivers/ssl_vision.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_ssl_seeds DIR\n");
    return 2;
  }
  using namespace archangel::drivers;
  int n = 0;
  const auto write = [&](const SslScene& s) {
    std::ofstream(std::string(argv[1]) + "/seed-" + std::to_string(n++) + ".bin", std::ios::binary) << encode_ssl(s);
  };
  for (std::uint32_t cam = 0; cam < 4; ++cam) {
    SslScene s;
    s.camera_id = cam;
    s.frame_number = 100 + cam;
    s.t_capture = 12.5;
    s.t_sent = 12.503;
    s.balls.push_back({0, 100.0F * static_cast<float>(cam), -200, 0, 0.95F});
    for (std::uint32_t id = 0; id < 6; ++id) {
      s.blue.push_back({id, -3000.0F + 500.0F * static_cast<float>(id), 1000, 0.3F, 1});
      s.yellow.push_back({id, 3000.0F - 500.0F * static_cast<float>(id), -1000, 2.9F, 1});
    }
    s.with_geometry = cam == 0;
    s.geometry.field_length = 12000;
    s.geometry.field_width = 9000;
    s.geometry.goal_width = 1800;
    s.geometry.goal_depth = 180;
    s.geometry.boundary_width = 300;
    s.geometry.ball_radius = 21.5F;
    write(s);
  }
  SslScene empty;
  write(empty);
  return 0;
}
