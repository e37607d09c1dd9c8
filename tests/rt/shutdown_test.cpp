// Shutdown by signal, in a real process: a child runs the runtime (three robots, two sender
// threads) writing every command to a pipe; the test sends it SIGTERM and checks from the other
// end of the pipe that every robot's last command is a stop, written before the process exited.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/runtime.hpp>
#include <archangel/rt/signals.hpp>

namespace archangel::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A real kernel pipe as the link: each command is one write(2) of less than PIPE_BUF, so the
// senders' writes never interleave.
class PipeTransport final : public Transport {
 public:
  explicit PipeTransport(int fd) : fd_(fd) {}
  WriteStatus write(const shm::Command& c) noexcept override {
    return ::write(fd_, &c, sizeof c) == static_cast<ssize_t>(sizeof c) ? WriteStatus::ok : WriteStatus::failed;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "pipe"; }

 private:
  int fd_;
};

class FreshVision final : public VisionSource {
 public:
  bool latest(shm::WorldFrame& out) noexcept override {
    out = shm::WorldFrame{};
    out.capture_time_ns = monotonic_ns() - 5 * kMs;
    for (std::uint32_t i = 0; i < 3; ++i) out.blue[i] = {1, 0, 0, i, 400, 300.0F + 400.0F * static_cast<float>(i), 0, 0, 0, 0};
    return true;
  }
};

[[noreturn]] void child(int fd) {
  ShutdownSignals::block();  // before any thread: every thread inherits the mask
  config::Diagnostics d;
  const std::vector<behaviours::SourceText> src{
      {"t.xml", R"(<behaviour name="g"><applicability value="1"/><execute><goto><absolute_position x="2000" y="760"/></goto></execute></behaviour>)"}};
  const auto table = behaviours::compile(behaviours::parse_behaviour_set(src, d), d);
  if (!table) _exit(10);
  config::RobotKindConfig kind;
  drivers::KindCommandGenerator gen(kind);
  Controller controller(*table, 200 * kMs);
  PipeTransport pipe(fd);
  std::vector<RobotLink> links;
  behaviours::RobotContext ctx;
  behaviours::set_field(config::FieldConfig{}, ctx);
  behaviours::set_kind(kind, ctx);
  for (std::uint32_t id = 0; id < 3; ++id) {
    ctx.id = id;
    controller.add_robot("r" + std::to_string(id), ctx, behaviours::motion_params(kind, config::FieldConfig{}), gen);
    links.push_back({&pipe, SequencerConfig{}, id < 2 ? "tower" : "", 10 * kMs});  // robots 0, 1 share a sender
  }
  RuntimeConfig cfg;
  cfg.control = {5 * kMs, 0, Overrun::skip, 0};
  cfg.fifo_allowed = false;
  FreshVision vision;
  Runtime rt(controller, vision, links, cfg);
  (void)rt.start();
  while (ShutdownSignals::wait(50 * kMs) == 0) {
  }
  rt.stop_and_join();
  for (const auto& s : rt.senders()) {
    for (std::size_t k = 0; k < s->robot_count(); ++k) {
      if (s->stats(k).final_stop_written.load() == 0) _exit(11);
    }
  }
  _exit(0);
}

TEST(Shutdown, SigtermStopsEveryRobotBeforeTheProcessExits) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    child(fds[1]);
  }
  close(fds[1]);
  std::map<std::uint16_t, std::vector<shm::Command>> got;
  bool signalled = false;
  const std::int64_t give_up = monotonic_ns() + 10'000 * kMs;
  shm::Command c;
  std::size_t have = 0;
  auto* bytes = reinterpret_cast<char*>(&c);
  while (monotonic_ns() < give_up) {
    // Once every robot has been driven for a while, ask the child to stop.
    if (!signalled && got.size() == 3 && got[0].size() > 10 && got[1].size() > 10 && got[2].size() > 10) {
      ASSERT_EQ(kill(pid, SIGTERM), 0);
      signalled = true;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = read(fds[0], bytes + have, sizeof c - have);
    if (n == 0) break;  // the child closed the pipe: it has exited
    ASSERT_GT(n, 0);
    have += static_cast<std::size_t>(n);
    if (have == sizeof c) {
      got[c.robot].push_back(c);
      have = 0;
    }
  }
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(signalled) << "the child never drove all three robots";
  ASSERT_TRUE(WIFEXITED(status)) << "the child did not exit normally";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "a final stop was not written";
  ASSERT_EQ(got.size(), 3u);
  for (auto& [robot, commands] : got) {
    ASSERT_FALSE(commands.empty());
    EXPECT_EQ(commands.back().kind, shm::CommandKind::stop) << "robot " << robot;
    EXPECT_EQ(commands[commands.size() - 2].kind, shm::CommandKind::velocity) << "robot " << robot;
    EXPECT_GT(commands.back().sequence, commands[commands.size() - 2].sequence);
  }
}

// Who sent a signal, as the daemon says it when it stops: another process by pid and name (one whose
// name has "roudi" in it is RouDi, which ends its processes when it shuts down), or this process.
TEST(Shutdown, ASignalSaysWhoSentIt) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // blocks the signals in a process of its own, not the test's
    close(fds[0]);
    ShutdownSignals::block();
    std::string said;
    const pid_t sender = fork();
    if (sender == 0) {
      prctl(PR_SET_NAME, "my-roudi", 0, 0, 0);
      kill(getppid(), SIGTERM);
      pause();  // runs on, as RouDi waits for the processes it ended, until it is killed
      _exit(0);
    }
    const ReceivedSignal from_other = ShutdownSignals::receive(5'000 * kMs);
    said += ShutdownSignals::describe(from_other) + "|" + (ShutdownSignals::from_roudi(from_other) ? "roudi" : "-") +
            "|" + std::to_string(sender) + "\n";
    kill(sender, SIGKILL);
    waitpid(sender, nullptr, 0);
    kill(getpid(), SIGHUP);
    const ReceivedSignal from_self = ShutdownSignals::receive(5'000 * kMs);
    said += ShutdownSignals::describe(from_self) + "|" + (ShutdownSignals::from_roudi(from_self) ? "roudi" : "-") + "\n";
    said += std::to_string(ShutdownSignals::receive(0).number) + "\n";  // none left
    (void)!write(fds[1], said.data(), said.size());
    _exit(0);
  }
  close(fds[1]);
  std::string got;
  char buf[256];
  for (ssize_t n = 0; (n = read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const auto bar = got.find('|', got.find('|') + 1);
  ASSERT_NE(bar, std::string::npos) << got;
  const std::string sender = got.substr(bar + 1, got.find('\n') - bar - 1);
  EXPECT_EQ(got, "SIGTERM from pid " + sender + " (my-roudi)|roudi|" + sender + "\nSIGHUP from this process|-\n0\n");
}

}  // namespace
}  // namespace archangel::rt
