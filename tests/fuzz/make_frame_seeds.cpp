// Writes seeds for fuzz_world_frames: frames the controller saw in the simulator, in runs of a
// few consecutive cycles, for each scenario the target replays (its mode byte first: 0, the
// frames' own capture times).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  using namespace archangel;
  const std::string source = argv[1];
  const std::string out = argv[2];
  for (const char* name : {"goal_scoring", "obstacle_run", "treasure_hunt_tank"}) {
    config::Diagnostics d;
    auto cfg = config::load_config(source + "/config/challenges/" + name + ".xml", d);
    if (!cfg) return 1;
    const auto table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, d), d, {});
    if (!table) return 1;
    std::vector<shm::WorldFrame> frames;
    drivers::sim::RunOptions o;
    o.seconds = 12;
    o.on_cycle = [&](double, const shm::WorldFrame& f, const rt::Controller&, const drivers::sim::Simulator&) {
      frames.push_back(f);
    };
    (void)drivers::sim::run_challenge(*cfg, *table, o);
    // Four runs of four cycles, spread over the run (start, driving, at the ball or an obstacle).
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t first = (frames.size() - 4) * k / 3;
      std::ofstream f(out + "/" + name + "_" + std::to_string(k) + ".frames", std::ios::binary);
      f.put(0);
      f.write(reinterpret_cast<const char*>(&frames[first]), static_cast<std::streamsize>(4 * sizeof(shm::WorldFrame)));
      if (!f) return 1;
    }
  }
  return 0;
}
