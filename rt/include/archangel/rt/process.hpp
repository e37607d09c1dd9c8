#pragma once
// Process and thread set-up for real time (STYLE 2), done once before any RT thread starts:
// lock memory (mlockall), keep the heap from shrinking or using mmap (mallopt), prefault heap and
// stack, and find out whether SCHED_FIFO is allowed. When something is not allowed (no
// capability, RLIMIT_RTPRIO 0, a container without an RT budget) the report says so and what to
// do; the caller prints it once and the system runs best-effort. Nothing here is for the hot path.
#include <sched.h>

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace archangel::rt {

struct ProcessConfig {
  bool lock_memory = true;
  std::size_t prefault_heap_bytes = 16u << 20;  // touched once, then kept by the allocator
  // Hold /dev/cpu_dma_latency at this many microseconds for the life of the process, so idle CPUs
  // stay out of deep sleep states that take long to leave (the PM QoS interface; cyclictest does
  // the same). Negative: leave it alone.
  int cpu_dma_latency_us = 0;
};

struct RealtimeReport {
  bool memory_locked = false;
  bool fifo_allowed = false;   // SCHED_FIFO could be set (tried and undone on the calling thread)
  int fifo_max_priority = 0;   // what the process may use (RLIMIT_RTPRIO, or 99 when privileged)
  bool dma_latency_held = false;  // /dev/cpu_dma_latency is held at ProcessConfig::cpu_dma_latency_us
  std::vector<std::string> warnings;  // one line each: what is not in place, why, what to do
};

// Main thread, start-up only.
[[nodiscard]] RealtimeReport prepare_process(const ProcessConfig& cfg);

struct ThreadPolicy {
  std::string name;  // shown by ps/top (at most 15 characters are kept)
  int priority = 0;  // SCHED_FIFO priority 1..99; 0: SCHED_OTHER
  int cpu = -1;      // pin to this CPU; -1: any
};

// Why a thread of this process cannot be pinned to `cpu` (>= 0), or nothing when it can: the
// machine does not have it, it is offline, or this process may not run there (its affinity mask:
// a cpuset, taskset, systemd CPUAffinity=). `label` is a few words for a summary, `text` the
// sentence for a warning. Start-up only (reads /sys).
struct CpuProblem {
  std::string label;
  std::string text;
};
[[nodiscard]] std::optional<CpuProblem> cpu_unusable(int cpu);

// The machine as docs/deployment.md section 2 sets a control PC up for real time, read from /proc
// and /sys below `root` ("" : the machine's own; a test gives a directory of its own). Empty
// strings are what the machine does not say. Start-up only.
struct MachineFacts {
  std::string kernel;       // the release, "6.1.0-28-rt-amd64"
  std::string preemption;   // what the kernel's version names: "PREEMPT_RT", "PREEMPT_DYNAMIC", "PREEMPT"
  bool preempt_rt = false;  // /sys/kernel/realtime is 1, or the version says PREEMPT_RT
  std::string isolated;     // CPUs taken from the scheduler (isolcpus=), a kernel CPU list
  std::string nohz_full;    // CPUs without the scheduler tick (nohz_full=)
  std::string cpuidle;      // the cpuidle driver ("none": an idle CPU halts)
  std::string governor;     // the frequency governor of the control CPU (CPU 0 when it is not pinned)
  std::string smt_siblings;  // the control CPU's other hardware threads (SMT), a CPU list; "": none, or not pinned
  std::string irq_default;   // the CPUs new interrupts go to (irqaffinity=; /proc/irq/default_smp_affinity)
  // The interrupts (of devices, numbered in /proc/interrupts) the kernel delivers to the control CPU
  // (/proc/irq/N/effective_affinity_list, or smp_affinity_list on a kernel without it): number and
  // the last word of its line, "26 ttyS0"; and the CPUs /proc/interrupts has, a kernel CPU list.
  struct Irq {
    int number = 0;
    std::string name;
    bool operator==(const Irq&) const = default;
  };
  std::vector<Irq> irqs_on_control;
  std::string irq_cpus;
};
[[nodiscard]] MachineFacts read_machine(int control_cpu, const std::string& root = "");
// What differs from a control PC as docs/deployment.md section 2 sets it up, a few words each
// ("not PREEMPT_RT", "cpu 1 not isolated (isolcpus=1)", "interrupts on cpu 1 (irqaffinity=0)");
// empty when nothing does (or the machine does not say).
// `pin_with` names what pins the control thread (a daemon's <control cpu>, bench-loop's --cpu).
[[nodiscard]] std::vector<std::string> machine_shortfalls(const MachineFacts& m, int control_cpu,
                                                          const char* pin_with = "<control cpu>");
// One line for a start-up summary: "kernel 6.1.0-28-rt-amd64 PREEMPT_RT, isolated cpus 1, nohz_full
// 1, interrupts on cpus 0, cpuidle intel_idle, governor performance", then "; unlike a control PC (docs/deployment.md
// section 2): ..." with the shortfalls.
[[nodiscard]] std::string describe_machine(const MachineFacts& m, int control_cpu, const char* pin_with = "<control cpu>");
// The facts alone, without what differs: "kernel 6.1.0-28-rt-amd64 PREEMPT_RT, ..., governor performance".
[[nodiscard]] std::string describe_facts(const MachineFacts& m);

// The calling thread, start-up only: name, affinity, scheduling class. Returns what could not be
// applied (empty: all of it). With `fifo_allowed` false the FIFO request is not even tried (the
// process report has already said why).
[[nodiscard]] std::vector<std::string> apply_thread_policy(const ThreadPolicy& p, bool fifo_allowed);

// Touches `bytes` of the calling thread's stack so that the first deep call does not fault.
void prefault_stack(std::size_t bytes = 256u << 10) noexcept;

// A thread started with a policy: start() returns once the new thread has applied it, with what
// could not be applied; the body then runs. Start-up only (allocates).
class RtThread {
 public:
  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread() { join(); }

  template <typename Body>
  std::vector<std::string> start(const ThreadPolicy& policy, bool fifo_allowed, Body body) {
    std::vector<std::string> warnings;
    std::atomic<bool> ready{false};
    thread_ = std::thread([&, policy, fifo_allowed, body = std::move(body)]() mutable {
      warnings = apply_thread_policy(policy, fifo_allowed);
      fifo_ = sched_getscheduler(0) == SCHED_FIFO;
      prefault_stack();
      ready.store(true, std::memory_order_release);
      ready.notify_one();
      body();
    });
    ready.wait(false, std::memory_order_acquire);
    return warnings;
  }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }
  // After start(): whether the thread really runs SCHED_FIFO (what the policy achieved).
  [[nodiscard]] bool fifo() const noexcept { return fifo_; }

 private:
  std::thread thread_;
  bool fifo_ = false;
};

}  // namespace archangel::rt
