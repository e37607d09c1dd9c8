#pragma once
// World frames as the controller saw them in a simulated challenge, with their cycle times: the
// realistic inputs the engine benchmarks and the hand-written baseline's equivalence test replay.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>

namespace archangel::bench {

struct Recorded {
  config::SystemConfig cfg;
  behaviours::Table table;
  std::vector<shm::WorldFrame> frames;
  std::vector<std::int64_t> times;
};

inline Recorded record(const std::string& source_dir, const std::string& challenge, double seconds, std::uint64_t seed = 1) {
  Recorded r;
  config::Diagnostics diags;
  auto cfg = config::load_config(source_dir + "/config/challenges/" + challenge + ".xml", diags);
  if (!cfg) throw std::runtime_error("cannot load challenge " + challenge);
  cfg->simulation.seed = seed;
  r.cfg = *cfg;
  auto table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, diags), diags);
  if (!table) throw std::runtime_error("behaviours of " + challenge + " do not compile");
  r.table = *table;
  drivers::sim::RunOptions o;
  o.seconds = seconds;
  o.on_cycle = [&](double t, const shm::WorldFrame& f, const rt::Controller&, const drivers::sim::Simulator&) {
    r.frames.push_back(f);
    r.times.push_back(static_cast<std::int64_t>(t * 1e9 + 0.5));
  };
  (void)drivers::sim::run_challenge(r.cfg, r.table, o);
  return r;
}

}  // namespace archangel::bench
