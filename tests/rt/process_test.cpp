// Process and thread set-up: what the report says as root and as an unprivileged user (best
// effort, said once with what to do), and thread policies actually applied.
#include <gtest/gtest.h>

#include <grp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <archangel/rt/process.hpp>

namespace archangel::rt {
namespace {

TEST(ThreadPolicy, AppliesPriorityAffinityAndNameOnTheNewThread) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for SCHED_FIFO";
  RtThread t;
  int policy = -1;
  sched_param param{};
  int cpu = -1;
  char name[16] = {};
  const auto warnings = t.start({"archangel-test", 10, 0}, true, [&] {
    pthread_getschedparam(pthread_self(), &policy, &param);
    cpu = sched_getcpu();
    pthread_getname_np(pthread_self(), name, sizeof name);
  });
  t.join();
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(param.sched_priority, 10);
  EXPECT_EQ(cpu, 0);
  EXPECT_STREQ(name, "archangel-test");
}

TEST(ThreadPolicy, SaysWhatCouldNotBeApplied) {
  RtThread t;
  int policy = -1;
  sched_param param{};
  const auto warnings = t.start({"archangel-test", 10, 4096}, false, [&] {
    pthread_getschedparam(pthread_self(), &policy, &param);
  });
  t.join();
  ASSERT_EQ(warnings.size(), 1u);  // the CPU; FIFO was not even tried (fifo_allowed false)
  EXPECT_NE(warnings[0].find("thread 'archangel-test': not pinned to CPU 4096: this machine has CPUs 0.."),
            std::string::npos)
      << warnings[0];
  EXPECT_EQ(policy, SCHED_OTHER);
}

// A CPU a thread cannot be pinned to is told apart: one the machine does not have, and one this
// process may not run on (its affinity: here a thread restricted to CPU 0, as taskset or a systemd
// CPUAffinity= would restrict the process). (An offline CPU needs a CPU taken offline: not done.)
TEST(ThreadPolicy, SaysWhyACpuCannotBeUsed) {
  EXPECT_FALSE(cpu_unusable(0).has_value()) << cpu_unusable(0)->text;
  const auto absent = cpu_unusable(4096);
  ASSERT_TRUE(absent.has_value());
  EXPECT_EQ(absent->label, "not on this machine");
  EXPECT_EQ(absent->text.rfind("this machine has CPUs 0..", 0), 0u) << absent->text;
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) GTEST_SKIP() << "needs a second CPU online";
  std::optional<CpuProblem> restricted;
  std::vector<std::string> warnings;
  std::thread([&] {
    cpu_set_t only0;
    CPU_ZERO(&only0);
    CPU_SET(0, &only0);
    ASSERT_EQ(sched_setaffinity(0, sizeof only0, &only0), 0);
    restricted = cpu_unusable(1);
    warnings = apply_thread_policy({"archangel-test", 0, 1}, false);
  }).join();
  ASSERT_TRUE(restricted.has_value());
  EXPECT_EQ(restricted->label, "not allowed to this process");
  EXPECT_EQ(restricted->text,
            "this process may not run on CPU 1 (only on 0: a cpuset, taskset or systemd CPUAffinity= leaves it out)");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "thread 'archangel-test': not pinned to CPU 1: " + restricted->text);
}

TEST(PrepareProcess, AsRootEverythingIsInPlace) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root";
  const RealtimeReport r = prepare_process({true, 1u << 20, -1});
  EXPECT_TRUE(r.memory_locked);
  EXPECT_TRUE(r.fifo_allowed);
  EXPECT_EQ(r.fifo_max_priority, 99);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

// As an unprivileged user (a forked child that drops to nobody): no FIFO, no locking, and the
// report says why and what to do, instead of failing later (MCL_FUTURE under a finite memlock
// limit would make allocations fail at run time).
TEST(PrepareProcess, UnprivilegedRunsBestEffortAndSaysSo) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to drop to an unprivileged user";
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    if (setgroups(0, nullptr) != 0 || setresgid(65534, 65534, 65534) != 0 || setresuid(65534, 65534, 65534) != 0) {
      _exit(10);
    }
    const RealtimeReport r = prepare_process({true, 1u << 20, -1});
    std::string out = std::to_string(r.memory_locked) + std::to_string(r.fifo_allowed) + "\n";
    for (const auto& w : r.warnings) out += w + "\n";
    // The process still works: allocations well past the memlock limit succeed.
    std::string big(64u << 20, 'x');
    out += big.size() == (64u << 20) ? "alloc ok\n" : "alloc failed\n";
    if (write(fds[1], out.data(), out.size()) != static_cast<ssize_t>(out.size())) _exit(11);
    _exit(0);
  }
  close(fds[1]);
  std::string got;
  char buf[1024];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(got.substr(0, 3), "00\n") << got;
  EXPECT_NE(got.find("memory not locked (RLIMIT_MEMLOCK is"), std::string::npos) << got;
  EXPECT_NE(got.find("LimitMEMLOCK=infinity"), std::string::npos) << got;
  EXPECT_NE(got.find("SCHED_FIFO not allowed"), std::string::npos) << got;
  EXPECT_NE(got.find("LimitRTPRIO=99"), std::string::npos) << got;
  EXPECT_NE(got.find("alloc ok"), std::string::npos) << got;
}

// A tree of /proc and /sys files below a directory of the test's own, as a machine would have them.
class MachineTree {
 public:
  MachineTree() : root_(std::filesystem::temp_directory_path() / ("machine_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(root_);
  }
  ~MachineTree() { std::filesystem::remove_all(root_); }
  MachineTree(const MachineTree&) = delete;
  MachineTree& operator=(const MachineTree&) = delete;
  void write(const std::string& path, const std::string& text) {
    const auto file = root_ / path;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << text;
  }
  [[nodiscard]] std::string root() const { return root_.string(); }
  // The files a machine has (an empty text: the file is not there).
  struct Files {
    std::string osrelease{}, version{}, realtime{}, isolated{}, nohz_full{}, cpuidle{};
  };
  void write(const Files& f) {
    const std::pair<const char*, const std::string*> files[] = {
        {"proc/sys/kernel/osrelease", &f.osrelease},
        {"proc/sys/kernel/version", &f.version},
        {"sys/kernel/realtime", &f.realtime},
        {"sys/devices/system/cpu/isolated", &f.isolated},
        {"sys/devices/system/cpu/nohz_full", &f.nohz_full},
        {"sys/devices/system/cpu/cpuidle/current_driver", &f.cpuidle}};
    for (const auto& [path, text] : files) {
      if (!text->empty()) write(path, *text);
    }
  }

 private:
  std::filesystem::path root_;
};

TEST(Machine, AControlPcAsTheDeploymentGuideSetsItUpHasNoShortfall) {
  MachineTree m;
  m.write({.osrelease = "6.1.0-28-rt-amd64\n",
           .version = "#1 SMP PREEMPT_RT Debian 6.1.119-1 (2024-11-22)\n",
           .realtime = "1\n",
           .isolated = "1\n",
           .nohz_full = "1-3\n",
           .cpuidle = "intel_idle\n"});
  m.write("sys/devices/system/cpu/cpu1/cpufreq/scaling_governor", "performance\n");
  m.write("sys/devices/system/cpu/cpu0/cpufreq/scaling_governor", "powersave\n");
  m.write("sys/devices/system/cpu/cpu1/topology/thread_siblings_list", "1\n");  // its core's only thread
  m.write("proc/irq/default_smp_affinity", "1\n");                               // irqaffinity=0
  const auto facts = read_machine(1, m.root());
  EXPECT_TRUE(facts.preempt_rt);
  EXPECT_TRUE(machine_shortfalls(facts, 1).empty()) << machine_shortfalls(facts, 1).front();
  EXPECT_EQ(describe_machine(facts, 1),
            "kernel 6.1.0-28-rt-amd64 PREEMPT_RT, isolated cpus 1, nohz_full 1-3, interrupts on cpus 0, cpuidle "
            "intel_idle, governor performance");
  // The same machine with the control thread elsewhere: said, and CPU 0's governor is read.
  EXPECT_EQ(describe_machine(read_machine(0, m.root()), 0),
            "kernel 6.1.0-28-rt-amd64 PREEMPT_RT, isolated cpus 1, nohz_full 1-3, interrupts on cpus 0, cpuidle "
            "intel_idle, governor powersave; unlike a control PC (docs/deployment.md section 2): cpu 0 not isolated "
            "(isolcpus=0), interrupts on cpu 0 (irqaffinity=another cpu), governor powersave (performance)");
  EXPECT_EQ(machine_shortfalls(read_machine(-1, m.root()), -1),
            std::vector<std::string>({"the control thread on no CPU of its own (<control cpu>)", "governor powersave (performance)"}));
}

TEST(Machine, ADesktopKernelOnAVirtualMachineIsSaidWithWhatDiffers) {
  MachineTree m;
  m.write({.osrelease = "6.18.44-generic\n",
           .version = "#1 SMP PREEMPT_DYNAMIC @0\n",
           .isolated = "\n",
           .nohz_full = "(null)\n",
           .cpuidle = "none\n"});
  const auto facts = read_machine(1, m.root());
  EXPECT_FALSE(facts.preempt_rt);
  EXPECT_EQ(facts.preemption, "PREEMPT_DYNAMIC");
  EXPECT_EQ(facts.nohz_full, "") << "(null) is a kernel without it";
  EXPECT_EQ(describe_machine(facts, 1),
            "kernel 6.18.44-generic PREEMPT_DYNAMIC, isolated cpus none, cpuidle none, no frequency scaling; unlike a "
            "control PC (docs/deployment.md section 2): not PREEMPT_RT, cpu 1 not isolated (isolcpus=1), cpuidle "
            "none: an idle CPU halts (idle=poll on a virtual machine)");
  // Isolated but ticking; a version that only says PREEMPT (not a word inside another).
  m.write("sys/devices/system/cpu/isolated", "0,2-3\n");
  m.write("proc/sys/kernel/version", "#1 SMP PREEMPT Tue\n");
  const auto isolated = read_machine(3, m.root());
  EXPECT_EQ(isolated.preemption, "PREEMPT");
  EXPECT_EQ(machine_shortfalls(isolated, 3),
            std::vector<std::string>({"not PREEMPT_RT", "cpu 3 not tickless (nohz_full=3)",
                                      "cpuidle none: an idle CPU halts (idle=poll on a virtual machine)"}));
  m.write("proc/sys/kernel/version", "#1 SMP NOPREEMPT_X\n");
  EXPECT_EQ(read_machine(3, m.root()).preemption, "");
}

// Section 2 asks for the control CPU's SMT sibling to be turned off: a core it shares is said.
TEST(Machine, AControlCpuThatSharesItsCoreIsSaidWithItsSiblings) {
  MachineTree m;
  m.write({.osrelease = "6.1.0-28-rt-amd64\n", .realtime = "1\n", .isolated = "1-3\n", .nohz_full = "1-3\n"});
  m.write("sys/devices/system/cpu/cpu1/topology/thread_siblings_list", "1,3\n");
  m.write("sys/devices/system/cpu/cpu2/topology/thread_siblings_list", "0-3\n");
  EXPECT_EQ(read_machine(1, m.root()).smt_siblings, "3");
  EXPECT_EQ(machine_shortfalls(read_machine(1, m.root()), 1),
            std::vector<std::string>({"cpu 1 shares its core with cpu 3 (nosmt, or SMT off in the firmware)"}));
  EXPECT_EQ(read_machine(2, m.root()).smt_siblings, "0-1,3");
  // Not pinned, or a CPU whose topology is not said: no sibling to speak of.
  EXPECT_EQ(read_machine(-1, m.root()).smt_siblings, "");
  EXPECT_EQ(read_machine(3, m.root()).smt_siblings, "");
  m.write("sys/devices/system/cpu/cpu1/topology/thread_siblings_list", "garbage\n");
  EXPECT_EQ(read_machine(1, m.root()).smt_siblings, "");
}

// Section 2 keeps interrupts off the control CPU (irqaffinity=): the CPUs new interrupts go to are
// read from the kernel's hex mask, and the control CPU among them is said with the CPUs to give.
TEST(Machine, InterruptsThatMayGoToTheControlCpuAreSaid) {
  MachineTree m;
  m.write({.osrelease = "6.1.0-28-rt-amd64\n", .realtime = "1\n", .isolated = "1\n", .nohz_full = "1\n"});
  m.write("proc/irq/default_smp_affinity", "3\n");  // a kernel without irqaffinity= on two CPUs
  EXPECT_EQ(read_machine(1, m.root()).irq_default, "0-1");
  EXPECT_EQ(machine_shortfalls(read_machine(1, m.root()), 1),
            std::vector<std::string>({"interrupts on cpu 1 (irqaffinity=0)"}));
  EXPECT_EQ(machine_shortfalls(read_machine(-1, m.root()), -1),
            std::vector<std::string>({"the control thread on no CPU of its own (<control cpu>)"}));
  m.write("proc/irq/default_smp_affinity", "00000000,00000000,00000000,0000000f\n");
  EXPECT_EQ(read_machine(1, m.root()).irq_default, "0-3");
  m.write("proc/irq/default_smp_affinity", "ffffffff,fffffffd\n");  // all 64 but cpu 1
  EXPECT_EQ(read_machine(1, m.root()).irq_default, "0,2-63");
  EXPECT_TRUE(machine_shortfalls(read_machine(1, m.root()), 1).empty());
  m.write("proc/irq/default_smp_affinity", "0x3\n");  // not what the kernel writes: not judged
  EXPECT_EQ(read_machine(1, m.root()).irq_default, "");
}

// Section 2 also moves the interrupts already assigned when the machine boots: those the kernel
// delivers to the control CPU (their effective affinity; a kernel without it, where they may go)
// are named from /proc/interrupts, with how to move them and, for those the kernel keeps per CPU
// (managed, which refuse a new affinity), the boot parameter.
TEST(Machine, InterruptsRoutedToTheControlCpuAreNamed) {
  MachineTree m;
  m.write({.osrelease = "6.1.0-28-rt-amd64\n", .realtime = "1\n", .isolated = "1\n", .nohz_full = "1\n"});
  m.write("proc/irq/default_smp_affinity", "1\n");  // irqaffinity=0: new ones on cpu 0
  m.write("proc/interrupts",
          "           CPU0       CPU1       \n"
          "  0:         44          0   IO-APIC   2-edge      timer\n"
          " 24:          1          0  IO-APIC   5-edge      ACPI:Ged\n"
          " 26:          0       2817  IO-APIC   4-edge      ttyS0\n"
          " 45:     120345     330218  PCI-MSIX-0000:00:03.0   1-edge      enp0s3-rx-0\n"
          "NMI:          0          0   Non-maskable interrupts\n"
          "LOC:    3181425    2964470   Local timer interrupts\n");
  m.write("proc/irq/0/effective_affinity_list", "0\n");
  m.write("proc/irq/24/effective_affinity_list", "0\n");
  m.write("proc/irq/26/effective_affinity_list", "1\n");
  m.write("proc/irq/45/smp_affinity_list", "0-1\n");  // no effective affinity: where it may go
  const auto facts = read_machine(1, m.root());
  EXPECT_EQ(facts.irqs_on_control, (std::vector<MachineFacts::Irq>{{26, "ttyS0"}, {45, "enp0s3-rx-0"}}));
  EXPECT_EQ(facts.irq_cpus, "0-1");
  EXPECT_EQ(machine_shortfalls(facts, 1),
            std::vector<std::string>({"2 interrupts routed to cpu 1: 26 ttyS0, 45 enp0s3-rx-0 (echo 0 > "
                                      "/proc/irq/N/smp_affinity_list; those that refuse: isolcpus=managed_irq,1)"}));
  // Moved: nothing to say; the control thread not pinned: not judged.
  m.write("proc/irq/26/effective_affinity_list", "0\n");
  m.write("proc/irq/45/smp_affinity_list", "0\n");
  EXPECT_TRUE(machine_shortfalls(read_machine(1, m.root()), 1).empty());
  EXPECT_TRUE(read_machine(-1, m.root()).irqs_on_control.empty());
  // Many: four named, the rest counted; the CPUs to send them to.
  std::string many = "           CPU0       CPU1       CPU2       CPU3\n";
  for (int irq = 30; irq < 37; ++irq) {
    many += " " + std::to_string(irq) + ":   0   0   0   9  PCI-MSIX-0000:00:04.0  " + std::to_string(irq - 30) +
            "-edge  nvme0q" + std::to_string(irq - 30) + "\n";
    m.write("proc/irq/" + std::to_string(irq) + "/effective_affinity_list", "1\n");
  }
  m.write("proc/interrupts", many);
  EXPECT_EQ(machine_shortfalls(read_machine(1, m.root()), 1),
            std::vector<std::string>({"7 interrupts routed to cpu 1: 30 nvme0q0, 31 nvme0q1, 32 nvme0q2, 33 nvme0q3 "
                                      "and 3 more (echo 0,2-3 > /proc/irq/N/smp_affinity_list; those that refuse: "
                                      "isolcpus=managed_irq,1)"}));
  // A line that is not one: left out.
  m.write("proc/interrupts", "CPU0 CPU1\n 12 garbage\n:\n    \n\n 99999999999: 1 2 x\n");
  EXPECT_TRUE(read_machine(1, m.root()).irqs_on_control.empty());
  // A machine of many CPUs: a line of counts longer than any buffer, its name at the end.
  std::string wide = "";
  for (int c = 0; c < 256; ++c) wide += "       CPU" + std::to_string(c);
  wide += "\n 40:";
  for (int c = 0; c < 256; ++c) wide += "          7";
  wide += "  IR-PCI-MSI 524288-edge      enp1s0f0-TxRx-0\n";
  m.write("proc/interrupts", wide);
  m.write("proc/irq/40/effective_affinity_list", "1\n");
  const auto many_cpus = read_machine(1, m.root());
  EXPECT_EQ(many_cpus.irqs_on_control, (std::vector<MachineFacts::Irq>{{40, "enp1s0f0-TxRx-0"}}));
  EXPECT_EQ(many_cpus.irq_cpus, "0-255");
}

TEST(Machine, AMachineThatSaysNothingIsNotJudged) {
  MachineTree m;  // nothing below it
  const auto facts = read_machine(1, m.root());
  EXPECT_EQ(describe_machine(facts, 1),
            "kernel unknown, isolated cpus none, cpuidle unknown, no frequency scaling; unlike a control PC "
            "(docs/deployment.md section 2): cpu 1 not isolated (isolcpus=1)");
}

TEST(Machine, ThisMachineIsRead) {
  utsname u{};
  ASSERT_EQ(::uname(&u), 0);
  const auto facts = read_machine(-1);
  EXPECT_EQ(facts.kernel, u.release);
  EXPECT_EQ(facts.preemption.empty(), std::string(u.version).find("PREEMPT") == std::string::npos) << u.version;
}

}  // namespace
}  // namespace archangel::rt
