#include "archangel/shm/stderr_filter.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>

namespace archangel::shm {
namespace {

// The two lines each failed keep-alive of iceoryx 2.0.3 writes once RouDi is gone (seen on
// stderr after `kill -9` of iox-roudi).
const std::string kSendto =
    "./iceoryx_hoofs/source/posix_wrapper/unix_domain_socket.cpp:249 { iox::cxx::expected<iox::posix::IpcChannelError> "
    "iox::posix::UnixDomainSocket::timedSend(const std::string&, const iox::units::Duration&) const -> iox_sendto }  "
    ":::  [ 107 ]  Transport endpoint is not connected";
const std::string kLogic = "internal logic error in unix domain socket \"/tmp/roudi\" occurred";

std::atomic<std::int64_t> fake_now{0};
std::int64_t fake_clock() { return fake_now.load(); }

// std::cerr as iceoryx writes to it: unit-buffered, each insertion flushed.
struct Rig {
  explicit Rig(std::int64_t window_ns = RepeatedErrorFilter::kWindowNs)
      : filter(&out, window_ns, &fake_clock), err(&filter) {
    err.setf(std::ios::unitbuf);
    fake_now = 0;
  }
  // As posix_call.inl does: the pieces of one line, each flushed, then std::endl.
  void iceoryx_sendto() {
    err << "./iceoryx_hoofs/source/posix_wrapper/unix_domain_socket.cpp" << ":" << 249 << " { "
        << "iox::cxx::expected<iox::posix::IpcChannelError> iox::posix::UnixDomainSocket::timedSend(const "
           "std::string&, const iox::units::Duration&) const"
        << " -> " << "iox_sendto" << " }  :::  [ " << 107 << " ]  " << "Transport endpoint is not connected"
        << std::endl;
  }
  void iceoryx_logic() { err << "internal logic error in unix domain socket \"" << "/tmp/roudi" << "\" occurred" << std::endl; }
  [[nodiscard]] std::size_t count(const std::string& what) const {
    const std::string s = out.str();
    std::size_t n = 0;
    for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size())) ++n;
    return n;
  }
  std::stringbuf out;
  RepeatedErrorFilter filter;
  std::ostream err;
};

TEST(RepeatedErrorFilter, KnowsIceoryxsErrorLinesAndNoOthers) {
  EXPECT_TRUE(RepeatedErrorFilter::is_iceoryx_error(kSendto));
  EXPECT_TRUE(RepeatedErrorFilter::is_iceoryx_error(kLogic));
  EXPECT_TRUE(RepeatedErrorFilter::is_iceoryx_error("internal logic error in message queue \"/x\" occurred"));
  EXPECT_FALSE(RepeatedErrorFilter::is_iceoryx_error(""));
  EXPECT_FALSE(RepeatedErrorFilter::is_iceoryx_error("shared memory: iceoryx, the running RouDi (iox-roudi), app 'a'"));
  EXPECT_FALSE(RepeatedErrorFilter::is_iceoryx_error(
      "archangel run: warning: RouDi stopped answering (/tmp/roudi): the processes already connected still share"));
  EXPECT_FALSE(RepeatedErrorFilter::is_iceoryx_error("an internal logic error in our code"));
}

TEST(RepeatedErrorFilter, PassesEveryOtherLineAsWrittenAndAtOnce) {
  Rig rig;
  rig.err << "archangel run: started (pid " << 42 << "), archangel 0.1.0\n" << std::flush;
  rig.err << "shared memory: iceoryx, the running RouDi\n";
  EXPECT_EQ(rig.out.str(), "archangel run: started (pid 42), archangel 0.1.0\nshared memory: iceoryx, the running RouDi\n");
  // A partial line (a prompt, a progress line) is not held for its newline.
  rig.err << "progress: 10 s";
  EXPECT_EQ(rig.out.str().substr(rig.out.str().size() - 14), "progress: 10 s");
  rig.err << "\rprogress: 20 s" << '\n';
  // The same line again is not iceoryx's: shown every time.
  for (int i = 0; i < 3; ++i) rig.err << "warning: vision: no frame\n";
  EXPECT_EQ(rig.count("warning: vision: no frame\n"), 3U);
  rig.filter.summarise();
  EXPECT_EQ(rig.out.str(),
            "archangel run: started (pid 42), archangel 0.1.0\nshared memory: iceoryx, the running RouDi\n"
            "progress: 10 s\rprogress: 20 s\n"
            "warning: vision: no frame\nwarning: vision: no frame\nwarning: vision: no frame\n");
  EXPECT_EQ(rig.filter.suppressed_total(), 0U);
}

TEST(RepeatedErrorFilter, ShowsEachIceoryxErrorOnceAndSaysHowManyRepeatsItLeftOut) {
  Rig rig;
  rig.err << "archangel run: warning: RouDi stopped answering\n";
  for (int i = 0; i < 10; ++i) {
    fake_now += 300'000'000;  // iceoryx's keep-alive period
    rig.iceoryx_sendto();
    rig.iceoryx_logic();
    if (i == 4) rig.err << "sender robot-0: link ok\n";
  }
  EXPECT_EQ(rig.count(kSendto + "\n"), 1U) << rig.out.str();
  EXPECT_EQ(rig.count(kLogic + "\n"), 1U) << rig.out.str();
  EXPECT_EQ(rig.count("sender robot-0: link ok\n"), 1U) << rig.out.str();
  EXPECT_EQ(rig.count("iceoryx: "), 0U) << "said once a minute, or at the end";
  EXPECT_EQ(rig.filter.suppressed_total(), 18U);
  // Another errno is another line: shown.
  rig.err << "./iceoryx_hoofs/source/posix_wrapper/unix_domain_socket.cpp:249 { f -> iox_sendto }  :::  [ 111 ]  "
             "Connection refused"
          << std::endl;
  EXPECT_EQ(rig.count("Connection refused\n"), 1U);
  rig.filter.summarise();
  EXPECT_EQ(rig.count("iceoryx: 18 more error lines in the last 2 s, each a repeat of one above (not shown)\n"), 1U)
      << rig.out.str();
  rig.filter.summarise();  // nothing new: nothing said
  EXPECT_EQ(rig.count("iceoryx: "), 1U);
}

TEST(RepeatedErrorFilter, SaysTheRepeatsOnceAWindowWhileTheyGoOn) {
  Rig rig(10'000'000'000);
  rig.iceoryx_logic();
  for (int i = 0; i < 100; ++i) {  // 30 s of keep-alives
    fake_now += 300'000'000;
    rig.iceoryx_logic();
  }
  // The first repeat (0.3 s) opens a window, the one at 10.5 s closes it with the 35 counted; the
  // next runs from 10.8 s to 21 s; the last 30 (21.3 s to 30 s) are said at the end.
  EXPECT_EQ(rig.count(kLogic + "\n"), 1U) << rig.out.str();
  EXPECT_EQ(rig.count("iceoryx: 35 more error lines in the last 10 s"), 2U) << rig.out.str();
  EXPECT_EQ(rig.count("iceoryx: "), 2U) << rig.out.str();
  rig.filter.summarise();
  EXPECT_EQ(rig.count("iceoryx: 30 more error lines in the last 9 s"), 1U) << rig.out.str();
  EXPECT_EQ(rig.filter.suppressed_total(), 100U);
}

// iceoryx's logger colours each line whether or not stderr is a terminal; in the journal the
// escapes would show as `[0;90m`.
TEST(RepeatedErrorFilter, TakesTheColoursOutOfIceoryxsLogLinesWhenAskedTo) {
  const std::string coloured =
      "\033[0;90m2026-12-18 09:00:13.336 \033[0;1;31;103m[ Error ]\033[m: Could not send request via RouDi IPC channel "
      "interface.\n";
  const std::string plain = "2026-12-18 09:00:13.336 [ Error ]: Could not send request via RouDi IPC channel interface.\n";
  EXPECT_EQ(RepeatedErrorFilter::without_colours(coloured), plain);
  EXPECT_EQ(RepeatedErrorFilter::without_colours("no colour [0;90m here\n"), "no colour [0;90m here\n");
  EXPECT_EQ(RepeatedErrorFilter::without_colours("an escape \033[2J that is not a colour, and one cut \033[0;9"),
            "an escape \033[2J that is not a colour, and one cut \033[0;9");
  std::stringbuf out;
  RepeatedErrorFilter filter(&out, RepeatedErrorFilter::kWindowNs, &fake_clock, true);
  std::ostream log(&filter);  // std::clog: not unit-buffered
  log << "\033[0;90m2026-12-18 09:00:13.336 " << "\033[0;1;31;103m[ Error ]\033[m: " << "Could not send request via "
      << "RouDi IPC channel interface." << std::endl;
  log << coloured << std::flush;
  EXPECT_EQ(out.str(), plain + plain);
  std::stringbuf kept;
  RepeatedErrorFilter as_is(&kept, RepeatedErrorFilter::kWindowNs, &fake_clock);  // a terminal: colours stay
  std::ostream tty(&as_is);
  tty << coloured << std::flush;
  EXPECT_EQ(kept.str(), coloured);
}

// iceoryx's keep-alive thread and the process's own lines at once, both written piece by piece:
// no line of either is cut into the other (as std::cerr alone would), and the iceoryx line is
// still recognised.
TEST(RepeatedErrorFilter, KeepsEachThreadsLinesWhole) {
  Rig rig;
  std::thread keepalive([&] {
    for (int i = 0; i < 500; ++i) rig.iceoryx_sendto();
  });
  for (int i = 0; i < 500; ++i) rig.err << "archangel run: " << "line " << i << " of the daemon" << std::endl;
  keepalive.join();
  rig.filter.summarise();
  EXPECT_EQ(rig.count(kSendto + "\n"), 1U);
  for (int i = 0; i < 500; i += 97) {
    EXPECT_EQ(rig.count("archangel run: line " + std::to_string(i) + " of the daemon\n"), 1U) << i;
  }
  EXPECT_EQ(rig.count("archangel run: "), 500U);
  EXPECT_EQ(rig.filter.suppressed_total(), 499U);
}

}  // namespace
}  // namespace archangel::shm
