// Writes seed recordings for fuzz_recording: world frames (an empty one, one frame, three frames;
// and two frames with the origin `archangel record` writes) and control cycles (none, with an
// origin that says only the behaviours; four cycles of two robots, some carrying a frame, with
// candidates, drawing and a mark, and a whole origin).
#include <cstdio>
#include <string>

#include <archangel/drivers/recording.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  using namespace archangel;
  const std::string dir = argv[1];
  for (int n : {0, 1, 3}) {
    drivers::RecordingWriter w(dir + "/seed" + std::to_string(n) + ".rec");
    for (int i = 0; i < n; ++i) {
      shm::WorldFrame f;
      f.frame_number = static_cast<std::uint64_t>(i);
      f.ball.found = 1;
      f.ball.x = 100.0F * static_cast<float>(i);
      if (!w.write(f)) return 1;
    }
    if (!w.close()) return 1;
  }
  {
    drivers::RecordingOrigin origin;
    origin.recorder = "archangel record";
    origin.version = "0.1.0";
    origin.started = "2026-12-17T01:00:00Z";
    origin.host = "control-pc";
    drivers::RecordingWriter w(dir + "/frames-origin.rec", origin);
    for (int i = 0; i < 2; ++i) {
      shm::WorldFrame f;
      f.frame_number = static_cast<std::uint64_t>(i);
      if (!w.write(f)) return 1;
    }
    if (!w.close()) return 1;
  }
  for (int n : {0, 4}) {
    drivers::RecordingOrigin origin;
    origin.behaviours_hash = 0x5eed0000 + static_cast<std::uint64_t>(n);
    if (n > 0) {  // one seed says all it can, the other nothing
      origin.configuration = "config/challenges/goal_scoring.xml";
      origin.configuration_hash = 0xc0f16000;
      origin.recorder = "archangel sim --challenge goal_scoring --seed 1";
      origin.version = "0.1.0";
      origin.started = "2026-12-16T22:00:00Z";
      origin.host = "control-pc";
    }
    drivers::RecordingWriter w(dir + "/cycles" + std::to_string(n) + ".rec", {"striker", "keeper"}, origin);
    rt::CycleReport r;
    shm::WorldFrame f;
    for (int i = 0; i < n; ++i) {
      r.header.cycle = static_cast<std::uint64_t>(i + 1);
      r.header.wake_ns = 10'000'000LL * (i + 1);
      r.header.robot_count = 2;
      r.header.have_frame = i > 0 ? 1 : 0;
      r.header.frame_attached = i == 1 || i == 3 ? 1 : 0;
      f.frame_number = static_cast<std::uint64_t>(i);
      f.ball.found = 1;
      f.ball.x = 100.0F * static_cast<float>(i);
      for (auto& robot : r.robots) {
        auto& d = robot.decision;
        d.path_length = 2;
        d.path[0] = 0;
        d.path[1] = 1;
        d.state[0] = d.state[1] = behaviours::kNoIndex;
        d.candidate_count = 2;
        d.candidates[0] = {1, 1, 0.5F, 0.75F};
        d.candidates[1] = {2, 1, 0.0F, 0.0F};
        d.draw_count = 1;
        d.marked_count = i == 2 ? 1 : 0;
        d.marked[0] = 7;
        robot.command.sequence = static_cast<std::uint64_t>(i + 1);
        robot.command.kind = shm::CommandKind::velocity;
        robot.command.vx = 100;
      }
      if (!w.write(r, r.header.frame_attached != 0 ? &f : nullptr)) return 1;
    }
    if (!w.close()) return 1;
  }
  return 0;
}
