// systemd's notification protocol, against a real AF_UNIX datagram socket standing in for systemd:
// each message one datagram, to a path or an abstract name; what the environment says; a socket
// that is not there said, never fatal; and when the watchdog is petted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <archangel/drivers/service_notify.hpp>

#include "fake_systemd.hpp"

namespace archangel::drivers {
namespace {

constexpr std::int64_t kMs = 1'000'000;

using test::FakeSystemd;

std::string scratch_socket(const char* tag) {
  return (std::filesystem::temp_directory_path() / ("archangel-notify-" + std::string(tag) + "-" +
                                                    std::to_string(::getpid()) + ".sock"))
      .string();
}

TEST(ServiceNotifier, SendsEachMessageAsOneDatagramToAPathOrAnAbstractName) {
  for (const std::string& name : {scratch_socket("path"), "@archangel-notify-test-" + std::to_string(::getpid())}) {
    FakeSystemd systemd(name);
    ASSERT_TRUE(systemd.bound()) << name;
    ServiceNotifier n(name, 0);
    EXPECT_TRUE(n.active());
    ASSERT_TRUE(n.send("READY=1\nSTATUS=running: 1 robot")) << n.error();
    ASSERT_TRUE(n.send("WATCHDOG=1")) << n.error();
    EXPECT_EQ(systemd.next(), "READY=1\nSTATUS=running: 1 robot") << name;
    EXPECT_EQ(systemd.next(), "WATCHDOG=1") << name;
    EXPECT_TRUE(n.error().empty());
  }
}

TEST(ServiceNotifier, OutsideSystemdThereIsNothingToDo) {
  ServiceNotifier n;
  EXPECT_FALSE(n.active());
  EXPECT_EQ(n.watchdog_ns(), 0);
  EXPECT_TRUE(n.send("READY=1"));
}

TEST(ServiceNotifier, ASocketThatIsNotThereIsSaidAndTheNextSendTriesAgain) {
  const std::string path = scratch_socket("later");
  ServiceNotifier n(path, 0);
  EXPECT_FALSE(n.send("READY=1"));
  EXPECT_EQ(n.error(), "cannot notify systemd at " + path + ": No such file or directory");
  FakeSystemd systemd(path);  // there now (systemd re-executed itself, say)
  ASSERT_TRUE(systemd.bound());
  EXPECT_TRUE(n.send("STATUS=again")) << n.error();
  EXPECT_EQ(systemd.next(), "STATUS=again");
  EXPECT_TRUE(n.error().empty());
  ServiceNotifier relative("run/notify", 0);
  EXPECT_FALSE(relative.send("READY=1"));
  EXPECT_NE(relative.error().find("cannot notify systemd at run/notify: not a socket path"), std::string::npos)
      << relative.error();
  ServiceNotifier too_long("/" + std::string(200, 'x'), 0);
  EXPECT_FALSE(too_long.send("READY=1"));
}

TEST(ServiceNotifier, TheEnvironmentNamesTheSocketAndTheWatchdogOfThisProcess) {
  ::setenv("NOTIFY_SOCKET", "/run/systemd/notify", 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::unsetenv("WATCHDOG_PID");
  auto n = ServiceNotifier::from_environment();
  EXPECT_EQ(n.socket(), "/run/systemd/notify");
  EXPECT_EQ(n.watchdog_ns(), 2000 * kMs);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_EQ(ServiceNotifier::from_environment().watchdog_ns(), 2000 * kMs);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);  // meant for another process
  EXPECT_EQ(ServiceNotifier::from_environment().watchdog_ns(), 0);
  ::unsetenv("WATCHDOG_PID");
  for (const char* bad : {"0", "-5", "2s", "", "99999999999999999999999"}) {
    ::setenv("WATCHDOG_USEC", bad, 1);
    EXPECT_EQ(ServiceNotifier::from_environment().watchdog_ns(), 0) << bad;
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  EXPECT_FALSE(ServiceNotifier::from_environment().active());
}

TEST(WatchdogPacer, PetsEveryHalfIntervalOnlyWhileThereIsProgress) {
  WatchdogPacer p(1000 * kMs);
  EXPECT_FALSE(p.due(0, 0));  // the first look only starts the clock
  EXPECT_FALSE(p.due(400 * kMs, 40));
  EXPECT_TRUE(p.due(500 * kMs, 50));
  EXPECT_FALSE(p.stalled());
  EXPECT_FALSE(p.due(700 * kMs, 70));
  EXPECT_TRUE(p.due(1000 * kMs, 100));
  EXPECT_FALSE(p.due(1500 * kMs, 100)) << "no cycle for half an interval: not petted";
  EXPECT_TRUE(p.stalled());
  EXPECT_FALSE(p.due(1700 * kMs, 120)) << "not yet its time";
  EXPECT_TRUE(p.due(2000 * kMs, 150)) << "cycling again";
  EXPECT_FALSE(p.stalled());
  WatchdogPacer none(0);
  EXPECT_FALSE(none.due(0, 0));
  EXPECT_FALSE(none.due(10'000 * kMs, 5));
}

}  // namespace
}  // namespace archangel::drivers
