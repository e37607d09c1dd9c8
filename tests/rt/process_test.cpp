// Process and thread set-up: what the report says as root and as an unprivileged user (best
// effort, said once with what to do), and thread policies actually applied.
#include <gtest/gtest.h>

#include <grp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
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

}  // namespace
}  // namespace archangel::rt
