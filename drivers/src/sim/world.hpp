#pragma once
// The simulated world as a thread (internal to drivers/): `archangel sim --realtime` and the
// daemon's `<vision source="sim">` run it. It steps the physics on CLOCK_MONOTONIC, runs the
// perceptual filter on each camera frame and offers the frame as an rt::VisionSource (and, when a
// sink is set, hands it on, e.g. into shared memory); each robot's SimTransport carries commands
// from its sender thread into the world.
#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/queue.hpp>
#include <archangel/rt/scheduler.hpp>

#include "scorer.hpp"

namespace archangel::drivers::sim::detail {

// Where the world thread hands each new frame besides its own VisionSource box.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // World thread; must not block or allocate.
  virtual void frame(const shm::WorldFrame& f) noexcept = 0;
};

// A robot's link into the simulated world: the sender thread writes, the world thread reads.
class SimTransport final : public rt::Transport {
 public:
  rt::WriteStatus write(const shm::Command& c) noexcept override {
    return queue_.try_push(c) ? rt::WriteStatus::ok : rt::WriteStatus::would_block;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "simulator"; }
  // World thread.
  [[nodiscard]] bool take(shm::Command& out) noexcept { return queue_.try_pop(out); }

 private:
  rt::SpscQueue<shm::Command, 64> queue_;
};

// The headline numbers of a score, copyable between threads for progress lines.
struct Tally {
  double seconds = 0;
  std::uint32_t laps = 0, corner_cuts = 0, treasures = 0, treasures_marked = 0, marked_after_dwell = 0,
                premature_marks = 0, crossings = 0, touches = 0, goals = 0, own_goals = 0, balls_freed = 0,
                passes = 0, illegal_passes = 0;
  double best_lap = 0;
  double all_marked_at = -1;

  static Tally of(const Score& s, double seconds) noexcept {
    Tally t;
    t.seconds = seconds;
    t.laps = s.laps;
    t.corner_cuts = s.corner_cuts;
    t.treasures = s.treasures;
    t.treasures_marked = s.treasures_marked;
    t.marked_after_dwell = s.marked_after_dwell;
    t.premature_marks = s.premature_marks;
    t.crossings = s.crossings;
    t.touches = s.touches;
    t.goals = s.goals;
    t.own_goals = s.own_goals;
    t.balls_freed = s.balls_freed;
    t.passes = s.passes;
    t.illegal_passes = s.illegal_passes;
    for (double l : s.lap_seconds) t.best_lap = t.best_lap == 0 ? l : std::min(t.best_lap, l);
    t.all_marked_at = s.all_marked_at;
    return t;
  }
  void into(Score& s) const {
    s.seconds = seconds;
    s.laps = laps;
    s.corner_cuts = corner_cuts;
    s.treasures = treasures;
    s.treasures_marked = treasures_marked;
    s.marked_after_dwell = marked_after_dwell;
    s.premature_marks = premature_marks;
    s.crossings = crossings;
    s.touches = touches;
    s.goals = goals;
    s.own_goals = own_goals;
    s.balls_freed = balls_freed;
    s.passes = passes;
    s.illegal_passes = illegal_passes;
    s.lap_seconds.clear();
    if (best_lap > 0) s.lap_seconds.push_back(best_lap);
    s.all_marked_at = all_marked_at;
  }
};

// The simulated world in its own thread, and the runtime's vision source.
class World final : public rt::VisionSource {
 public:
  World(const config::SystemConfig& cfg, Score& score, std::size_t robots)
      : sim_(cfg), filter_(cfg.perception), scorer_(cfg, sim_, score), score_(score) {
    for (std::size_t i = 0; i < robots; ++i) transports_.push_back(std::make_unique<SimTransport>());
    tick_ns_ = 1'000'000'000LL / static_cast<std::int64_t>(std::max<std::uint32_t>(cfg.simulation.physics_hz, 1));
  }

  bool latest(shm::WorldFrame& out) noexcept override { return frames_.take(out); }
  // Start-up, before start().
  void set_frame_sink(FrameSink* sink) noexcept { sink_ = sink; }
  [[nodiscard]] std::size_t robot_count() const noexcept { return transports_.size(); }
  rt::Transport& transport(std::size_t i) { return *transports_[i]; }
  // The calling thread: a treasure the engine marked.
  void marked(std::uint32_t id) noexcept { (void)marks_.try_push(id); }
  [[nodiscard]] bool tally(Tally& out) noexcept { return tallies_.take(out); }

  std::vector<std::string> start(const rt::ThreadPolicy& policy, bool fifo_allowed) {
    t0_ = rt::monotonic_ns();
    return thread_.start(policy, fifo_allowed, [this] {
      rt::PeriodicLoop loop({tick_ns_, 0, rt::Overrun::skip, t0_ + tick_ns_});
      loop.run(stop_, [this](std::int64_t, std::int64_t wake) noexcept { tick(wake); });
    });
  }
  void stop() {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  [[nodiscard]] double seconds() const noexcept { return static_cast<double>(sim_.now_ns()) * 1e-9; }

 private:
  // Steps the physics up to the wall clock (catching up after a late wake-up, a bounded number of
  // steps), delivering commands, marks and camera frames on the way.
  void tick(std::int64_t wake) noexcept {
    for (int steps = 0; steps < 50 && t0_ + sim_.now_ns() < wake; ++steps) {
      for (std::size_t i = 0; i < transports_.size(); ++i) {
        shm::Command c;
        while (transports_[i]->take(c)) sim_.command(i, c);
      }
      const double t = static_cast<double>(sim_.now_ns()) * 1e-9;
      std::uint32_t id = 0;
      while (marks_.try_pop(id)) scorer_.marked(id, t);
      sim_.step();
      scorer_.tick();
      RawDetection d;
      bool seen = false;
      while (sim_.poll_vision(d)) {
        d.capture_ns += t0_;  // simulator time -> CLOCK_MONOTONIC
        filter_.add(d);
        seen = true;
      }
      if (seen) {
        shm::WorldFrame& f = frames_.write_slot();
        f = filter_.frame(t0_ + sim_.now_ns());
        if (sink_ != nullptr) sink_->frame(f);
        frames_.publish();
      }
      if (sim_.now_ns() >= next_tally_) {
        next_tally_ += 1'000'000'000;
        tallies_.publish(Tally::of(score_, seconds()));
      }
    }
  }

  Simulator sim_;
  PerceptualFilter filter_;
  detail::Scorer scorer_;
  Score& score_;
  std::vector<std::unique_ptr<SimTransport>> transports_;
  rt::LatestBox<shm::WorldFrame> frames_;
  rt::SpscQueue<std::uint32_t, 256> marks_;
  rt::LatestBox<Tally> tallies_;
  std::int64_t tick_ns_ = 1'000'000;
  std::int64_t t0_ = 0;
  std::int64_t next_tally_ = 1'000'000'000;
  std::atomic<bool> stop_{false};
  FrameSink* sink_ = nullptr;
  rt::RtThread thread_;
};


}  // namespace archangel::drivers::sim::detail
