#pragma once
// A challenge run in real time with the real threads (`archangel sim --realtime`): the runtime's
// control thread and sender threads exactly as on the control PC, against the field simulator
// running as "the world" in its own thread on CLOCK_MONOTONIC: it steps the physics, runs the
// perceptual filter on each camera frame and publishes the world frame (the runtime's
// VisionSource); each robot's sender writes to a SimTransport that hands the command to the world.
//
//   world thread --LatestBox<WorldFrame>--> control thread --CommandQueue--> sender threads
//        ^                                        |                              |
//        +------ SpscQueue<Command> per robot ----+------------------------------+
//        +------ SpscQueue<marked object id> <-- the calling thread <-- cycle reports
//
// The scorer runs in the world thread on ground truth, as in lockstep; marks (mark_complete) reach
// it from the cycle reports, which the calling thread drains.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>

namespace archangel::drivers::sim {

struct RealtimeOptions {
  double seconds = 0;         // 0: the challenge's own duration
  bool fifo_allowed = false;  // rt::RealtimeReport::fifo_allowed
  int sender_priority = 70;   // the control thread's comes from <control priority>
  int world_priority = 60;    // the simulated world, below the senders
  // Called by the calling thread about every 10 s with the score so far.
  std::function<void(double seconds, const Score&)> progress;
  // Called by the calling thread in its loop; true ends the run early. When given it also paces
  // the loop (it should wait a few milliseconds, e.g. for a signal); else the loop sleeps 5 ms.
  std::function<bool()> should_stop;
  std::string* statistics = nullptr;      // the runtime's summary at the end
  std::string* thread_warnings = nullptr; // what could not be applied of the thread policies
  // A flight recorder, as for the lockstep run (RunOptions::record): the calling thread writes
  // the cycles the control thread reports; a cycle dropped for a full ring is missing from it.
  RecordingWriter* record = nullptr;
};

// Runs the challenge at real speed; returns its score (for the time actually run). Throws
// std::runtime_error when the configuration does not fit the table.
[[nodiscard]] Score run_challenge_realtime(const config::SystemConfig& cfg, const behaviours::Table& table,
                                           const RealtimeOptions& options);

}  // namespace archangel::drivers::sim
