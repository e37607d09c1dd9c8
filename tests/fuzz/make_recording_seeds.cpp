// Writes seed recordings for fuzz_recording: an empty one, one frame, three frames.
#include <cstdio>
#include <string>

#include <archangel/drivers/recording.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  using namespace archangel;
  for (int n : {0, 1, 3}) {
    drivers::RecordingWriter w(std::string(argv[1]) + "/seed" + std::to_string(n) + ".rec");
    for (int i = 0; i < n; ++i) {
      shm::WorldFrame f;
      f.frame_number = static_cast<std::uint64_t>(i);
      f.ball.found = 1;
      f.ball.x = 100.0F * static_cast<float>(i);
      if (!w.write(f)) return 1;
    }
    if (!w.close()) return 1;
  }
  return 0;
}
