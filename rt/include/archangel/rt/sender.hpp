#pragma once
// A sender thread (DESIGN.md data flow): every interval it drains its robots' command queues into
// their sequencers (thesis 3.2.3: durations hold back the next command; keep-alive and stop on
// starvation, 4.3.3) and writes what is due to each robot's transport. One sender may serve several
// robots (one IR tower, several channels). When stopped it writes a stop to every robot before it
// returns, so a robot never keeps driving after the process has gone.
//
// Threading: run() and write_stops() on the sender thread only; stats readable from any thread.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "archangel/rt/ports.hpp"
#include "archangel/rt/queue.hpp"
#include "archangel/rt/scheduler.hpp"
#include "archangel/rt/sequencer.hpp"

namespace archangel::rt {

inline constexpr std::size_t kCommandQueueDepth = 16;  // cycles of commands a stalled sender can miss
using RobotCommandQueue = CommandQueue<kCommandQueueDepth>;

struct SenderStats {
  std::atomic<std::uint64_t> writes{0};
  std::atomic<std::uint64_t> would_block{0};  // the transport could not take it now (retried next interval)
  std::atomic<std::uint64_t> failed{0};
  std::atomic<std::uint64_t> keep_alives{0};
  std::atomic<std::uint64_t> starvation_stops{0};
  std::atomic<std::uint8_t> final_stop_written{0};  // 1: the stop at shutdown reached the transport
};

struct SenderRobot {
  std::size_t robot = 0;              // controller index (Command::robot)
  RobotCommandQueue* queue = nullptr;
  Transport* transport = nullptr;
  SequencerConfig sequencer;
};

class Sender {
 public:
  Sender(std::string name, std::int64_t interval_ns, const std::vector<SenderRobot>& robots);

  // Sender thread: drains and sends every interval until `stop`, then writes the stops.
  void run(const std::atomic<bool>& stop) noexcept;
  // One interval's work at `now` (run() calls it; tests call it directly).
  void tick(std::int64_t now) noexcept;
  // A stop to every robot, retried a few times if the transport would block.
  void write_stops(std::int64_t now) noexcept;

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] std::size_t robot_count() const noexcept { return robots_.size(); }
  [[nodiscard]] std::size_t robot(std::size_t k) const noexcept { return robots_[k]->spec.robot; }
  [[nodiscard]] const SenderStats& stats(std::size_t k) const noexcept { return robots_[k]->stats; }
  [[nodiscard]] const LoopStats& loop_stats() const noexcept { return loop_.stats(); }
  [[nodiscard]] std::int64_t interval_ns() const noexcept { return loop_.config().period_ns; }

 private:
  struct Robot {
    SenderRobot spec;
    CommandSequencer sequencer;
    SenderStats stats;
    std::uint64_t last_sequence = 0;
    explicit Robot(const SenderRobot& s) : spec(s), sequencer(s.sequencer) {}
  };
  void write(Robot& r, const shm::Command& c) noexcept;

  std::string name_;
  PeriodicLoop loop_;
  std::vector<std::unique_ptr<Robot>> robots_;  // made once in the constructor
};

}  // namespace archangel::rt
