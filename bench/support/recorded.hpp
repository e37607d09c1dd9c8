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
  // 1 where a game's frames begin (a replay resets its engine state there); the first frame is one.
  std::vector<std::uint8_t> game_starts;
  [[nodiscard]] bool starts_game(std::size_t i) const noexcept { return game_starts[i] != 0; }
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
  r.game_starts.assign(r.frames.size(), 0);
  if (!r.game_starts.empty()) r.game_starts[0] = 1;
  return r;
}

// Play from several games, so that a figure does not hang on one stretch of one game: for game
// k = 1..games, the seconds (k - 1) * seconds to k * seconds of the game of seed k. The times run
// on from game to game (each begins a cycle after the last one ended), so a controller that is not
// reset sees time go forward only.
inline Recorded record_games(const std::string& source_dir, const std::string& challenge, int games, double seconds) {
  Recorded all;
  for (int k = 1; k <= games; ++k) {
    Recorded one = record(source_dir, challenge, seconds * k, static_cast<std::uint64_t>(k));
    const auto keep = static_cast<std::size_t>(static_cast<double>(one.frames.size()) / k);
    const std::size_t from = one.frames.size() - keep;
    if (k == 1) {
      all.cfg = one.cfg;
      all.table = one.table;
    }
    const std::int64_t shift =
        (all.times.empty() ? 0 : all.times.back() + 10'000'000) - (keep == 0 ? 0 : one.times[from]);
    for (std::size_t i = from; i < one.frames.size(); ++i) {
      all.frames.push_back(one.frames[i]);
      all.frames.back().capture_time_ns += shift;
      all.times.push_back(one.times[i] + shift);
      all.game_starts.push_back(i == from ? 1 : 0);
    }
  }
  return all;
}

}  // namespace archangel::bench
