// The shared-memory transport over a real iceoryx RouDi: in this process (the embedded default)
// and across processes (a forked child runs the RouDi, this process connects as a client), the
// newest-only subscription, a publisher that goes away and comes back, RouDi missing or doubled.
// These tests share /dev/shm and /tmp/roudi: CTest runs them one at a time (RESOURCE_LOCK).
#include <gtest/gtest.h>

#include <grp.h>
#include <poll.h>
#include <sys/stat.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <archangel/shm/messages.hpp>
#include <archangel/shm/middleware.hpp>

#include "alloc_counter.hpp"
#include "file_size_limit.hpp"

namespace archangel::shm {
namespace {

WorldFrame frame(std::uint64_t n) {
  WorldFrame f;
  f.frame_number = n;
  f.capture_time_ns = static_cast<std::int64_t>(n) * 1000;
  f.ball.found = 1;
  f.ball.x = static_cast<float>(n);
  return f;
}

TEST(Middleware, InProcessRouDiCarriesTheNewestFrameOnly) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Publisher<WorldFrame> pub(kWorldFrameTopic);
  Subscriber<WorldFrame> sub(kWorldFrameTopic);
  WorldFrame got;
  EXPECT_FALSE(sub.take_latest(got));  // nothing yet
  for (std::uint64_t n = 1; n <= 5; ++n) ASSERT_TRUE(pub.publish(frame(n)));
  ASSERT_TRUE(sub.take_latest(got));
  EXPECT_EQ(got.frame_number, 5u);  // the older ones were discarded, not queued
  EXPECT_FLOAT_EQ(got.ball.x, 5.0F);
  EXPECT_FALSE(sub.take_latest(got));  // nothing new since
  EXPECT_EQ(got.frame_number, 5u);     // and `got` is left as it was
  EXPECT_TRUE(sub.bytes().subscribed());
  EXPECT_TRUE(pub.bytes().has_subscribers());
  EXPECT_EQ(pub.bytes().published(), 5u);
}

TEST(Middleware, APublisherThatGoesAwayLeavesSilenceAndOneThatComesBackIsPickedUp) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Subscriber<WorldFrame> sub(kWorldFrameTopic);
  WorldFrame got;
  {
    Publisher<WorldFrame> pub(kWorldFrameTopic);
    ASSERT_TRUE(pub.publish(frame(1)));
    ASSERT_TRUE(sub.take_latest(got));
    EXPECT_EQ(got.frame_number, 1u);
  }
  // Gone: nothing new arrives (the controller sees the frame age and stops the robots).
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(sub.take_latest(got));
  Publisher<WorldFrame> again(kWorldFrameTopic);
  // The subscriber reconnects through RouDi's discovery loop (about every 100 ms).
  bool back = false;
  for (int i = 0; i < 100 && !back; ++i) {
    (void)again.publish(frame(100 + static_cast<std::uint64_t>(i)));
    usleep(20'000);
    back = sub.take_latest(got);
  }
  ASSERT_TRUE(back) << "the restarted publisher was not picked up";
  EXPECT_GE(got.frame_number, 100u);
}

// What RouDi's service registry says: a topic nobody publishes is not offered, one with a
// publisher is (once RouDi's discovery loop has registered it), and it is not once that one is gone.
// A publisher that publishes as fast as the subscriber takes cannot hold the taker (the control
// thread) in one take_latest: each takes at most a few samples, the newest of them.
TEST(Middleware, APublisherAsFastAsTheTakerCannotHoldItInOneTake) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Publisher<WorldFrame> pub(kWorldFrameTopic);
  Subscriber<WorldFrame> sub(kWorldFrameTopic);
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> published{0};
  std::thread flood([&] {
    for (std::uint64_t n = 1; !stop.load(std::memory_order_relaxed); ++n) {
      if (pub.publish(frame(n))) published.store(n, std::memory_order_relaxed);
    }
  });
  while (published.load() == 0) std::this_thread::yield();
  WorldFrame got;
  std::uint64_t most = 0;
  std::uint64_t calls = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < until) {
    const std::uint64_t before = sub.bytes().received();
    (void)sub.take_latest(got);
    most = std::max(most, sub.bytes().received() - before);
    ++calls;
  }
  stop = true;
  flood.join();
  EXPECT_GT(calls, 100U);
  EXPECT_LE(most, 4U) << "samples taken in one call";
  EXPECT_GT(got.frame_number, 0U);
}

TEST(Middleware, SaysWhetherATopicHasAPublisher) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  constexpr Topic kOther{"archangel", "test", "offered"};
  EXPECT_FALSE(mw.offered(kOther));
  EXPECT_FALSE(mw.offered(kWorldFrameTopic));
  const auto becomes = [&](bool wanted) {
    for (int i = 0; i < 100; ++i) {
      if (mw.offered(kOther) == wanted) return true;
      usleep(20'000);
    }
    return false;
  };
  {
    Publisher<WorldFrame> pub(kOther);
    EXPECT_TRUE(becomes(true));
    EXPECT_FALSE(mw.offered(kWorldFrameTopic)) << "only the topic published";
  }
  EXPECT_TRUE(becomes(false));
}

// A message that is often sent shorter than it is (like a cycle report), in the large chunks.
struct Big {
  std::uint32_t used;
  std::uint32_t n;
  char payload[8192];
};

TEST(Middleware, AShortMessageArrivesAsShortAsItWasSent) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Publisher<Big> pub(kCycleReportTopic);
  Subscriber<Big> sub(kCycleReportTopic);
  Big b{};
  b.used = 7;
  std::memcpy(b.payload, "header", 7);
  ASSERT_TRUE(pub.publish(b, 8 + 7));
  Big got{};
  EXPECT_EQ(sub.bytes().take_latest(&got, sizeof got), 15u);
  EXPECT_STREQ(got.payload, "header");
}

// A full-size publish leaves the next chunk loaned (BytePublisher::prepare): every frame must
// still arrive whole and as sent, a short message between full ones must still arrive short, and
// no chunk may be lost (far more messages than the pool's 64 large chunks).
TEST(Middleware, ThePreparedChunkCarriesEachFrameWholeAndNoChunkIsLost) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Publisher<Big> pub(kCycleReportTopic);
  Subscriber<Big> sub(kCycleReportTopic);
  Big b{};
  Big got{};
  for (std::uint32_t n = 1; n <= 2000; ++n) {
    b.n = n;
    std::memset(b.payload, static_cast<int>('a' + n % 26), sizeof b.payload);
    if (n % 3 == 0) {  // a short one: only `used` and `n` are sent
      b.used = 8;
      ASSERT_TRUE(pub.publish(b, 8)) << n;
      got = Big{};
      ASSERT_EQ(sub.bytes().take_latest(&got, sizeof got), 8u) << n;
      EXPECT_EQ(got.n, n);
      EXPECT_EQ(got.payload[0], 0) << "bytes past a short message's end arrived: " << n;
    } else {
      b.used = sizeof b;
      ASSERT_TRUE(pub.publish(b)) << n;
      got = Big{};
      ASSERT_EQ(sub.bytes().take_latest(&got, sizeof got), sizeof(Big)) << n;
      ASSERT_EQ(got.n, n);
      ASSERT_EQ(std::memcmp(got.payload, b.payload, sizeof b.payload), 0) << n;
    }
  }
  EXPECT_EQ(pub.bytes().published(), 2000u);
  EXPECT_EQ(pub.bytes().failed(), 0u);
  // send() without prepare() loans its own chunk; prepare() holds one for the next full send.
  b.n = 9999;
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(pub.prepare()) << i;  // holds one chunk, not 300
  ASSERT_TRUE(pub.send(b, 8));  // a short one loans its own beside the held one
  ASSERT_TRUE(sub.take_latest(got));
  ASSERT_TRUE(pub.send(b));
  ASSERT_TRUE(sub.take_latest(got));
  EXPECT_EQ(got.n, 9999u);
  ASSERT_TRUE(pub.send(b));  // nothing prepared: loans now
  EXPECT_EQ(pub.bytes().failed(), 0u);
}

TEST(Middleware, TakingAndPublishingAllocateNothing) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Publisher<WorldFrame> pub(kWorldFrameTopic);
  Subscriber<WorldFrame> sub(kWorldFrameTopic);
  WorldFrame f = frame(1);
  WorldFrame got;
  ASSERT_TRUE(pub.publish(f));
  ASSERT_TRUE(sub.take_latest(got));
  test::AllocationCounter::reset();
  std::uint64_t taken = 0;
  {
    test::CountAllocations armed;
    for (std::uint64_t n = 2; n < 5002; ++n) {
      f.frame_number = n;
      (void)pub.publish(f);
      taken += sub.take_latest(got) ? 1 : 0;
      (void)sub.take_latest(got);  // and a take with nothing new
    }
  }
  EXPECT_EQ(test::AllocationCounter::count(), 0u);
  EXPECT_EQ(taken, 5000u);
  EXPECT_EQ(got.frame_number, 5001u);
}

// A publisher of another version's world frame (another size): its frames are dropped and counted,
// and the frame taken before is left whole, not half overwritten.
TEST(Middleware, AFrameOfAnotherSizeIsDroppedAndTheLastWholeOneKept) {
  Middleware mw({RouDi::in_process, "archangel-test"});
  Subscriber<WorldFrame> sub(kWorldFrameTopic);
  WorldFrame got;
  {
    Publisher<WorldFrame> pub(kWorldFrameTopic);
    ASSERT_TRUE(pub.publish(frame(7)));
    ASSERT_TRUE(sub.take_latest_whole(got));
    EXPECT_EQ(got.frame_number, 7u);
  }
  BytePublisher other(kWorldFrameTopic, sizeof(WorldFrame) + 64);
  std::vector<unsigned char> bigger(sizeof(WorldFrame) + 64, 0xab);
  std::vector<unsigned char> smaller(sizeof(WorldFrame) / 2, 0xcd);
  for (int i = 0; i < 50 && !sub.bytes().subscribed(); ++i) usleep(10'000);
  ASSERT_TRUE(other.publish(bigger.data(), static_cast<std::uint32_t>(bigger.size())));
  EXPECT_FALSE(sub.take_latest_whole(got));
  ASSERT_TRUE(other.publish(smaller.data(), static_cast<std::uint32_t>(smaller.size())));
  EXPECT_FALSE(sub.take_latest_whole(got));
  EXPECT_EQ(sub.bytes().wrong_size(), 2u);
  EXPECT_EQ(got.frame_number, 7u);  // untouched
  EXPECT_FLOAT_EQ(got.ball.x, 7.0F);
  WorldFrame right = frame(8);
  ASSERT_TRUE(other.publish(&right, sizeof right));
  ASSERT_TRUE(sub.take_latest_whole(got));
  EXPECT_EQ(got.frame_number, 8u);
  EXPECT_EQ(sub.bytes().wrong_size(), 2u);
}

// Pools too small for a topic's largest message: iceoryx would abort the process at the first such
// loan; the publisher tries one at start and throws, naming the size and how to start RouDi, and the
// process and its other publishers go on.
TEST(Middleware, APublisherWhoseMessageFitsNoPoolIsRefusedAtStart) {
  MiddlewareConfig cfg{RouDi::in_process, "archangel-test"};
  cfg.small_chunk_bytes = 1024;
  cfg.small_chunks = 8;
  cfg.large_chunk_bytes = 2048;
  cfg.large_chunks = 4;
  Middleware mw(cfg);
  BytePublisher fits(kWorldFrameTopic, 2000);
  ByteSubscriber sub(kWorldFrameTopic, 2000);
  try {
    BytePublisher too_big(kCycleReportTopic, 4000);
    FAIL() << "a publisher whose messages fit no pool";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("RouDi has no memory pool whose chunks hold 4000 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("archangel/control/cycle_report"), std::string::npos) << what;
    EXPECT_NE(what.find("iox-roudi -c config/roudi.toml"), std::string::npos) << what;
  }
  char bytes[2000] = {};
  bytes[0] = 42;
  ASSERT_TRUE(fits.publish(bytes, sizeof bytes));
  char got[2000] = {};
  ASSERT_EQ(sub.take_latest(got, sizeof got), 2000u);
  EXPECT_EQ(got[0], 42);
  EXPECT_EQ(fits.failed(), 0u);
}

TEST(Middleware, WithoutARunningRouDiTheClientSaysHowToStartOne) {
  ASSERT_FALSE(Middleware::roudi_running()) << "a RouDi runs on this machine: this test needs none";
  try {
    Middleware mw({RouDi::external, "archangel-test"});
    FAIL() << "connected to no RouDi";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no iceoryx RouDi is running"), std::string::npos) << what;
    EXPECT_NE(what.find("iox-roudi"), std::string::npos) << what;
  }
}

// What in_process_needs says is what the RouDi creates: its two files in /dev/shm, byte for byte.
// With them there, a second start still has room (a RouDi replaces an earlier one's segments).
TEST(Middleware, AnInProcessRouDisSharedMemoryIsWhatItSaysItNeeds) {
  const MiddlewareConfig cfg{RouDi::in_process, "archangel-test"};
  const auto needs = Middleware::in_process_needs(cfg);
  EXPECT_GT(needs.management, 10'000'000U);
  EXPECT_GT(needs.pools, static_cast<std::uint64_t>(cfg.small_chunk_bytes) * cfg.small_chunks +
                             static_cast<std::uint64_t>(cfg.large_chunk_bytes) * cfg.large_chunks);
  Middleware mw(cfg);
  const group* g = ::getgrgid(::getegid());
  ASSERT_NE(g, nullptr);
  struct stat mgmt {};
  struct stat pools {};
  ASSERT_EQ(::stat("/dev/shm/iceoryx_mgmt", &mgmt), 0);
  ASSERT_EQ(::stat((std::string("/dev/shm/") + g->gr_name).c_str(), &pools), 0);
  EXPECT_EQ(static_cast<std::uint64_t>(mgmt.st_size), needs.management);
  EXPECT_EQ(static_cast<std::uint64_t>(pools.st_size), needs.pools);
  EXPECT_EQ(Middleware::in_process_room(cfg), "");
}

// A file size limit below a segment (ulimit -f, LimitFSIZE=) fails iceoryx's ftruncate, on which
// iceoryx 2.0.3 crashes: refused before, saying what the RouDi needs, what stops it, and what to do.
TEST(Middleware, AnInProcessRouDiThatAFileSizeLimitWouldStopIsRefusedAndSaysWhy) {
  const MiddlewareConfig cfg{RouDi::in_process, "archangel-test"};
  std::string what;
  std::string room;
  {
    const test::FileSizeLimit limit(1'000'000);
    ASSERT_TRUE(limit.ok());
    try {
      Middleware mw(cfg);
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    room = Middleware::in_process_room(cfg);
  }
  const auto needs = Middleware::in_process_needs(cfg);
  const auto mb = [](std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
    return std::string(text);
  };
  EXPECT_EQ(what.rfind("iceoryx's RouDi in this process needs " + mb(needs.management + needs.pools) +
                           " of shared memory in /dev/shm (a segment of " + mb(needs.management) + " and one of " +
                           mb(needs.pools) +
                           "), but this process may not make a file larger than 1.0 MB (its file size limit: ulimit "
                           "-f, a service's LimitFSIZE=): raise the limit, or connect to an external RouDi",
                       0),
            0U)
      << what;
  EXPECT_EQ(room, what);
  EXPECT_EQ(Middleware::in_process_room(cfg), "") << "with the limit as it was";
  Middleware after(cfg);  // and it starts
}

// A child process runs the in-process RouDi and a subscriber; this process connects to that RouDi
// as an ordinary client (the deployment case: one RouDi, several processes) and publishes.
TEST(Middleware, ProcessesShareFramesThroughOneRouDiAndASecondRouDiIsRefused) {
  int ready[2];
  int result[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(result), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(ready[0]);
    close(result[0]);
    try {
      Middleware mw({RouDi::in_process, "archangel-test-child"});
      Subscriber<WorldFrame> sub(kWorldFrameTopic);
      const char ok = 'r';
      if (write(ready[1], &ok, 1) != 1) _exit(3);
      WorldFrame got;
      for (int i = 0; i < 500; ++i) {  // up to 5 s
        if (sub.take_latest(got) && got.frame_number == 42) {
          const char yes = 'y';
          if (write(result[1], &yes, 1) != 1) _exit(4);
          break;
        }
        usleep(10'000);
      }
      usleep(200'000);  // let the client unregister before the RouDi goes
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(ready[1]);
  close(result[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  ASSERT_TRUE(Middleware::roudi_running());
  EXPECT_EQ(Middleware::probe_roudi(), Middleware::Probe::answers);
  // Another user (RouDi lets only its own connect): told so, not that no RouDi runs. Needs root to
  // become that user.
  if (::geteuid() == 0) {
    const pid_t other = fork();
    ASSERT_GE(other, 0);
    if (other == 0) {
      if (::setresgid(65534, 65534, 65534) != 0 || ::setresuid(65534, 65534, 65534) != 0) _exit(5);
      if (Middleware::probe_roudi() != Middleware::Probe::not_permitted || !Middleware::roudi_running()) _exit(6);
      for (const RouDi mode : {RouDi::external, RouDi::in_process}) {
        try {
          Middleware refused({mode, "archangel-test-other-user"});
          _exit(7);
        } catch (const std::runtime_error& e) {
          if (std::string(e.what()).find("/tmp/roudi refuses this user (permission denied)") == std::string::npos) {
            _exit(8);
          }
        }
      }
      _exit(0);
    }
    int other_status = 0;
    waitpid(other, &other_status, 0);
    EXPECT_TRUE(WIFEXITED(other_status) && WEXITSTATUS(other_status) == 0)
        << "as user 65534: exit " << WEXITSTATUS(other_status);
  }
  try {
    Middleware second({RouDi::in_process, "archangel-test"});
    ADD_FAILURE() << "a second RouDi was started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already running"), std::string::npos) << e.what();
  }
  bool delivered = false;
  {
    Middleware client({RouDi::external, "archangel-test-parent"});
    Publisher<WorldFrame> pub(kWorldFrameTopic);
    for (int i = 0; i < 300 && !delivered; ++i) {
      (void)pub.publish(frame(42));
      pollfd p{result[0], POLLIN, 0};
      if (poll(&p, 1, 10) == 1 && read(result[0], &c, 1) == 1 && c == 'y') delivered = true;
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(delivered) << "the frame did not cross from this process to the child";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

}  // namespace
}  // namespace archangel::shm
