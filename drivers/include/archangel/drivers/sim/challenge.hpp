#pragma once
// The five thesis challenges (thesis 4.1) as simulator scenarios, their scoring from ground truth,
// and the lockstep runner: simulator -> perceptual filter -> controller -> command sequencers ->
// simulator, as fast as the CPU allows, deterministic for a seed.
//
// Scores:
//  racetrack      laps (every checkpoint in order, back to the first), lap times, corner cuts
//                 (entering an island of the track);
//  treasure hunt  treasures marked (mark_complete), how many after >= dwell on them (within the
//                 treasure radius without a break), marks made too early, time to mark them all;
//  obstacle run   crossings (entering an end zone after being in the other), obstacle touches;
//  goal scoring   goals: the ball's centre past the goal line within the mouth (after each one the ball is put at a random free spot after the replace
//                 delay, as the person at the field did), own goals, and balls freed by hand
//                 after being stuck (a corner) for the scenario's stuck_ball_ms;
//  passing        passes: the ball entering the other robot's half after it has been in the
//                 passer's dribble quadrant since it last entered the passer's half; illegal
//                 passes (no dribble first).
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers {
class RecordingWriter;
}

namespace archangel::drivers::sim {

struct Score {
  std::string challenge;
  std::uint64_t seed = 0;
  double seconds = 0;
  std::uint64_t cycles = 0;
  std::uint64_t stale_cycles = 0;
  std::uint64_t command_hash = 0;  // CommandHash of every command the controller produced (replay's hash)
  bool stopped = false;            // ended before its time (RunOptions::should_stop); `seconds`: the time run
  // racetrack
  std::uint32_t laps = 0;
  std::uint32_t corner_cuts = 0;
  std::vector<double> lap_seconds;
  // treasure hunt
  std::uint32_t treasures = 0;
  std::uint32_t treasures_marked = 0;
  std::uint32_t marked_after_dwell = 0;
  std::uint32_t premature_marks = 0;
  double all_marked_at = -1;
  // obstacle run
  std::uint32_t crossings = 0;
  std::uint32_t touches = 0;
  // goal scoring
  std::uint32_t goals = 0;
  std::uint32_t own_goals = 0;
  std::uint32_t balls_freed = 0;  // stuck balls put back by hand (stuck_ball_ms)
  // passing
  std::uint32_t passes = 0;
  std::uint32_t illegal_passes = 0;
  std::vector<std::string> events;  // "t=12.34s ..." lines, in order

  // The challenge's headline figure (laps, treasures marked after the dwell, crossings, goals,
  // passes).
  [[nodiscard]] double headline() const;
  [[nodiscard]] const char* headline_name() const;  // what headline() counts, in words
  [[nodiscard]] std::string summary() const;
  [[nodiscard]] std::string json() const;
};

struct RunOptions {
  double seconds = 0;  // 0: the challenge's own duration
  // Called every 10 s of simulated time with the score so far (its `seconds`: the time simulated).
  std::function<void(double sim_seconds, const Score&)> progress;
  // One CSV line per robot per control cycle: time, robot, true pose, ball, what ran, the intent.
  std::ostream* trace = nullptr;
  // Called after every control cycle with the frame the controller used and the simulator (ground
  // truth), for tests and tools that watch decisions as they happen.
  std::function<void(double t, const shm::WorldFrame& frame, const rt::Controller& controller,
                     const class Simulator& sim)>
      on_cycle;
  // Simulator settings to override for this run (frame rate).
  std::uint32_t vision_hz = 0;  // 0: the configuration's
  // A flight recorder (a recording of control cycles, as `archangel run --record` makes):
  // every cycle, with its cycle time, the frame it used and every robot's command and decision,
  // so `archangel replay` can check the run bit for bit. A write error ends the recording (the
  // writer's error() says why); the run goes on.
  RecordingWriter* record = nullptr;
  // Asked once a simulated second; true ends the run there (SIGINT): the score is then of the time
  // simulated (its `seconds`), and `stopped` says so.
  std::function<bool()> should_stop;
};

// Runs a challenge in lockstep. `cfg` must hold a <challenge>; throws std::runtime_error with a
// clear message when the configuration and the table do not fit together (unknown root, ...).
[[nodiscard]] Score run_challenge(const config::SystemConfig& cfg, const behaviours::Table& table,
                                  const RunOptions& options = {});

// The acceptance the project holds a challenge to (the engine issue's thresholds, which
// tests/drivers/challenge_test.cpp checks over 20 seeds), judged over any seeds: what `archangel
// sim --seeds` reports, so a behaviour author sees whether a changed set still does the task.
//   racetrack      >= 3 laps, no corner cut;
//   treasure hunt  every treasure marked after the dwell, none too early;
//   obstacle run   >= 6 crossings; at most 1 obstacle touch per run on average;
//   goal scoring   >= 5 goals (>= 3 past a static goalkeeper);
//   passing        >= 6 passes.
struct Acceptance {
  std::string rule;                     // what it asks, in words (with the challenge's time limit)
  std::vector<std::string> shortfalls;  // "seed 7: 2 laps", or of all the runs together
  [[nodiscard]] bool met() const noexcept { return shortfalls.empty(); }
};
// Judges runs of `ch` at its own time limit; nothing (not judged) when there are none or one ran
// for another time.
[[nodiscard]] std::optional<Acceptance> judge(const config::ChallengeConfig& ch, std::span<const Score> scores);

}  // namespace archangel::drivers::sim
