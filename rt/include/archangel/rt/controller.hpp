#pragma once
// The controller cycle: the MRClient execute function of thesis 3.2.5 for every robot client.
// Each cycle takes the newest world frame; if there is none, or it is older than the vision
// timeout, every robot is commanded to stop (safe stop). Otherwise, per robot: engine step ->
// motion -> command generator for its kind -> command.
//
// A frame is untrusted input (another process wrote it, or a recording): one dated more than the
// vision timeout after the cycle is refused like a stale one (a vision clock that is wrong must
// not keep robots driving on a frame that never ages); a found object with a non-finite or absurd
// number (shm::plausible) is taken as not seen, in a copy of the frame, and counted. The cycle
// clock never runs backwards and never below zero (CLOCK_MONOTONIC cannot; a recording's capture
// times, used as cycle times by replay, might): an earlier time is taken as the last one.
//
// Threading: set up (add_robot) before the control thread starts; cycle() runs on the control
// thread only, is noexcept and allocates nothing. Readers of the per-robot results after a cycle
// must be on the control thread too (or get copies through the telemetry ring).
//
// Reload (DESIGN.md data flow: "compile off-thread, swap at a cycle boundary"): another thread
// builds a BehaviourSwap (the new table, each robot's context in it and a fresh engine state, all
// allocated there) and offer()s it; the next cycle() swaps it in before it steps any robot, with
// pointer and vector swaps only, and leaves the old table and states in the swap for that thread
// to take back (retired()) and free. Every robot starts the new behaviours afresh, as at start-up;
// its motion, planner and command sequence go on.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/behaviours/table.hpp>
#include <archangel/shm/messages.hpp>

#include "archangel/rt/ports.hpp"
#include "archangel/rt/telemetry.hpp"

namespace archangel::rt {

struct RobotClient {
  std::string name;
  behaviours::RobotContext context;
  behaviours::EngineState engine;
  behaviours::MotionParams motion_params;
  behaviours::PathPlanner planner;
  const CommandGenerator* generator = nullptr;
  // Results of the last cycle.
  behaviours::Decision decision;
  behaviours::MotionOutput motion;
  shm::Command command;
  std::uint64_t sequence = 0;
  std::uint8_t stopped = 0;  // the last cycle was a safe stop
  // Grid searches of its path planner so far (planner.replans(), kept where any thread may read it:
  // the searches are what a cycle's run-time tail is made of).
  std::atomic<std::uint64_t> replans{0};

  RobotClient(std::string n, const behaviours::Table& table, const behaviours::RobotContext& ctx,
              const behaviours::MotionParams& mp, const CommandGenerator& gen)
      : name(std::move(n)),
        context(ctx),
        engine(table),
        motion_params(mp),
        planner(behaviours::make_planner(mp)),
        generator(&gen) {}
};

// A behaviour set to switch to at a cycle boundary. Made off the control thread: `table` (owned)
// and, per robot in the controller's order, its context in that table and a fresh engine state.
struct BehaviourSwap {
  std::unique_ptr<const behaviours::Table> table;
  std::vector<behaviours::RobotContext> contexts;
  std::vector<behaviours::EngineState> engines;
};

struct CycleOutcome {
  bool stale = false;              // safe stop: no fresh frame
  std::int64_t frame_age_ns = -1;  // now - capture time of the frame used, -1 without frame
};

class Controller {
 public:
  // `actuation_delay_ns`: from the end of a cycle until a command takes effect (sender interval,
  // link); motion plans that far ahead of the frame.
  Controller(const behaviours::Table& table, std::int64_t vision_timeout_ns, std::int64_t actuation_delay_ns = 0);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;
  ~Controller();

  // Start-up only (allocates). Returns the robot's index, used in its commands.
  std::size_t add_robot(std::string name, const behaviours::RobotContext& ctx, const behaviours::MotionParams& mp,
                        const CommandGenerator& generator);

  // Control thread: one cycle at cycle time `now_ns`. `frame` may be null (no frame yet).
  CycleOutcome cycle(const shm::WorldFrame* frame, std::int64_t now_ns) noexcept;

  [[nodiscard]] std::size_t robot_count() const noexcept { return robots_.size(); }
  [[nodiscard]] const RobotClient& robot(std::size_t i) const noexcept { return *robots_[i]; }
  [[nodiscard]] RobotClient& robot(std::size_t i) noexcept { return *robots_[i]; }
  // The table in use (on the control thread, or while it does not run).
  [[nodiscard]] const behaviours::Table& table() const noexcept { return *table_; }

  // Any one non-RT thread. Hands over a behaviour set for the next cycle; false (and `next` kept)
  // when it does not fit the robots or the previous one has not been taken back yet (retired()).
  bool offer(std::unique_ptr<BehaviourSwap>& next) noexcept;
  // The same thread: once a cycle has swapped an offered set in, the swap holding the set it
  // replaced (to be freed there), else null.
  [[nodiscard]] std::unique_ptr<BehaviourSwap> retired() noexcept;
  // Behaviour sets swapped in so far (0: the one it was made with); any thread.
  [[nodiscard]] std::uint32_t generation() const noexcept { return generation_.load(std::memory_order_acquire); }
  // Any thread (the control thread is their only writer).
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t stale_cycles() const noexcept { return stale_cycles_.load(std::memory_order_relaxed); }
  // Frames refused for a capture time past the cycle's (counted in stale_cycles() too).
  [[nodiscard]] std::uint64_t future_frames() const noexcept { return future_frames_.load(std::memory_order_relaxed); }
  // Found objects taken as not seen for an implausible number.
  [[nodiscard]] std::uint64_t implausible_objects() const noexcept {
    return implausible_objects_.load(std::memory_order_relaxed);
  }

 private:
  void swap_in(BehaviourSwap& next) noexcept;

  const behaviours::Table* table_;
  std::unique_ptr<const behaviours::Table> owned_table_;  // after a swap: the table in use
  std::atomic<BehaviourSwap*> offered_{nullptr};          // set by offer(), taken by cycle()
  std::atomic<BehaviourSwap*> retired_{nullptr};          // set by cycle(), taken by retired()
  std::atomic<std::uint32_t> generation_{0};
  std::int64_t vision_timeout_ns_;
  std::int64_t actuation_delay_ns_;
  std::vector<std::unique_ptr<RobotClient>> robots_;
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> stale_cycles_{0};
  std::atomic<std::uint64_t> future_frames_{0};
  std::atomic<std::uint64_t> implausible_objects_{0};
  std::int64_t last_now_ns_ = 0;
  shm::WorldFrame checked_;  // the frame with its implausible objects taken out, when it has any
};

// The cycle `c` has just run (on `frame`, null for none, released at `release_ns`, run at
// `wake_ns`) as a cycle report: its header, bar frame_attached and step_end_ns, which are the
// caller's, and every robot's decision and command. Real-time safe: copies only.
void report_cycle(const Controller& c, const CycleOutcome& outcome, const shm::WorldFrame* frame,
                  std::int64_t release_ns, std::int64_t wake_ns, CycleReport& out) noexcept;

}  // namespace archangel::rt
