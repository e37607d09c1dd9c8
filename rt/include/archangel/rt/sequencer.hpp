#pragma once
// Actuator command sequencing (thesis 3.2.3): the command sender queues commands and sends them at
// regular intervals, but a command with a duration (a kick, a timed turn) holds back the next one
// until it has run. The queue length is configurable; 0 means "latest only" (the thesis turned
// sequencing off for reactivity, 4.2). When no new command comes for `keep_alive`, the last one is
// sent again; after `stop_after`, a stop is sent (thesis 4.3.3: the Lego robots wander after 3 s
// without IR).
//
// Threading: owned by one sender thread (or the lockstep simulator); push() and next() are called
// by that thread only. No allocation after construction.
#include <array>
#include <cstdint>

#include <archangel/shm/messages.hpp>

namespace archangel::rt {

inline constexpr std::size_t kMaxSequencing = 64;

struct SequencerConfig {
  std::uint32_t sequencing = 0;  // commands queued behind a running one; 0: latest only
  std::int64_t keep_alive_ns = 500'000'000;
  std::int64_t stop_after_ns = 1'000'000'000;
};

struct SequencerStats {
  std::uint64_t received = 0;
  std::uint64_t sent = 0;
  std::uint64_t replaced = 0;    // dropped because a newer command replaced it (queue full / latest only)
  std::uint64_t keep_alives = 0;
  std::uint64_t starvation_stops = 0;
};

class CommandSequencer {
 public:
  explicit CommandSequencer(const SequencerConfig& cfg) noexcept;

  // A new command from the controller, received at `now`.
  void push(const shm::Command& c, std::int64_t now) noexcept;

  // What to transmit at `now`, if anything: the next queued command once the running one's
  // duration is over, a keep-alive, or a stop on starvation. Returns false when nothing is due.
  [[nodiscard]] bool next(std::int64_t now, shm::Command& out) noexcept;

  // The command the robot is executing now (for the simulator).
  [[nodiscard]] const shm::Command& active() const noexcept { return active_; }
  [[nodiscard]] const SequencerStats& stats() const noexcept { return stats_; }
  [[nodiscard]] bool busy(std::int64_t now) const noexcept { return now < busy_until_; }

 private:
  SequencerConfig cfg_;
  std::array<shm::Command, kMaxSequencing + 1> queue_{};
  std::uint32_t head_ = 0;
  std::uint32_t size_ = 0;
  shm::Command active_{};
  std::int64_t busy_until_ = INT64_MIN;   // the active command's duration ends here
  std::int64_t last_received_ns_ = INT64_MIN;
  std::int64_t last_sent_ns_ = INT64_MIN;
  bool stopped_ = true;                   // the last thing sent was a stop
  SequencerStats stats_;
};

}  // namespace archangel::rt
