#pragma once
// The running system's real-time part (DESIGN.md data flow): the control thread (SCHED_FIFO,
// memory locked, on the monotonic scheduler) runs the controller every period against the latest
// world frame and pushes each robot's command into that robot's queue and a cycle report into the
// telemetry ring; sender threads (SCHED_FIFO, below the control thread) drain the queues and write
// to the transports. Stopping stops the control thread first, then each sender writes a stop to
// every one of its robots before it exits.
//
// Threading: construct, start() and stop_and_join() on one (non-RT) thread; request_stop() from
// any thread or a signal-waiting thread; pop_report() on one non-RT consumer thread.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "archangel/rt/controller.hpp"
#include "archangel/rt/ports.hpp"
#include "archangel/rt/process.hpp"
#include "archangel/rt/queue.hpp"
#include "archangel/rt/scheduler.hpp"
#include "archangel/rt/sender.hpp"
#include "archangel/rt/telemetry.hpp"

namespace archangel::rt {

struct RobotLink {
  Transport* transport = nullptr;
  SequencerConfig sequencer;
  std::string sender;                  // robots with the same name share a sender thread; "": its own
  std::int64_t interval_ns = 20'000'000;
};

struct RuntimeConfig {
  PeriodicConfig control;                         // period, deadline, overrun policy
  ThreadPolicy control_thread{"archangel-ctl", 80, -1};
  int sender_priority = 70;                       // below the control thread
  int sender_cpu = -1;
  bool fifo_allowed = true;                       // RealtimeReport::fifo_allowed
  bool telemetry = true;                          // push a cycle report every cycle
  // Recording (with telemetry): each report also carries the frame its cycle used whenever that
  // frame differs from the last one carried, so the consumer sees every input (pop_report's frame).
  bool attach_frames = false;
  // bench-loop only: while it points at true, control cycles do nothing but sleep (the baseline,
  // counted in LoopStats::idle_wakeup); robots get no new commands meanwhile.
  const std::atomic<bool>* idle = nullptr;
  // Called on every RT thread (control, senders) after its policy is applied and before its loop,
  // and after the loop. Start-up hooks: tests arm an allocation counter here.
  std::function<void()> on_rt_thread_start;
  std::function<void()> on_rt_thread_stop;
};

inline constexpr std::size_t kTelemetryBytes = 4u << 20;  // about 2 s of reports for 2 robots at 1 kHz

class Runtime {
 public:
  // The controller's robots are the links' robots, index for index. Start-up (allocates); throws
  // std::invalid_argument when the links do not fit the controller.
  Runtime(Controller& controller, VisionSource& vision, const std::vector<RobotLink>& links, RuntimeConfig cfg);
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;
  ~Runtime();

  // Starts the senders, then the control thread. Returns what could not be applied of the thread
  // policies (one line each; empty: all of it).
  std::vector<std::string> start();
  // Any thread; only stores an atomic.
  void request_stop() noexcept { control_stop_.store(true, std::memory_order_release); }
  // The starting thread: stops the control thread, then the senders (which write the stops), joins.
  void stop_and_join();

  // The consumer thread: the next cycle report, false when none is waiting. Does not allocate.
  // With attach_frames, `frame` (when not null) gets the frame a report carries
  // (out.header.frame_attached); a report that carries none leaves it as it was.
  [[nodiscard]] bool pop_report(CycleReport& out, shm::WorldFrame* frame = nullptr) noexcept;

  [[nodiscard]] const LoopStats& control_stats() const noexcept { return control_.stats(); }
  // After start(): whether the control thread really runs SCHED_FIFO.
  [[nodiscard]] bool control_fifo() const noexcept { return control_thread_.fifo(); }
  [[nodiscard]] const std::vector<std::unique_ptr<Sender>>& senders() const noexcept { return senders_; }
  [[nodiscard]] const RobotCommandQueue& queue(std::size_t robot) const noexcept { return *queues_[robot]; }
  [[nodiscard]] std::uint64_t reports_dropped() const noexcept { return ring_->dropped(); }
  [[nodiscard]] const Controller& controller() const noexcept { return controller_; }
  // Statistics for the end of a run, several lines.
  [[nodiscard]] std::string summary() const;

 private:
  bool control_step(std::int64_t release, std::int64_t wake) noexcept;

  Controller& controller_;
  VisionSource& vision_;
  RuntimeConfig cfg_;
  PeriodicLoop control_;
  std::vector<std::unique_ptr<RobotCommandQueue>> queues_;
  std::vector<std::unique_ptr<Sender>> senders_;
  std::unique_ptr<RecordRing<kTelemetryBytes>> ring_;
  std::unique_ptr<CycleReport> report_;  // the control thread's staging buffer
  shm::WorldFrame frame_{};              // the control thread's copy of the latest frame
  FrameAttacher attacher_;               // attach_frames: which reports carry their frame
  std::unique_ptr<unsigned char[]> popped_;  // the consumer's staging: a report and a frame
  std::atomic<bool> control_stop_{false};
  std::atomic<bool> sender_stop_{false};
  RtThread control_thread_;
  std::vector<std::unique_ptr<RtThread>> sender_threads_;
  bool started_ = false;
};

}  // namespace archangel::rt
