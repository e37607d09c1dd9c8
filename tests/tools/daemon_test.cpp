// The control-PC daemon end to end, every part real, everything on 127.0.0.1: a UDP sender plays a
// scripted scene as SSL-Vision packets -> `archangel run`'s vision thread -> iceoryx (its
// in-process RouDi) -> the control thread -> the sender -> grSim command packets caught by a UDP
// receiver here. `archangel status` reads the daemon's status from shared memory meanwhile, and
// SIGTERM stops it with a stop for the robot.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/shm/middleware.hpp>
#include <archangel/shm/stderr_filter.hpp>

#include "fake_systemd.hpp"
#include "grsim_packet.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "run_process.hpp"
#include "test_paths.hpp"
#include "text_files.hpp"
#include "udp_peer.hpp"

namespace archangel {
namespace {

namespace fs = std::filesystem;

// How long the daemon may take to start (to its first control cycle): 1.5 s in a build that runs on
// the control PC. Under a sanitizer every start-up is slower: 1.7 s measured under ThreadSanitizer
// and under ASan beside the rest of the suite.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr double kStartUpSeconds = 4.0;
#else
constexpr double kStartUpSeconds = 1.5;
#endif

// Asks `archangel status --json --timeout <wait_s>` until what it says is `done`: the seconds since
// `launch_ns` then, or -1 if that did not come within 30 s of it or `gone` says it cannot come any
// more (the process ended). A test whose scene must find a daemon or a vision process running
// waits for it first: a start-up takes a moment (a RouDi, threads), and under a sanitizer on a
// loaded machine a second more.
double status_says_after(std::int64_t launch_ns, const char* wait_s,
                         const std::function<bool(const test::ProcessResult&)>& done,
                         const std::function<bool()>& gone = {}) {
  const auto since = [&] { return static_cast<double>(rt::monotonic_ns() - launch_ns) * 1e-9; };
  while (since() < 30.0) {
    if (done(test::run_process({ARCHANGEL_CLI, "status", "--json", "--timeout", wait_s}))) return since();
    if (gone && gone()) return -1.0;
    rt::sleep_until(rt::monotonic_ns() + 50'000'000);
  }
  return -1.0;
}

// Until the daemon runs: its first status comes once its threads have started. With `pid`, that
// daemon's status, not one of another daemon on the same RouDi (a developer's, left running).
double daemon_runs_after(std::int64_t launch_ns, int pid = 0, const std::function<bool()>& gone = {}) {
  return status_says_after(
      launch_ns, "1",
      [pid](const test::ProcessResult& r) {
        const auto j = nlohmann::json::parse(r.out, nullptr, false);
        return r.status == 0 && j.is_object() && j.value("running", false) && (pid == 0 || j.value("pid", 0) == pid);
      },
      gone);
}

// Until a vision process runs, without a daemon: the status says what it hears (with `pid`, of
// that process).
double vision_process_runs_after(std::int64_t launch_ns, int pid = 0, const std::function<bool()>& gone = {}) {
  const std::string says = "the vision process (pid " + (pid == 0 ? std::string() : std::to_string(pid));
  return status_says_after(
      launch_ns, "0.2", [says](const test::ProcessResult& r) { return r.err.find(says) != std::string::npos; }, gone);
}

// `archangel <argv>` (the daemon, or a vision process) on a thread of the test, until stop(): the
// test's SIGTERM, or one after 60 s if the test went wrong before it, so that nothing hangs.
class DaemonRun {
 public:
  explicit DaemonRun(std::vector<std::string> argv)
      : launch_(rt::monotonic_ns()), thread_([this, argv = std::move(argv)] {
          result_ = test::run_process(argv, {{0, [this](int pid) { pid_.store(pid); }},
                                             {60'000, [](int pid) { ::kill(pid, SIGTERM); }}});
          ended_.store(true);
        }) {}
  DaemonRun(const DaemonRun&) = delete;
  DaemonRun& operator=(const DaemonRun&) = delete;
  ~DaemonRun() { (void)stop(); }

  // Until its own status says it runs (-1: it ended first, or 30 s passed).
  [[nodiscard]] double wait_until_running() const {
    return daemon_runs_after(launch_, started_pid(), [this] { return ended_.load(); });
  }
  [[nodiscard]] double wait_until_vision_runs() const {
    return vision_process_runs_after(launch_, started_pid(), [this] { return ended_.load(); });
  }
  [[nodiscard]] std::int64_t launch_ns() const { return launch_; }
  // `sig` to it while it runs (SIGHUP: reload), without waiting.
  void signal(int sig) const {
    const int pid = started_pid();
    if (pid > 0 && !ended_.load()) ::kill(pid, sig);
  }
  // `signal` (once), then what it did, once it has ended.
  const test::ProcessResult& stop(int signal = SIGTERM) {
    if (thread_.joinable()) {
      const int pid = started_pid();
      if (pid > 0 && !ended_.load()) ::kill(pid, signal);
      thread_.join();
    }
    return result_;
  }

 private:
  // Its pid once run_process has started it (0 if it ended before that was said).
  [[nodiscard]] int started_pid() const {
    while (pid_.load() == 0 && !ended_.load()) rt::sleep_until(rt::monotonic_ns() + 1'000'000);
    return pid_.load();
  }

  std::int64_t launch_;
  std::atomic<int> pid_{0};  // set by the first event, at 0
  std::atomic<bool> ended_{false};
  test::ProcessResult result_;
  std::thread thread_;
};

// A UDP port nobody listens on now (bound, read, released).
std::uint16_t free_port() {
  drivers::UdpReceiver probe(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  return probe.port();
}

struct Command {
  double t = 0;  // s since the scene started
  float vx = 0, vy = 0, omega = 0, kick = 0;
};

class Daemon : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("archangel-daemon-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // status_port: where grSim would say the robot's status (0: not read).
  std::string write_config(std::uint16_t vision_port, std::uint16_t grsim_port, std::uint16_t status_port = 0) {
    const std::string src = test::source_dir();
    const std::string path = (dir_ / "control-pc.xml").string();
    std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << src << R"(/behaviours/library/goal_scoring"/>
  <vision source="udp" address="127.0.0.1" port=")" << vision_port << R"(" scale="1"/>
  <shm roudi="in_process" app_name="archangel_e2e"/>
  <control period_us="10000" vision_timeout_ms="200"/>
  <robot name="striker" team="blue" id="3" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port=")" << grsim_port << R"(" status_port=")" << status_port
                        << R"(" interval_ms="10" keep_alive_ms="100" stop_after_ms="500"/>
  </robot>
</archangel>
)";
    return path;
  }

  // The goal-scoring set with vision on a UDP port nobody sends to (every robot stands: stop
  // commands), in an in-process RouDi named app_name, and `rest` (robots, links, more settings).
  std::string write_unheard_config(const std::string& file, const std::string& app_name, const std::string& rest) {
    const std::string src = test::source_dir();
    const std::string path = (dir_ / file).string();
    std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << src << R"(/behaviours/library/goal_scoring"/>
  <vision source="udp" address="127.0.0.1" port=")" << free_port() << R"("/>
  <shm roudi="in_process" app_name=")" << app_name << R"("/>)" << rest << R"(
</archangel>
)";
    return path;
  }

  // The deployment shape: the daemon on the frames of a vision process (`archangel vision`) that
  // listens on vision_port, in the daemon's RouDi named app_name.
  std::string write_split_config(std::uint16_t vision_port, std::uint16_t grsim_port, const std::string& app_name) {
    const std::string src = test::source_dir();
    const std::string path = (dir_ / "split.xml").string();
    std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << src << R"(/behaviours/library/goal_scoring"/>
  <vision source="shm" address="127.0.0.1" port=")" << vision_port << R"("/>
  <shm roudi="in_process" app_name=")" << app_name << R"("/>
  <robot name="striker" team="blue" id="3" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port=")" << grsim_port << R"(" interval_ms="10"/>
  </robot>
</archangel>
)";
    return path;
  }

  fs::path dir_;
};

// Behaviour frame (corner origin, 2740 x 1520) -> vision frame (centre origin).
drivers::SslObject at(float bx, float by, float orientation, std::uint32_t id = 0) {
  return {id, bx - 1370.0F, by - 760.0F, orientation, 1.0F};
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

TEST_F(Daemon, DrivesTowardsTheBallKicksWhenLinedUpAndStopsWhenVisionStops) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::uint16_t vision_port = free_port();
  const std::uint16_t status_port = free_port();
  const std::string config = write_config(vision_port, grsim.port(), status_port);

  // The daemon, until SIGTERM 1.7 s after the scene: 0.7 s after camera 0 (below) has been silent for
  // 1 s. The daemon says it from the vision thread's counters as they are, within its 5 ms pace (the
  // status snapshot, taken once a second, could say it after the stop).
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", config});

  // The scene, from when the daemon runs, at 60 frames a second, two cameras (the robot is seen by
  // both, as near an axis):
  //   0.0 - 3.0 s  robot at (700, 760) facing +x, ball at (1500, 760): behind the ball, lined up
  //                with their goal at x = 2740, but 800 mm away;
  //   3.0 - 5.0 s  robot at (1365, 760), touching the ball: lined up and close;
  //   5.0 s -      no more packets (camera 1 stops at 3.5 s already).
  // From 2.6 s a second vision system (another field of the lab, from 127.0.0.2) sends to the same
  // port, its robot 3 elsewhere: its datagrams are dropped, said, and the robot still kicks.
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  drivers::UdpSender other_field(drivers::UdpEndpoint{"127.0.0.1", vision_port, "127.0.0.2"});
  // grSim's robot status (from 127.0.0.1, the link's address): at 0.5 s robot 3 touches the ball
  // and kicks; half a second later it still touches it. Another program's (from 127.0.0.2) is
  // dropped. The first is sent once the daemon has sent a command (its status port is open by
  // then): a daemon slow to start (a sanitizer on a loaded machine) missed one sent at 0.5 s.
  drivers::UdpSender grsim_status(drivers::UdpEndpoint{"127.0.0.1", status_port, "0.0.0.0"});
  drivers::UdpSender other_status(drivers::UdpEndpoint{"127.0.0.1", status_port, "127.0.0.2"});
  const auto robot_status = [](bool kick) {
    grsim::Robots_Status st;
    auto* r = st.add_robots_status();
    r->set_robot_id(3);
    r->set_infrared(true);
    r->set_flat_kick(kick);
    r->set_chip_kick(false);
    return st.SerializeAsString();
  };
  int statuses_sent = 0;
  double first_status_t = 0;
  std::vector<Command> commands;
  std::atomic<int> commands_heard{0};
  std::atomic<bool> listening{true};
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  const std::int64_t start = rt::monotonic_ns();
  std::thread listener([&] {
    unsigned char buf[512];
    while (listening.load()) {
      const auto d = grsim.receive(buf, sizeof buf, 50);
      if (!d.ready) continue;
      grsim::grSim_Packet p;
      if (!p.ParseFromArray(buf, static_cast<int>(d.size)) || p.commands().robot_commands_size() != 1) continue;
      const auto& r = p.commands().robot_commands(0);
      if (r.id() != 3 || p.commands().isteamyellow()) continue;
      commands.push_back({static_cast<double>(rt::monotonic_ns() - start) * 1e-9, r.veltangent(), r.velnormal(),
                          r.velangular(), r.kickspeedx()});
      commands_heard.store(1, std::memory_order_release);
    }
  });

  std::uint32_t frame = 0;
  test::ProcessResult status;  // asked on its own thread: the scene goes on meanwhile
  std::thread asking;
  for (;;) {
    const double t = static_cast<double>(rt::monotonic_ns() - start) * 1e-9;
    if (t >= 5.0) break;
    drivers::SslScene s;
    s.frame_number = ++frame;
    s.t_capture = t;
    s.t_sent = t;
    s.balls.push_back(at(1500, 760, 0));
    s.blue.push_back(t < 3.0 ? at(700, 760, 0, 3) : at(1365, 760, 0, 3));
    s.camera_id = 0;
    // Now and then with a geometry, as grSim sends: its 12 x 9 m field, which this configuration's
    // scale="1" does not fit onto the behaviour field (said once).
    s.with_geometry = frame % 60 == 1;
    s.geometry.field_length = 12000;
    s.geometry.field_width = 9000;
    const std::string a = drivers::encode_ssl(s);
    EXPECT_TRUE(vision.send(a.data(), a.size()));
    s.with_geometry = false;
    s.camera_id = 1;
    s.balls.clear();
    const std::string b = drivers::encode_ssl(s);
    if (t < 3.5) {  // then camera 1 stops, 1.5 s before camera 0
      EXPECT_TRUE(vision.send(b.data(), b.size()));
    }
    if (t > 2.6) {
      s.blue = {at(400, 300, 3.1F, 3)};
      s.balls = {at(2000, 1200, 0)};
      const std::string c = drivers::encode_ssl(s);
      EXPECT_TRUE(other_field.send(c.data(), c.size()));
    }
    if ((statuses_sent == 0 && t > 0.5 && commands_heard.load(std::memory_order_acquire) != 0) ||
        (statuses_sent == 1 && t > first_status_t + 0.5)) {
      const std::string st = robot_status(statuses_sent == 0);
      EXPECT_TRUE(grsim_status.send(st.data(), st.size()));
      EXPECT_TRUE(other_status.send(st.data(), st.size()));
      if (statuses_sent == 0) first_status_t = t;
      ++statuses_sent;
    }
    if (!asking.joinable() && t > 2.5) {
      asking = std::thread([&] { status = test::run_process({ARCHANGEL_CLI, "status", "--json", "--timeout", "3"}); });
    }
    rt::sleep_until(start + static_cast<std::int64_t>(frame) * 16'666'667);
  }
  const std::int64_t vision_stopped_ns = rt::monotonic_ns();
  const double vision_stopped = static_cast<double>(vision_stopped_ns - start) * 1e-9;
  asking.join();
  rt::sleep_until(vision_stopped_ns + 1'700'000'000);
  const test::ProcessResult& daemon = run.stop();
  listening = false;
  listener.join();
  EXPECT_EQ(status.status, 0) << status.err;
  const std::string& status_json = status.out;

  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_NE(daemon.err.find("vision: thread receiving SSL-Vision on"), std::string::npos) << daemon.err;
  // Who sent it: this test (the process that ran the daemon).
  EXPECT_NE(daemon.err.find("archangel run: SIGTERM from pid " + std::to_string(::getpid()) + " ("),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("): stopped every robot\n"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("final stop written"), std::string::npos) << daemon.err;
  ASSERT_FALSE(commands.empty()) << daemon.err;
  EXPECT_NE(daemon.err.find(", from the first sender heard -> shared memory\n"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("archangel run: warning: vision: "), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find(" datagrams from another sender (127.0.0.2) dropped: two vision systems send to this group "
                            "and port, and the frames come from the first heard (127.0.0.1); say which is this "
                            "field's with <vision sender=\"...\">\n"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("oversized; sender 127.0.0.1 (the first heard)\n"), std::string::npos) << daemon.err;
  // Camera 1 stopped at 3.5 s, camera 0 (and the whole scene) at 5 s: each said as it happened.
  EXPECT_NE(daemon.err.find("archangel run: warning: vision: camera 1 has sent no detection for over 1 s while the "
                            "others send: its part of the field is not seen"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("archangel run: warning: vision: camera 0 silent for over 1 s: the vision system sends no "
                            "detections"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("vision: cameras 0 1\n"), std::string::npos) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "archangel run: warning: vision: the vision field is 12000 x 9000 mm (geometry "
                                    "packet): at <vision scale=\"1\"> it is 12000 x 9000 mm in the behaviour frame, "
                                    "whose <field> is 2740 x 1520 mm: scale=\"0.228\" puts its length onto it, "
                                    "scale=\"0\" fits it from the geometry\n"),
            1U)
      << daemon.err;

  // Phase 1: driven forwards, towards the ball, without kicking (too far, goal scoring change 4).
  int forward = 0, phase1 = 0, kicks_far = 0;
  for (const auto& c : commands) {
    if (c.t < 1.0 || c.t > 2.9) continue;
    ++phase1;
    if (c.vx > 0.1F && std::fabs(c.vy) < c.vx) ++forward;
    if (c.kick > 0) ++kicks_far;
  }
  ASSERT_GT(phase1, 50) << "a command every sender interval";
  EXPECT_GT(forward, phase1 * 8 / 10) << "the robot is driven towards the ball";
  EXPECT_EQ(kicks_far, 0);

  // Phase 2: lined up and close: a kick.
  int kicks = 0;
  for (const auto& c : commands) {
    if (c.t > 3.0 && c.t < 5.0 && c.kick > 0) ++kicks;
  }
  EXPECT_GT(kicks, 0) << "kicks when lined up";

  // Phase 3: frames stopped at `vision_stopped`; within the vision timeout (200 ms) and a couple of
  // cycles every command is a stop, until SIGTERM.
  int after = 0, moving_late = 0;
  for (const auto& c : commands) {
    if (c.t < vision_stopped + 0.3) continue;
    ++after;
    if (c.vx != 0 || c.vy != 0 || c.omega != 0 || c.kick != 0) ++moving_late;
  }
  EXPECT_GT(after, 0) << "stops keep being sent";
  EXPECT_EQ(moving_late, 0) << "stale vision stops the robot";
  EXPECT_EQ(commands.back().vx, 0.0F);

  // `archangel status` saw the running daemon through shared memory.
  ASSERT_FALSE(status_json.empty());
  const auto j = nlohmann::json::parse(status_json);
  EXPECT_TRUE(j["running"].get<bool>());
  EXPECT_GT(j["cycles"].get<std::uint64_t>(), 50U);
  EXPECT_GT(j["vision"]["frames"].get<std::uint64_t>(), 30U);
  EXPECT_EQ(j["vision"]["unpublished"].get<std::uint64_t>(), 0U);  // every frame found a chunk
  EXPECT_EQ(j["vision"]["wrong_size"].get<std::uint64_t>(), 0U);   // and was of this build's size
  EXPECT_EQ(j["vision"]["sender"], "127.0.0.1");
  EXPECT_FALSE(j["vision"]["sender_configured"].get<bool>());
  ASSERT_EQ(j["robots"].size(), 1U);
  // The configuration it runs, as it said at start-up.
  EXPECT_TRUE(fs::equivalent(j["configuration"]["file"].get<std::string>(), config)) << status_json;
  EXPECT_TRUE(j["configuration"]["source_hash"].is_string()) << status_json;
  EXPECT_EQ(j["robots"][0]["name"], "striker");
  EXPECT_NE(j["robots"][0]["link"].get<std::string>().find("grSim 127.0.0.1"), std::string::npos);
  EXPECT_NE(j["robots"][0]["behaviour"].get<std::string>().find("shooting"), std::string::npos);
  EXPECT_TRUE(j["robots"][0]["replans"].is_number_unsigned());  // counted by Controller.CountsEachRobotsPathReplans
  EXPECT_EQ(j["robots"][0]["link_answers"], nlohmann::json::parse(R"({"answers":2,"errors":0,"ball_contact":true})"))
      << "grSim's robot status, its own two (the other program's dropped): " << status_json;
  EXPECT_NE(daemon.err.find("grSim robot status: UDP port " + std::to_string(status_port) + " for striker\n"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("robot 'striker': grSim said its status 2 times on UDP port " + std::to_string(status_port) +
                            " (flat kicks 1, chips 0; ball contact yes last)\n"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("grSim robot status on UDP port " + std::to_string(status_port) +
                            ": 2 datagrams from grSim, 0 of them malformed; 2 from another sender dropped\n"),
            std::string::npos)
      << daemon.err;
}

// Frame `frame` at `t` s: the ball at (1500, 760), blue robot 3 behind it at (700, 760), facing +x.
drivers::SslScene ball_and_striker(std::uint32_t frame, double t) {
  drivers::SslScene s;
  s.frame_number = frame;
  s.t_capture = t;
  s.t_sent = t;
  s.balls.push_back(at(1500, 760, 0));
  s.blue.push_back(at(700, 760, 0, 3));
  return s;
}

// Robots that stand for want of vision are said, with why, once they have stood 2 s, and the frames
// that set them driving again. Nothing at first (no sender on the port) until the daemon's status
// says its robots have stood over 2 s (its start-up is slower under a sanitizer on a loaded
// machine: a schedule from the launch would send the frames before the warning is due), then frames
// for 1 s, then for 3 s only datagrams that are not SSL-Vision (another program on the port).
TEST_F(Daemon, RobotsStandingForWantOfVisionAreSaidWithWhatCame) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::uint16_t vision_port = free_port();
  const std::string config = write_config(vision_port, grsim.port());
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", config});
  const auto since_launch = [&] { return static_cast<double>(rt::monotonic_ns() - run.launch_ns()) * 1e-9; };
  test::ProcessResult status;  // asked while the robots stand, before anything came
  (void)status_says_after(run.launch_ns(), "3", [&](const test::ProcessResult& r) {
    const auto js = nlohmann::json::parse(r.out, nullptr, false);
    if (r.status != 0 || !js.is_object() || js.value("standing_s", 0.0) <= 2.1) return false;
    status = r;
    return true;
  });
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  const double frames_from = since_launch();
  std::uint32_t frame = 0;
  for (double t = frames_from; t < frames_from + 4.0; t = since_launch()) {
    if (t < frames_from + 1.0) {  // a robot and the ball, seen
      const std::string bytes = drivers::encode_ssl(ball_and_striker(++frame, t));
      EXPECT_TRUE(vision.send(bytes.data(), bytes.size()));
    } else {  // not SSL-Vision
      const std::string junk = "this is not an SSL-Vision packet";
      EXPECT_TRUE(vision.send(junk.data(), junk.size()));
    }
    rt::sleep_until(rt::monotonic_ns() + 16'666'667);
  }
  const double stopped_at = since_launch();
  const test::ProcessResult& daemon = run.stop();
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  ASSERT_EQ(status.status, 0) << status.err;
  // The status says for how long (as of its last second, published once a second): over 2.1 s, which
  // it waited for, and less than a second more.
  const auto js = nlohmann::json::parse(status.out);
  EXPECT_GT(js["standing_s"].get<double>(), 2.1) << status.out;
  EXPECT_LT(js["standing_s"].get<double>(), 3.5) << status.out;
  const std::string port = "UDP 127.0.0.1:" + std::to_string(vision_port);
  const std::string first = "archangel run: warning: every robot stands: no fresh world frame in the 2.0";
  const std::string nothing = " s since the start: nothing has come on " + port +
                              ": is grSim or ssl-vision sending there (grSim's vision port is 10020, ssl-vision's "
                              "10006)? The firewall must let UDP " + std::to_string(vision_port) + " in\n";
  const std::string again = "archangel run: vision: fresh world frames again after ";
  const std::string junk = "archangel run: warning: every robot stands: no fresh world frame for 2.0";
  const std::string why = " datagrams on " + port +
                          " was an SSL-Vision packet (malformed or oversized): is another program sending to this "
                          "port?\n";
  EXPECT_EQ(occurrences(daemon.err, first), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, nothing), 1U) << daemon.err;
  EXPECT_EQ(daemon.err.find("multicast"), std::string::npos) << daemon.err;  // 127.0.0.1 is joined on no interface
  EXPECT_EQ(occurrences(daemon.err, again), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, junk), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, why), 1U) << daemon.err;
  EXPECT_LT(daemon.err.find(first), daemon.err.find(again)) << daemon.err;
  EXPECT_LT(daemon.err.find(again), daemon.err.find(junk)) << daemon.err;
  // They stood from the start until the first frame: its control thread ran N cycles of 10 ms until
  // the SIGTERM, so it started that long before the SIGTERM.
  const auto after = daemon.err.find(again) + again.size();
  const double stood = std::stod(daemon.err.substr(after));
  const std::string control = "\ncontrol: ";
  ASSERT_NE(daemon.err.find(control), std::string::npos) << daemon.err;
  const double ran = std::stod(daemon.err.substr(daemon.err.find(control) + control.size())) * 0.01;
  const double started = stopped_at - ran;
  EXPECT_GT(started, 0.0) << daemon.err;
  EXPECT_LT(started, kStartUpSeconds) << daemon.err;
  EXPECT_NEAR(stood, frames_from - started, 0.25) << "started " << started << " s after the launch: " << daemon.err;
}

// <control standstill_warning_ms> is when every robot standing is said: here after 0.3 s, where the
// default would say nothing in the 1.5 s the daemon runs; and when a vision process that has heard
// nothing says what to check.
TEST_F(Daemon, RobotsStandingAreSaidAfterTheConfiguredTime) {
  const std::uint16_t vision_port = free_port();
  const std::string base = write_config(vision_port, free_port());
  const std::string config = (dir_ / "soon.xml").string();
  std::ofstream(config) << "<archangel>\n  <include file=\"" << base
                        << "\"/>\n  <control standstill_warning_ms=\"300\"/>\n</archangel>\n";
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", config, "--seconds", "1.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string said = "archangel run: warning: every robot stands: no fresh world frame in the ";
  ASSERT_EQ(occurrences(r.err, said), 1U) << r.err;
  const std::string after = r.err.substr(r.err.find(said) + said.size());
  const double stood = std::stod(after);
  EXPECT_EQ(after.find(" ms since the start: nothing has come on UDP 127.0.0.1:" + std::to_string(vision_port)),
            after.find(' '))
      << after;
  EXPECT_GE(stood, 300.0) << after;
  EXPECT_LT(stood, 600.0) << "said within a few of the main thread's looks after 300 ms: " << after;
  // A vision process of the same configuration says it has heard nothing after the same time.
  const auto v = test::run_process({ARCHANGEL_CLI, "vision", "--config", config, "--seconds", "1"});
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(occurrences(v.err, "archangel vision: warning: nothing has come on UDP 127.0.0.1:" +
                                   std::to_string(vision_port) + " in the 0.3 s since the start: "),
            1U)
      << v.err;
}

// A vision process that hears nothing on its port in its first 2 s says what to check; running
// alone, `archangel status` (and `status --watch`) says that no daemon runs, and what the vision
// process hears.
TEST_F(Daemon, AVisionProcessThatHearsNothingSaysWhatToCheck) {
  const std::uint16_t vision_port = free_port();
  const std::string config = write_config(vision_port, free_port());
  DaemonRun vision({ARCHANGEL_CLI, "vision", "--config", config});  // until 2.5 s after it runs
  const double runs = vision.wait_until_vision_runs();  // its RouDi (in-process) runs then
  ASSERT_GT(runs, 0.0) << vision.stop().err;
  test::ProcessResult watch;  // --watch, at the same time, says it when no daemon's status comes
  std::thread w([&] { watch = test::run_process({ARCHANGEL_CLI, "status", "--watch", "--timeout", "0.5"}); });
  const auto status = test::run_process({ARCHANGEL_CLI, "status", "--timeout", "0.5"});
  w.join();
  rt::sleep_until(vision.launch_ns() + static_cast<std::int64_t>((runs + 2.5) * 1e9));
  const test::ProcessResult& r = vision.stop();
  const std::string heard = ") on UDP 127.0.0.1:" + std::to_string(vision_port) +
                            ": 0 frames from 0 packets, 0 malformed, 0 oversized, 0 not published; sender none yet; "
                            "cameras none\n";
  EXPECT_EQ(status.status, 1) << status.err;
  EXPECT_NE(status.err.find("archangel status: no daemon published a status within 0.5 s; the vision process (pid "),
            std::string::npos)
      << status.err;
  EXPECT_NE(status.err.find(heard), std::string::npos) << status.err;
  EXPECT_EQ(watch.status, 1) << watch.err;
  EXPECT_NE(watch.err.find("archangel status: no status from a daemon within 0.5 s; the vision process (pid "),
            std::string::npos)
      << watch.err;
  EXPECT_NE(watch.err.find(heard), std::string::npos) << watch.err;
  ASSERT_EQ(r.status, 0) << r.err;
  // The configuration is a daemon's with its own vision: said at its <vision>, and the process runs.
  EXPECT_EQ(occurrences(r.err, config + ":4:3: warning: a daemon of this configuration (<vision source=\"udp\">, the "
                                        "default) receives vision itself, and refuses to start while this process "
                                        "publishes world frames (and this process beside it): the daemon that runs on "
                                        "this process's frames has <vision source=\"shm\"> [vision-source]\n"),
            1U)
      << r.err;
  EXPECT_EQ(occurrences(r.err, "archangel vision: warning: nothing has come on UDP 127.0.0.1:" +
                                   std::to_string(vision_port) +
                                   " in the 2 s since the start: is grSim or ssl-vision sending there (grSim's "
                                   "vision port is 10020, ssl-vision's 10006)? The firewall must let UDP " +
                                   std::to_string(vision_port) + " in\n"),
            1U)
      << r.err;
}

// Two cameras see blue robot 3 a metre apart at one instant (two robots wearing its pattern), and
// the ball in two places: each is said once, and the robot is driven on the view nearer its track.
TEST_F(Daemon, AnObjectSeenInTwoPlacesAtOnceAndCamerasFarApartAreSaidOnce) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::uint16_t vision_port = free_port();
  const std::string config = write_config(vision_port, grsim.port());
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", config});  // until 4.5 s into the scene
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  test::ProcessResult asked;
  std::thread asking;
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  const std::int64_t start = rt::monotonic_ns();
  std::uint32_t frame = 0;
  for (double t = 0; t < 4.0; t = static_cast<double>(rt::monotonic_ns() - start) * 1e-9) {
    if (t > 3.6 && !asking.joinable()) {  // the status of 3.x s: the offsets are learnt by 2.6 s
      asking = std::thread([&] { asked = test::run_process({ARCHANGEL_CLI, "status", "--json"}); });
    }
    if (t > 0.8) {
      drivers::SslScene a = ball_and_striker(++frame, t);
      a.yellow.push_back(at(1000, 400, 0, 5));  // a robot both cameras see, 70 mm apart in x
      drivers::SslScene b = a;
      b.camera_id = 1;
      b.blue[0] = at(1700, 760, 0, 3);
      b.balls[0] = at(2300, 300, 0);
      b.yellow[0] = at(1070, 400, 0, 5);
      for (const auto& s : {a, b}) {
        const std::string bytes = drivers::encode_ssl(s);
        EXPECT_TRUE(vision.send(bytes.data(), bytes.size()));
      }
    }
    rt::sleep_until(rt::monotonic_ns() + 16'666'667);
  }
  asking.join();
  rt::sleep_until(start + 4'500'000'000);
  const test::ProcessResult& daemon = run.stop();
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "archangel run: warning: vision: blue robot 3 seen in two places at once (1.00 m "
                                    "apart): do two robots wear its pattern? The view nearer where it was is taken "
                                    "(at first sight, the more confident)\n"),
            1U)
      << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "archangel run: warning: vision: the ball seen in two places at once"), 1U)
      << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "seen in two places at once"), 2U) << daemon.err;
  // Of two cameras 70 mm apart, each is 35 mm off their mean: they are said once, as a pair that
  // disagrees (which is off cannot be told), as soon as 100 views have been seen by both, when most
  // of the 70 mm is learnt; and at the stop the statistics say what was learnt.
  EXPECT_EQ(occurrences(daemon.err, "archangel run: warning: vision: cameras 0 and 1 disagree by "), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "calibration is"), 0U) << daemon.err;
  EXPECT_TRUE(std::regex_search(daemon.err, std::regex("cameras 0 and 1 disagree by (6[0-9]|70) mm where they overlap "
                                                       "\\(camera 1 sees an object x \\+(6[0-9]|70), y [+-]0 mm from "
                                                       "where camera 0 sees it, from 1[0-9][0-9] views seen by both at "
                                                       "once\\): calibrate one of them again")))
      << daemon.err;
  EXPECT_TRUE(std::regex_search(daemon.err, std::regex("\nvision: cameras' offsets camera 0 -3[3-5]/\\+0 mm from "
                                                       "[0-9]+ views, camera 1 \\+3[3-5]/\\+0 mm from [0-9]+ views "
                                                       "\\(x/y, learnt from what two cameras see at once")))
      << daemon.err;
  // `archangel status` says them too, for as long as they are off.
  ASSERT_EQ(asked.status, 0) << asked.err;
  const auto j = nlohmann::json::parse(asked.out)["vision"];
  EXPECT_EQ(j["cameras_far"], nlohmann::json::parse("[0, 1]")) << asked.out;
  ASSERT_TRUE(j["camera_far_mm"].is_number()) << asked.out;
  EXPECT_GE(j["camera_far_mm"].get<double>(), 30.0) << asked.out;
  EXPECT_LE(j["camera_far_mm"].get<double>(), 35.0) << asked.out;
}

// With the vision in its own process, the daemon knows what that process hears (its status on
// archangel/vision/status): a standstill's why says it, and `archangel status` shows it and names
// the process, until it stops.
TEST_F(Daemon, RobotsStandingOnAVisionProcessAreSaidWithWhatThatProcessHears) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::uint16_t vision_port = free_port();
  const std::string config = write_split_config(vision_port, grsim.port(), "archangel_heard");
  // From when the daemon runs (its robots stand from then, and are said to at 2 s): the vision process
  // from 0 to about 6 s, its frames from 2.5 s.
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", config});  // until 7.5 s
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  test::ProcessResult vision_process, during, after;
  std::thread v, asked_during, asked_after;
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  const std::int64_t start = rt::monotonic_ns();
  std::uint32_t frame = 0;
  for (double t = 0; t < 7.0; t = static_cast<double>(rt::monotonic_ns() - start) * 1e-9) {
    if (!v.joinable()) {  // the vision process: 0 .. about 6.0 s
      v = std::thread([&] { vision_process = test::run_process({ARCHANGEL_CLI, "vision", "--config", config}, "", SIGTERM, 6000); });
    }
    if (t > 1.8 && !asked_during.joinable()) {
      asked_during = std::thread([&] { during = test::run_process({ARCHANGEL_CLI, "status", "--json"}); });
    }
    if (t > 6.5 && !asked_after.joinable()) {
      asked_after = std::thread([&] { after = test::run_process({ARCHANGEL_CLI, "status", "--json"}); });
    }
    if (t > 2.5 && t < 3.0) {  // 2.5 - 3.0 s  a robot and the ball, seen, the field's geometry with them
      auto scene = ball_and_striker(++frame, t);
      scene.with_geometry = true;
      scene.geometry.field_length = 2740;
      scene.geometry.field_width = 1520;
      const std::string bytes = drivers::encode_ssl(scene);
      EXPECT_TRUE(vision.send(bytes.data(), bytes.size()));
    } else if (t >= 3.0 && t < 6.0) {  // then not SSL-Vision
      const std::string junk = "this is not an SSL-Vision packet";
      EXPECT_TRUE(vision.send(junk.data(), junk.size()));
    }
    rt::sleep_until(rt::monotonic_ns() + 16'666'667);
  }
  v.join();
  asked_during.join();
  asked_after.join();
  rt::sleep_until(start + 7'500'000'000);
  const test::ProcessResult& daemon = run.stop();
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  ASSERT_EQ(vision_process.status, 0) << vision_process.err;
  EXPECT_EQ(occurrences(vision_process.err, "archangel vision: vision: the vision field is 2740 x 1520 mm (geometry "
                                            "packet): at scale 1, the behaviour field's 2740 x 1520 mm\n"),
            1U)
      << vision_process.err;
  const std::string port = "UDP 127.0.0.1:" + std::to_string(vision_port);
  // Before anything came: the process runs, and nothing has come where it listens.
  const std::string process = "s since the start: the vision process (pid ";
  const auto at = daemon.err.find(process);
  ASSERT_NE(at, std::string::npos) << daemon.err;
  const int pid = std::stoi(daemon.err.substr(at + process.size()));
  const std::string nothing = "archangel run: warning: every robot stands: no fresh world frame in the 2.0";
  EXPECT_EQ(occurrences(daemon.err, nothing), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "the vision process (pid " + std::to_string(pid) + ") runs: nothing has come on " +
                                        port + ": is grSim or ssl-vision sending there (grSim's vision port is "
                                        "10020, ssl-vision's 10006)? The firewall must let UDP " +
                                        std::to_string(vision_port) + " in\n"),
            1U)
      << daemon.err;
  EXPECT_EQ(daemon.err.find("start the vision process"), std::string::npos) << "it runs: " << daemon.err;
  // The statistics at stop say what it said last (it stopped before the daemon).
  EXPECT_NE(daemon.err.find("vision: as last said, the vision process (pid " + std::to_string(pid) + ", stopped) on " +
                            port + ": "),
            std::string::npos)
      << daemon.err;
  // After the frames, only junk: said from the process's counts since the last fresh frame.
  EXPECT_EQ(occurrences(daemon.err, "archangel run: vision: fresh world frames again after "), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, "the vision process (pid " + std::to_string(pid) + ") runs: none of the "), 1U)
      << daemon.err;
  EXPECT_NE(daemon.err.find(" datagrams on " + port + " was an SSL-Vision packet (malformed or oversized)"),
            std::string::npos)
      << daemon.err;
  // The status while it ran names it and shows what it heard; once it stopped, none.
  ASSERT_EQ(during.status, 0) << during.err;
  const auto j = nlohmann::json::parse(during.out)["vision"];
  EXPECT_EQ(j["process_pid"], pid) << during.out;
  EXPECT_EQ(j["packets"], 0) << during.out;
  EXPECT_TRUE(j["sender"].is_null()) << during.out;
  ASSERT_EQ(after.status, 0) << after.err;
  const auto k = nlohmann::json::parse(after.out)["vision"];
  EXPECT_TRUE(k["process_pid"].is_null()) << after.out;
  EXPECT_EQ(k["packets"], 0) << after.out;
}

// The deployment shape: vision in its own process (`archangel vision`) publishing into the
// daemon's RouDi. The vision process goes away -> frames go stale -> the robot is stopped, and said
// once it has stood 2 s; a new vision process is picked up -> the robot is driven again.
TEST_F(Daemon, AVisionProcessThatGoesAwayStopsTheRobotsAndOneThatComesBackIsPickedUp) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::uint16_t vision_port = free_port();
  const std::string config = write_split_config(vision_port, grsim.port(), "archangel_split");
  // The second vision process is told its vision system's address.
  const std::string config2 = (dir_ / "split2.xml").string();
  std::ofstream(config2) << R"(<archangel>
  <include file=")" << config << R"("/>
  <vision sender="127.0.0.1"/>
</archangel>
)";
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", config});  // until 10.5 s after it runs
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  const std::int64_t start = rt::monotonic_ns();
  const auto since = [&] { return static_cast<double>(rt::monotonic_ns() - start) * 1e-9; };
  test::ProcessResult vision1, vision2;
  std::thread v1, v2;
  std::vector<Command> commands;
  std::atomic<bool> listening{true};
  std::thread listener([&] {
    unsigned char buf[512];
    while (listening.load()) {
      const auto got = grsim.receive(buf, sizeof buf, 50);
      if (!got.ready) continue;
      grsim::grSim_Packet p;
      if (!p.ParseFromArray(buf, static_cast<int>(got.size))) continue;
      const auto& r = p.commands().robot_commands(0);
      commands.push_back({since(), r.veltangent(), r.velnormal(), r.velangular(), r.kickspeedx()});
    }
  });
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  drivers::UdpSender other_field(drivers::UdpEndpoint{"127.0.0.1", vision_port, "127.0.0.2"});
  std::uint32_t frame = 0;
  bool started1 = false, started2 = false;
  while (since() < 10.0) {
    if (!started1 && since() > 1.0) {  // vision process 1: about 1.0 s .. 4.0 s
      started1 = true;
      v1 = std::thread([&] { vision1 = test::run_process({ARCHANGEL_CLI, "vision", "--config", config}, "", SIGTERM, 3000); });
    }
    if (!started2 && since() > 6.5) {  // vision process 2: about 6.5 s .. 10.0 s
      started2 = true;
      v2 = std::thread([&] { vision2 = test::run_process({ARCHANGEL_CLI, "vision", "--config", config2}, "", SIGTERM, 3500); });
    }
    drivers::SslScene s = ball_and_striker(++frame, since());
    const std::string bytes = drivers::encode_ssl(s);
    EXPECT_TRUE(vision.send(bytes.data(), bytes.size()));
    // Another field's vision system on the same port, while each vision process runs.
    if ((since() > 2.0 && since() < 3.5) || (since() > 7.5 && since() < 8.5)) {
      s.blue = {at(400, 300, 3.1F, 3)};
      s.balls = {at(2000, 1200, 0)};
      const std::string other = drivers::encode_ssl(s);
      EXPECT_TRUE(other_field.send(other.data(), other.size()));
    }
    rt::sleep_until(start + static_cast<std::int64_t>(frame) * 16'666'667);
  }
  v1.join();
  v2.join();
  rt::sleep_until(start + 10'500'000'000);
  const test::ProcessResult& daemon = run.stop();
  listening = false;
  listener.join();
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  ASSERT_EQ(vision1.status, 0) << vision1.err;
  ASSERT_EQ(vision2.status, 0) << vision2.err;
  EXPECT_NE(daemon.err.find("vision: from shared memory"), std::string::npos) << daemon.err;
  EXPECT_EQ(vision1.err.find("[vision-source]"), std::string::npos) << "the daemon's is <vision source=\"shm\">: " << vision1.err;
  // The first took the first sender heard and said the other; the second only the configured one.
  // (How many datagrams the warning counts depends on how many were waiting when it came.)
  EXPECT_NE(vision1.err.find("archangel vision: warning: "), std::string::npos) << vision1.err;
  EXPECT_NE(vision1.err.find(" from another sender (127.0.0.2) dropped: two vision systems send to this group and "
                             "port, and the frames come from the first heard (127.0.0.1)"),
            std::string::npos)
      << vision1.err;
  EXPECT_NE(vision1.err.find(" from another sender dropped; sender 127.0.0.1 (the first heard)\n"), std::string::npos)
      << vision1.err;
  EXPECT_NE(vision2.err.find(" from another sender (127.0.0.2) dropped: not the configured "
                             "<vision sender=\"127.0.0.1\">\n"),
            std::string::npos)
      << vision2.err;
  EXPECT_NE(vision2.err.find(" from another sender dropped; sender 127.0.0.1 (configured)\n"), std::string::npos)
      << vision2.err;
  EXPECT_EQ(vision1.err.find("nothing has come"), std::string::npos) << vision1.err;  // they heard the scene
  EXPECT_EQ(vision2.err.find("nothing has come"), std::string::npos) << vision2.err;

  const auto moving_share = [&](double from, double to) {
    int n = 0, moving = 0;
    for (const auto& c : commands) {
      if (c.t < from || c.t > to) continue;
      ++n;
      if (c.vx != 0 || c.vy != 0 || c.omega != 0) ++moving;
    }
    return n == 0 ? -1.0 : static_cast<double>(moving) / n;
  };
  EXPECT_GT(moving_share(2.5, 3.8), 0.9) << "driven while the first vision process publishes\n" << daemon.err;
  EXPECT_EQ(moving_share(4.6, 6.4), 0.0) << "stopped once its frames went stale";
  EXPECT_GT(moving_share(8.0, 9.8), 0.9) << "driven again with the second vision process";
  // Standing from about 4 s to about 7 s: said at 6 s, with the newest frame's age, and its end.
  const std::string stands = "archangel run: warning: every robot stands: no fresh world frame for 2.0";
  const std::string why = " s old (the vision timeout is 200.00 ms): the process that published world frames "
                          "(`archangel vision`) has stopped, or its camera has\n";
  const std::string again = "archangel run: vision: fresh world frames again after ";
  EXPECT_EQ(occurrences(daemon.err, stands), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, why), 1U) << daemon.err;
  EXPECT_EQ(occurrences(daemon.err, again), 1U) << daemon.err;
  EXPECT_LT(daemon.err.find(stands), daemon.err.find(again)) << daemon.err;
}

TEST_F(Daemon, MissingDeviceIsReportedAndTheOtherRobotRuns) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::string path = write_unheard_config("two.xml", "archangel_e2e2", R"(
  <robot name="gone" team="blue" id="1" kind="lego" root="shooting">
    <link type="serial" device="/dev/archangel-unplugged" baud="115200"/>
  </robot>
  <robot name="here" team="blue" id="2" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port=")" + std::to_string(grsim.port()) + R"("/>
  </robot>)");
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "1.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: robot 'gone': cannot open serial device /dev/archangel-unplugged: No such file or "
                       "directory (not driven until it opens; retried every second)"),
            std::string::npos)
      << r.err;
  int packets = 0;
  unsigned char buf[256];
  while (grsim.receive(buf, sizeof buf, 100).ready) ++packets;
  EXPECT_GT(packets, 20) << "the other robot got its (stop) commands all along";
}

// A serial bridge that does not read (a pty whose master nobody reads): at a command a millisecond
// the tty's buffer is full in about a second. The daemon discards the stale commands each time and
// writes on (none of its writes fails, none waits out the write timeout), says so as it happens,
// `archangel status` shows it, and it is counted at the stop.
TEST_F(Daemon, ASerialBridgeThatDoesNotReadIsSaidAndItsStaleCommandsDiscarded) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  const std::string path = write_unheard_config("stalled.xml", "archangel_stalled", R"(
  <control period_us="1000"/>
  <robot name="stalled" team="blue" id="1" kind="lego" root="shooting">
    <link type="serial" device=")" + slave + R"(" baud="921600" interval_ms="1"/>
  </robot>)");
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", path});
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  const double discarded = status_says_after(run.launch_ns(), "1", [](const test::ProcessResult& s) {
    const auto j = nlohmann::json::parse(s.out, nullptr, false);
    return s.status == 0 && j.is_object() && j["robots"].size() == 1 &&
           j["robots"][0].value("stale_discards", 0U) > 0U && j["robots"][0].value("failed", 1U) == 0U;
  });
  EXPECT_GT(discarded, 0.0) << "the status counts the discards, and no failed write";
  const auto text = test::run_process({ARCHANGEL_CLI, "status"});
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_TRUE(std::regex_search(text.out, std::regex(R"(\n    link: \d+ times? the far end did not read until the )"
                                                     R"(tty's buffer was full: the commands waiting there were )"
                                                     R"(discarded\n)")))
      << text.out;
  rt::sleep_until(run.launch_ns() + 4'000'000'000);
  const test::ProcessResult& r = run.stop();
  ::close(master);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string link = "robot 'stalled' (serial " + slave + " @921600 id 1)";
  EXPECT_EQ(occurrences(r.err, "archangel run: warning: " + link +
                                   ": the far end does not read what is sent (a bridge whose firmware hangs, a USB device "
                                   "that does not drain): the tty's buffer filled, and the commands waiting in it were "
                                   "discarded so that it gets the newest when it reads again (the first time)\n"),
            1U)
      << r.err;
  EXPECT_NE(r.err.find(" 0 would block, 0 failed, "), std::string::npos) << "every write taken: " << r.err;
  EXPECT_NE(r.err.find("\nrobot 'stalled': "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" the far end of serial " + slave +
                       " @921600 id 1 did not read until the tty's buffer was full: the commands waiting there were "
                       "discarded\n"),
            std::string::npos)
      << r.err;
}

// `archangel sim --challenge goal_scoring_ssl --serve` for 20 s with `serve_args`, and beside it the
// daemon on the control PC's own configuration (config/control-pc.xml: the grSim kind, its vision
// scale fitted from the geometry packets), its vision on the served one's port and its striker's
// <link> as `link` says; what each said.
struct Served {
  test::ProcessResult sim, daemon;
};
Served serve_control_pc(const fs::path& dir, const std::string& link, const std::vector<std::string>& serve_args,
                        bool flip = false) {
  const std::uint16_t vision_port = free_port();
  const std::string path = (dir / "served.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/control-pc.xml"/>
  <vision source="udp" address="127.0.0.1" port=")" << vision_port << (flip ? R"(" flip="true)" : "") << R"("/>
  <shm roudi="in_process" app_name="archangel_served"/>
  <robot name="striker">
    )" << link << R"(
  </robot>
</archangel>
)";
  Served out;
  std::vector<std::string> argv{ARCHANGEL_CLI, "sim", "--challenge", "goal_scoring_ssl", "--serve", "--vision-to",
                                "127.0.0.1:" + std::to_string(vision_port), "--seconds", "20", "--json",
                                "--control-port", "0"};
  argv.insert(argv.end(), serve_args.begin(), serve_args.end());
  if (flip) argv.emplace_back("--flip");
  std::thread serving([&] { out.sim = test::run_process(argv); });
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", path});
  const double up = run.wait_until_running();
  serving.join();
  out.daemon = run.stop();
  EXPECT_GT(up, 0.0) << out.daemon.err;
  return out;
}

// What both served runs show: the daemon fitted the served field at scale 1, and the striker scored
// with every command taken; the wire's counts, SSL-Vision datagrams and robot commands.
void expect_served_goals(const Served& s, std::smatch& wire) {
  ASSERT_EQ(s.sim.status, 0) << s.sim.err;
  ASSERT_EQ(s.daemon.status, 0) << s.daemon.err;
  EXPECT_NE(s.daemon.err.find("vision: the vision field is 2740 x 1520 mm (geometry packet): fitted onto the behaviour "
                              "field, 2740 x 1520 mm, at scale 1\n"),
            std::string::npos)
      << s.daemon.err;
  const auto score = nlohmann::json::parse(s.sim.out, nullptr, false);
  ASSERT_TRUE(score.is_object()) << s.sim.out;
  EXPECT_GE(score.value("goals", 0), 1) << s.sim.out << s.sim.err << s.daemon.err;
  // A real-time run is not the lockstep one: an own goal can happen (the ssl kind has about one in
  // 1 200 s of lockstep play; one came in a 20 s run under TSan in CI). The striker scores more.
  EXPECT_GT(score.value("goals", 0), score.value("own_goals", 0)) << s.sim.out;
  ASSERT_TRUE(std::regex_search(s.sim.err, wire,
                                std::regex(R"(wire: (\d+) SSL-Vision datagrams sent \(0 refused\), (\d+) command )"
                                           R"(datagrams \(0 malformed\), (\d+) robot commands taken, 0 for no robot )"
                                           R"(of the challenge, .*; SSL simulation protocol: (\d+) datagrams )"
                                           R"(\(0 malformed\), (\d+) answers sent)")))
      << s.sim.err;
  EXPECT_GT(std::stoi(wire[1].str()), 500) << "30 Hz for 20 s";
  EXPECT_GT(std::stoi(wire[3].str()), 500) << "the striker's commands, every 10 or 16 ms while it drives";
}

// The control PC's own configuration against `archangel sim --serve`, the goal-scoring world behind
// grSim's protocol, over real UDP on 127.0.0.1: the daemon drives the striker, the served challenge
// scores its goals, and the striker's ball contact and kicks come back as grSim's robot status.
TEST_F(Daemon, TheControlPcsConfigurationScoresGoalsInTheServedSimulator) {
  const std::uint16_t commands_port = free_port();
  const std::uint16_t status_port = test::free_port_pair();
  const Served s = serve_control_pc(dir_,
                                    R"(<link type="grsim" address="127.0.0.1" port=")" +
                                        std::to_string(commands_port) + R"(" status_port=")" +
                                        std::to_string(status_port) + R"("/>)",
                                    {"--commands-port", std::to_string(commands_port), "--status-port",
                                     std::to_string(status_port), "--ssl-port", "0"});
  std::smatch m;
  expect_served_goals(s, m);
  EXPECT_EQ(m[4].str(), "0") << "no SSL simulation protocol";
  ASSERT_TRUE(std::regex_search(s.daemon.err, m,
                                std::regex("robot 'striker': grSim said its status (\\d+) times on UDP port " +
                                           std::to_string(status_port) + " \\(flat kicks (\\d+), chips 0")))
      << s.daemon.err;
  EXPECT_GT(std::stoi(m[1].str()), 2) << s.daemon.err;
  EXPECT_GE(std::stoi(m[2].str()), 1) << "the striker kicked for its goals, and the status said so: " << s.daemon.err;
}

// The same over the SSL simulation protocol (<link type="ssl_sim">, the ER-Force simulator's), and
// on the other half: the served vision turned half round (--flip) and the daemon's <vision
// flip="true">. Each RobotControl answered from the team's port, every answer taken by the link, no
// error.
TEST_F(Daemon, TheControlPcsConfigurationScoresGoalsInTheServedSimulatorOverTheSslSimulationProtocol) {
  const std::uint16_t ssl_port = test::free_port_pair();
  const Served s = serve_control_pc(
      dir_, R"(<link type="ssl_sim" address="127.0.0.1" port=")" + std::to_string(ssl_port) + R"(" interval_ms="10"/>)",
      {"--commands-port", std::to_string(free_port()), "--ssl-port", std::to_string(ssl_port)}, true);
  std::smatch m;
  expect_served_goals(s, m);
  EXPECT_EQ(m[2].str(), "0") << "no grSim_Packet";
  const int answers = std::stoi(m[5].str());
  EXPECT_GT(answers, 500) << s.sim.err;
  EXPECT_EQ(m[4].str(), m[5].str()) << "every datagram answered";
  ASSERT_TRUE(std::regex_search(s.daemon.err, m,
                                std::regex(R"(robot 'striker': (\d+) answers from the simulator on [^\n]*, 0 errors, )"
                                           R"(0 malformed\n)")))
      << s.daemon.err;
  EXPECT_GT(std::stoi(m[1].str()), answers / 2) << "the link read them: " << s.daemon.err;
  EXPECT_EQ(s.daemon.err.find("has answered none"), std::string::npos) << s.daemon.err;
}

// A configuration with one robot, 'striker' (blue 2, goal scoring), driven over the SSL simulation
// protocol to 127.0.0.1:`sim_port`, vision from 127.0.0.1:`vision_port`; `control` is more of it.
std::string ssl_sim_config(const std::filesystem::path& dir, std::uint16_t sim_port, std::uint16_t vision_port,
                           const std::string& control = "") {
  const std::string src = test::source_dir();
  const std::string path = (dir / "ssl_sim.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << src << R"(/behaviours/library/goal_scoring"/>
  <vision source="udp" address="127.0.0.1" port=")" << vision_port << R"(" scale="1"/>
  <shm roudi="in_process" app_name="archangel_sslsim"/>
  <robot name="striker" team="blue" id="2" kind="ssl" root="shooting">
    <link type="ssl_sim" address="127.0.0.1" port=")" << sim_port << R"(" interval_ms="10"/>
  </robot>
)" << control << R"(</archangel>
)";
  return path;
}

// A robot on the SSL simulation protocol (<link type="ssl_sim">): the daemon, on SSL-Vision frames,
// sends it RobotControl datagrams that drive it towards the ball, and a stop when it ends. The
// simulator answers every command: its first 20 answers with an error (the robot is not on its
// field), then with the robot's feedback. The daemon says the error once and counts it all.
TEST_F(Daemon, DrivesARobotOverTheSslSimulationProtocol) {
  test::UdpPeer simulator;
  const std::uint16_t vision_port = free_port();
  const std::string path = ssl_sim_config(dir_, simulator.port(), vision_port);
  std::atomic<bool> sending{true};
  std::thread camera([&] {  // the robot 800 mm behind the ball, at 60 frames a second
    drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
    const std::int64_t start = rt::monotonic_ns();
    for (std::uint32_t frame = 1; sending.load(); ++frame) {
      drivers::SslScene s;
      s.frame_number = frame;
      s.t_capture = s.t_sent = static_cast<double>(rt::monotonic_ns() - start) * 1e-9;
      s.balls.push_back(at(1500, 760, 0));
      s.blue.push_back(at(700, 760, 0, 2));
      const std::string a = drivers::encode_ssl(s);
      (void)vision.send(a.data(), a.size());
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
  });
  sslsim::RobotControlResponse not_there;
  not_there.add_errors()->set_code("UNKNOWN_ROBOT");
  not_there.mutable_errors(0)->set_message("robot 2 of team blue is not on the field");
  sslsim::RobotControlResponse feedback;
  feedback.add_feedback()->set_id(2);
  feedback.mutable_feedback(0)->set_dribbler_ball_contact(true);
  std::vector<std::string> commands;
  std::thread sim([&] {
    while (sending.load()) {
      const auto c = simulator.receive(20);
      if (!c) continue;
      simulator.answer((commands.size() < 20 ? not_there : feedback).SerializeAsString());
      commands.push_back(*c);
    }
  });
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "2"});
  sending = false;
  camera.join();
  sim.join();
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string link = "SSL simulation 127.0.0.1:" + std::to_string(simulator.port()) + " blue 2";
  EXPECT_NE(r.err.find(link), std::string::npos) << r.err;
  const std::string said = "warning: robot 'striker' (" + link +
                           "): the simulator answers: error UNKNOWN_ROBOT: robot 2 of team blue is not on the field\n";
  EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(said), r.err.rfind(said)) << "said once: " << r.err;
  EXPECT_EQ(r.err.find("no answer from the simulator"), std::string::npos) << r.err;
  const std::regex counted("robot 'striker': ([0-9]+) answers from the simulator on " + link +
                           ", 20 errors, 0 malformed\n");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, counted)) << r.err;
  EXPECT_GT(std::stoul(m[1]), 50U);

  float fastest = 0;
  sslsim::RobotControl last;
  for (const std::string& c : commands) {
    ASSERT_TRUE(last.ParseFromString(c));
    ASSERT_EQ(last.robot_commands_size(), 1);
    EXPECT_EQ(last.robot_commands(0).id(), 2U);
    ASSERT_TRUE(last.robot_commands(0).move_command().has_local_velocity());
    fastest = std::max(fastest, last.robot_commands(0).move_command().local_velocity().forward());
  }
  EXPECT_GT(commands.size(), 50U) << "a command every 10 ms for about 2 s";
  EXPECT_GT(fastest, 0.2F) << "the robot was driven towards the ball, m/s";
  ASSERT_FALSE(commands.empty());
  const auto& v = last.robot_commands(0).move_command().local_velocity();
  EXPECT_EQ(v.forward(), 0.0F) << "the last command is a stop";
  EXPECT_EQ(v.left(), 0.0F);
  EXPECT_EQ(v.angular(), 0.0F);
}

// grSim's status port held by another program: said at start, and the robot is driven all the same.
TEST_F(Daemon, AGrSimStatusPortThatIsTakenIsAWarningNotAnError) {
  test::UdpPeer holder;  // has the port without sharing it
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  const std::string config = write_config(free_port(), grsim.port(), holder.port());
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", config, "--seconds", "0.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("archangel run: warning: robot 'striker': grSim's robot status is not read (cannot listen on "
                       "UDP 0.0.0.0:" +
                       std::to_string(holder.port()) + ": Address already in use"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("grSim robot status: UDP port"), std::string::npos) << "no port is read: " << r.err;
  unsigned char buf[256];
  EXPECT_TRUE(grsim.receive(buf, sizeof buf, 1000).ready) << "the robot's commands still go out";
}

// Nothing answers at the link's address and port (no simulator runs there): said after
// <control standstill_warning_ms>, with the commands that went unanswered.
TEST_F(Daemon, SaysWhenTheSimulatorDoesNotAnswer) {
  drivers::UdpReceiver nobody(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});  // takes them, answers nothing
  const std::string path =
      ssl_sim_config(dir_, nobody.port(), free_port(), "  <control standstill_warning_ms=\"300\"/>\n");
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string link = "SSL simulation 127.0.0.1:" + std::to_string(nobody.port()) + " blue 2";
  const std::regex silent("warning: robot 'striker' \\(" + std::regex_replace(link, std::regex("\\."), "\\.") +
                          "\\): no answer from the simulator to ([0-9]+) commands in 3[0-9][0-9]\\.[0-9]+ ms \\(grSim and the "
                          "ER-Force simulator answer every one\\): is it running, at that address and port\\?\n");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, silent)) << r.err;
  EXPECT_GE(std::stoul(m[1]), 20U) << "a command every 10 ms for 0.3 s";
  EXPECT_NE(r.err.find("robot 'striker': 0 answers from the simulator on " + link + ", 0 errors, 0 malformed\n"),
            std::string::npos)
      << r.err;
}

// Two holonomic Lego robots on one IR transmitter: two Combo PWM messages each, up to 55 ms of
// IR per round, cannot fit a 20 ms sender interval; the daemon says so at start.
TEST_F(Daemon, WarnsWhenASendersLinksNeedMoreTimeThanItsInterval) {
  const std::string src = test::source_dir();
  const std::string path = (dir_ / "ir.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/control-pc-lego.xml"/>
  <vision source="udp" address="127.0.0.1" port=")" << free_port() << R"("/>
  <shm roudi="in_process" app_name="archangel_ir"/>
  <robot name="passer"><link interval_ms="20"/></robot>
  <robot name="receiver"><link interval_ms="20"/></robot>
</archangel>
)";
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "0.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: sender ir (passer, receiver): one round of writes can keep its links busy 54976 us, "
                       "longer than its 20000 us interval"),
            std::string::npos)
      << r.err;
  // Said by the offline check too, at a robot's element, without a device or shared memory.
  const auto checked = test::run_process({ARCHANGEL_CLI, "check", "--config", path});
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_NE(checked.err.find(": warning: sender ir (passer, receiver): one round of writes can keep its links busy "
                             "54976 us, longer than its 20000 us interval"),
            std::string::npos)
      << checked.err;
  EXPECT_NE(checked.err.find("[link-time]\n0 error(s), 1 warning(s)"), std::string::npos) << checked.err;
  EXPECT_EQ(test::run_process({ARCHANGEL_CLI, "check", "--config", path, "--werror"}).status, 1);
}

// A CPU the machine does not have, or one the process may not run on: the daemon runs the thread
// unpinned and says so (its summary too); `check --config` on that machine warns before.
TEST_F(Daemon, ACpuTheDaemonCannotUseIsSaidByTheCheckAndTheStartUp) {
  const std::string path = (dir_ / "cpu.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/control-pc-sim.xml"/>
  <shm roudi="in_process" app_name="archangel_cpu"/>
  <control cpu="1000" sender_cpu="1001"/>
</archangel>
)";
  const std::string last = std::to_string(sysconf(_SC_NPROCESSORS_CONF) - 1);
  const auto checked = test::run_process({ARCHANGEL_CLI, "check", "--config", path});
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_NE(checked.err.find("warning: <control cpu=\"1000\">: this machine has CPUs 0.." + last +
                             ": the daemon would run its control thread unpinned, on any CPU [no-such-cpu]"),
            std::string::npos)
      << checked.err;
  EXPECT_NE(checked.err.find("<control sender_cpu=\"1001\">: this machine has CPUs 0.." + last +
                             ": the daemon would run its sender threads unpinned"),
            std::string::npos)
      << checked.err;
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "0.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(", cpu 1000 (not on this machine: any), period "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: thread 'archangel-ctl': not pinned to CPU 1000: this machine has CPUs 0.." + last),
            std::string::npos)
      << r.err;
  // A CPU the machine has but the process may not run on (a service's CPUAffinity=, taskset).
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) GTEST_SKIP() << "needs a second CPU online";
  std::ofstream(path) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/control-pc-sim.xml"/>
  <shm roudi="in_process" app_name="archangel_cpu"/>
  <control cpu="1"/>
</archangel>
)";
  const auto restricted = test::run_process({"/usr/bin/taskset", "-c", "0", ARCHANGEL_CLI, "check", "--config", path});
  EXPECT_EQ(restricted.status, 0) << restricted.err;
  EXPECT_NE(restricted.err.find("warning: <control cpu=\"1\">: this process may not run on CPU 1 (only on 0: a "
                                "cpuset, taskset or systemd CPUAffinity= leaves it out): the daemon would run its "
                                "control thread unpinned, on any CPU [no-such-cpu]"),
            std::string::npos)
      << restricted.err;
  const auto pinned =
      test::run_process({"/usr/bin/taskset", "-c", "0", ARCHANGEL_CLI, "run", "--config", path, "--seconds", "0.5"});
  ASSERT_EQ(pinned.status, 0) << pinned.err;
  EXPECT_NE(pinned.err.find(", cpu 1 (not allowed to this process: any), period "), std::string::npos) << pinned.err;
  EXPECT_NE(pinned.err.find("warning: thread 'archangel-ctl': not pinned to CPU 1: this process may not run on CPU 1"),
            std::string::npos)
      << pinned.err;
}

// `check --config --machine` on the control PC, before the robots: the machine's facts as a note
// and each way it is unlike a control PC (docs/deployment.md section 2) as a warning, so that
// `--werror` fails a machine not set up for real time. Without --machine the machine is not judged
// (CI and laptops would warn on every run). rt's Machine tests judge machines of their own.
TEST_F(Daemon, TheCheckJudgesThisMachineAsTheControlPcWhenAsked) {
  const std::string path = (dir_ / "machine.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/control-pc-sim.xml"/>
  <shm roudi="in_process" app_name="archangel_machine"/>
  <control cpu="0" sender_cpu="0"/>
</archangel>
)";
  const rt::MachineFacts facts = rt::read_machine(0);
  const auto shortfalls = rt::machine_shortfalls(facts, 0);
  const auto checked = test::run_process({ARCHANGEL_CLI, "check", "--config", path, "--machine"});
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_NE(checked.err.find(path + ": note: this machine: " + rt::describe_facts(facts) + " [machine]\n"),
            std::string::npos)
      << checked.err;
  for (const auto& s : shortfalls) {
    EXPECT_NE(checked.err.find(path + ": warning: unlike a control PC (docs/deployment.md section 2): " + s +
                               " [machine]\n"),
              std::string::npos)
        << s << "\n"
        << checked.err;
  }
  EXPECT_NE(checked.err.find("0 error(s), " + std::to_string(shortfalls.size()) + " warning(s)"), std::string::npos)
      << checked.err;
  const auto strict = test::run_process({ARCHANGEL_CLI, "check", "--config", path, "--machine", "--werror"});
  EXPECT_EQ(strict.status, shortfalls.empty() ? 0 : 1) << strict.err;
  const auto json = test::run_process({ARCHANGEL_CLI, "check", "--config", path, "--machine", "--format", "json"});
  ASSERT_EQ(json.status, 0) << json.err;
  std::size_t notes = 0;
  std::size_t warnings = 0;
  const auto doc = nlohmann::json::parse(json.out);
  for (const auto& d : doc["diagnostics"]) {
    if (d["code"] != "machine") continue;
    (d["severity"] == "note" ? notes : warnings) += 1;
  }
  EXPECT_EQ(notes, 1U) << json.out;
  EXPECT_EQ(warnings, shortfalls.size()) << json.out;
  // Not asked: not judged, and --werror passes the same configuration.
  const auto plain = test::run_process({ARCHANGEL_CLI, "check", "--config", path, "--werror"});
  EXPECT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err.find("[machine]"), std::string::npos) << plain.err;
  // Behaviours alone have no control CPU to judge the machine for.
  const std::string set = test::source_dir() + "/behaviours/library/racetrack";
  EXPECT_EQ(test::run_process({ARCHANGEL_CLI, "check", set, "--machine"}).status, 2);
}

TEST_F(Daemon, BadConfigurationsGetLocatedDiagnostics) {
  const std::string path = (dir_ / "bad.xml").string();
  std::ofstream(path) << "<archangel>\n  <vision source=\"camera\" port=\"70000\"/>\n</archangel>\n";
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(path + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;

  const std::string none = (dir_ / "none.xml").string();
  std::ofstream(none) << "<archangel>\n  <behaviours path=\"" << test::source_dir()
                      << "/behaviours/library/goal_scoring\"/>\n</archangel>\n";
  const auto n = test::run_process({ARCHANGEL_CLI, "run", "--config", none});
  EXPECT_EQ(n.status, 1);
  EXPECT_NE(n.err.find("no <robot> to control"), std::string::npos) << n.err;
}

// The embedded default from a flattened table instead of XML, and a corrupt table refused.
TEST_F(Daemon, RunsFromAFlattenedTableAndRefusesACorruptOne) {
  const std::string src = test::source_dir();
  const std::string table = (dir_ / "goal_scoring.table").string();
  const auto f = test::run_process({ARCHANGEL_CLI, "flatten", src + "/behaviours/library/goal_scoring", "-o", table});
  ASSERT_EQ(f.status, 0) << f.err;
  const std::string path = (dir_ / "from-table.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/control-pc-sim.xml"/>
  <table file="goal_scoring.table"/>
</archangel>
)";
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("vision: field simulator (goal_scoring"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("final stop written"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulation: goal scoring:"), std::string::npos) << r.err;

  {
    std::fstream corrupt(table, std::ios::in | std::ios::out | std::ios::binary);
    corrupt.seekp(40);
    corrupt.put('\x7f');
  }
  const auto bad = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "2"});
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_NE(bad.err.find(table), std::string::npos) << bad.err;
}

// The embedded default's configuration, connecting to a running RouDi as `app`.
std::string external_sim_config(const fs::path& dir, const std::string& app) {
  const std::string path = (dir / (app + ".xml")).string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/control-pc-sim.xml"/>
  <shm roudi="external" app_name=")" << app << R"("/>
</archangel>
)";
  return path;
}

// Debian's iox-roudi as its own process, with the given pool configuration; stopped on leaving.
class IoxRoudi {
 public:
  explicit IoxRoudi(const std::string& toml) : pid_(::fork()) {
    if (pid_ == 0) {
      ::execlp("iox-roudi", "iox-roudi", "-c", toml.c_str(), "-l", "off", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const std::int64_t t0 = rt::monotonic_ns();
    while (pid_ > 0 && !shm::Middleware::roudi_running() && rt::monotonic_ns() - t0 < 10'000'000'000) {
      rt::sleep_until(rt::monotonic_ns() + 20'000'000);
    }
    up_ = pid_ > 0 && shm::Middleware::roudi_running();
  }
  IoxRoudi(const IoxRoudi&) = delete;
  IoxRoudi& operator=(const IoxRoudi&) = delete;
  ~IoxRoudi() { stop(); }
  // As `systemctl stop` or a kill would: RouDi sends SIGTERM to every process connected to it and
  // waits for them to go.
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int ws = 0;
    ::waitpid(pid_, &ws, 0);
    pid_ = -1;
  }
  [[nodiscard]] bool up() const { return up_; }
  // Stopped (SIGSTOP) as a hung RouDi is: its socket takes messages, nothing answers them.
  void pause() const { ::kill(pid_, SIGSTOP); }
  void resume() const { ::kill(pid_, SIGCONT); }
  // As a crash would: no goodbye to its clients, its socket and shared memory left behind.
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int ws = 0;
    ::waitpid(pid_, &ws, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_;
  bool up_ = false;
};

// Deployment's shape: the iox-roudi daemon (Debian's iceoryx) as its own process, the control
// daemon connecting to it, `archangel status` reading through it. config/roudi.toml's pools hold
// every message the daemon publishes (each publisher tries its largest at start).
TEST_F(Daemon, RunsAgainstTheIoxRoudiDaemon) {
  const std::string src = test::source_dir();
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  std::string status_json;
  test::ProcessResult daemon;
  {
    const IoxRoudi roudi(src + "/config/roudi.toml");
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    // No daemon yet: a recording names no configuration, and says why.
    const std::string empty = (dir_ / "nobody.rec").string();
    const auto nobody = test::run_process({ARCHANGEL_CLI, "record", "--out", empty, "--seconds", "0.2"});
    EXPECT_EQ(nobody.status, 0) << nobody.err;
    EXPECT_NE(nobody.err.find("note: no daemon says what it runs"), std::string::npos) << nobody.err;
    EXPECT_NE(nobody.err.find("0 frames into " + empty), std::string::npos) << nobody.err;
    EXPECT_EQ(drivers::read_recording(empty).origin.configuration, "");
    // A user other than RouDi's (root here) is refused by its socket: told so, not that none runs.
    if (::geteuid() == 0 && ::access("/usr/bin/setpriv", X_OK) == 0) {
      const auto other = test::run_process(
          {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", ARCHANGEL_CLI, "status"});
      if (other.status == 126 || other.status == 127) {
        std::cerr << "note: archangel status as user 65534 not tried: the build tree is closed to that user\n";
      } else {
        EXPECT_EQ(other.status, 1) << other.err;
        EXPECT_NE(other.err.find("archangel status: iceoryx's RouDi socket /tmp/roudi refuses this user (permission "
                                 "denied): a RouDi of another user runs"),
                  std::string::npos)
            << other.err;
      }
    }
    const std::string path = external_sim_config(dir_, "archangel_ext");
    std::thread runner([&] { daemon = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "8"}); });
    rt::sleep_until(rt::monotonic_ns() + 2'500'000'000);
    const auto st = test::run_process({ARCHANGEL_CLI, "status", "--json", "--timeout", "3"});
    status_json = st.status == 0 ? st.out : "";
    // A second daemon of the same configuration, its iceoryx name taken: said, where iceoryx
    // would end the process (abort) as it registered.
    const auto twin = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "1"});
    EXPECT_EQ(twin.status, 1) << twin.err;
    EXPECT_NE(twin.err.find(") is connected to RouDi as 'archangel_ext': iceoryx takes each application name once; "
                            "stop it first\n"),
              std::string::npos)
        << twin.err;
    // Under another name it would share the first one's topics: refused too, naming the first.
    const std::string renamed_path = external_sim_config(dir_, "archangel_twin");
    const auto other = test::run_process({ARCHANGEL_CLI, "run", "--config", renamed_path, "--seconds", "1"});
    EXPECT_EQ(other.status, 1) << other.err;
    EXPECT_NE(other.err.find("archangel run: " + renamed_path + ": another daemon (pid "), std::string::npos)
        << other.err;
    EXPECT_NE(other.err.find(", configuration " + path + ") runs on this RouDi: two daemons on one RouDi would take "
                             "each other's world frames and publish into one status; stop it first"),
              std::string::npos)
        << other.err;
    // A vision process beside a daemon with its own vision (the simulator's frames).
    const auto vision = test::run_process({ARCHANGEL_CLI, "vision", "--config", renamed_path, "--seconds", "1"});
    EXPECT_EQ(vision.status, 1) << vision.err;
    EXPECT_NE(vision.err.find("another process publishes world frames on this RouDi"), std::string::npos)
        << vision.err;
#ifndef ARCHANGEL_TESTS_EMULATED
    const std::string twin_command = "`" ARCHANGEL_CLI " run --config " + path + " --seconds 8`";
#else  // the kernel runs it through qemu's binfmt entry: `/usr/libexec/qemu-binfmt/... CLI CLI run ...`
    const std::string twin_command = " " ARCHANGEL_CLI " run --config " + path + " --seconds 8`";
#endif
    EXPECT_NE(twin.err.find(twin_command), std::string::npos) << "names the process that has the name: " << twin.err;
    runner.join();
  }
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_NE(daemon.err.find("shared memory: iceoryx, the running RouDi (iox-roudi)"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("final stop written"), std::string::npos) << daemon.err;
  ASSERT_FALSE(status_json.empty());
  const auto j = nlohmann::json::parse(status_json);
  EXPECT_TRUE(j["running"].get<bool>());
  EXPECT_GT(j["vision"]["frames"].get<std::uint64_t>(), 10U) << "simulated frames through iox-roudi's shared memory";
  // What it runs, through iox-roudi's pools too.
  EXPECT_TRUE(fs::equivalent(j["configuration"]["file"].get<std::string>(), dir_ / "archangel_ext.xml")) << status_json;
}

// A RouDi configured with pools too small for Archangel's messages: iceoryx itself would abort the
// daemon at its first publish; the daemon refuses at start instead and says which message and how
// to start RouDi.
TEST_F(Daemon, AnIoxRoudiWithTooSmallPoolsIsAClearErrorAtStart) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  const std::string toml = (dir_ / "small.toml").string();
  std::ofstream(toml) << "[general]\nversion = 1\n\n[[segment]]\n\n[[segment.mempool]]\nsize = 1024\ncount = 64\n";
  test::ProcessResult daemon;
  {
    const IoxRoudi roudi(toml);
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    const std::string path = external_sim_config(dir_, "archangel_small");
    daemon = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "2"});
  }
  EXPECT_EQ(daemon.status, 1) << daemon.err;
  EXPECT_NE(daemon.err.find("RouDi has no memory pool whose chunks hold"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("`iox-roudi -c config/roudi.toml`"), std::string::npos) << daemon.err;
}

// RouDi dies while the daemon runs: the frames between the processes already connected go on
// (the robots keep being driven), the daemon says what no longer works, and stops as usual.
TEST_F(Daemon, ARouDiThatDiesLeavesTheDaemonDrivingAndSaysSo) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  test::ProcessResult daemon;
  {
    IoxRoudi roudi(test::source_dir() + "/config/roudi.toml");
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    const std::string path = external_sim_config(dir_, "archangel_orphan");
    const std::int64_t launch = rt::monotonic_ns();
    std::thread runner([&] { daemon = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "4"}); });
    EXPECT_GT(daemon_runs_after(launch), 0.0);
    rt::sleep_until(rt::monotonic_ns() + 1'200'000'000);
    roudi.kill_now();
    runner.join();
  }
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_NE(daemon.err.find("warning: RouDi stopped answering (/tmp/roudi)"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("final stop written"), std::string::npos) << daemon.err;
  // Each failed keep-alive (every 300 ms for the 2.5 s after the kill) has iceoryx write two error
  // lines: each distinct one is shown once, the repeats counted at the end.
  std::istringstream lines(daemon.err);
  std::vector<std::string> iceoryx;
  for (std::string line; std::getline(lines, line);) {
    if (shm::RepeatedErrorFilter::is_iceoryx_error(line)) iceoryx.push_back(line);
  }
  EXPECT_FALSE(iceoryx.empty()) << daemon.err;
  std::sort(iceoryx.begin(), iceoryx.end());
  EXPECT_EQ(std::adjacent_find(iceoryx.begin(), iceoryx.end()), iceoryx.end()) << daemon.err;
  EXPECT_NE(daemon.err.find("more error lines in the last"), std::string::npos) << daemon.err;
  // 400 cycles; without frames after the kill, 250 of them would have none.
  const auto at = daemon.err.find(" cycles without a fresh frame");
  if (at != std::string::npos) {
    const auto from = daemon.err.rfind(' ', at - 1) + 1;
    EXPECT_LT(std::stoul(daemon.err.substr(from, at - from)), 50UL) << daemon.err;
  }
}

// RouDi crashes and a new one starts (the service's Restart=on-failure) while the robots stand for
// want of vision (here: no vision process at all). Whatever publishes frames now can reach only the
// new RouDi, which the daemon cannot join: it stops every robot and exits 1, to be started again.
TEST_F(Daemon, ANewRouDiWhileTheRobotsStandForWantOfVisionEndsTheDaemonToBeStartedAgain) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  const std::string path = (dir_ / "split-external.xml").string();
  const std::string src = test::source_dir();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << src << R"(/behaviours/library/goal_scoring"/>
  <vision source="shm"/>
  <shm roudi="external" app_name="archangel_replaced"/>
  <robot name="striker" team="blue" id="3" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port=")" << free_port() << R"("/>
  </robot>
</archangel>
)";
  test::ProcessResult daemon;
  std::int64_t ended = 0, second_up = 0;
  {
    auto first = std::make_unique<IoxRoudi>(test::source_dir() + "/config/roudi.toml");
    ASSERT_TRUE(first->up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    const std::int64_t launch = rt::monotonic_ns();
    std::thread runner([&] {
      daemon = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "12"});
      ended = rt::monotonic_ns();
    });
    EXPECT_GT(daemon_runs_after(launch), 0.0);
    first->kill_now();
    rt::sleep_until(rt::monotonic_ns() + 2'000'000'000);
    IoxRoudi second(test::source_dir() + "/config/roudi.toml");
    second_up = rt::monotonic_ns();
    ASSERT_TRUE(second.up());
    runner.join();
  }
  EXPECT_EQ(daemon.status, 1) << daemon.err;
  // Said with the RouDi that is gone (killed once the daemon ran, before the robots had stood 2 s),
  // not as if a vision process could be started on it.
  EXPECT_NE(daemon.err.find("warning: every robot stands: no fresh world frame in the 2.0"), std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find(": no frame has reached the control thread, and RouDi stopped answering (/tmp/roudi): a "
                            "vision process that stopped cannot start again until RouDi runs"),
            std::string::npos)
      << daemon.err;
  EXPECT_EQ(daemon.err.find("start the vision process (`archangel vision"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("warning: a RouDi answers again, but a new one that does not know this process"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("archangel run: a new RouDi runs and every robot stands for want of vision: stopped "
                            "every robot, exit 1 to be started again on the new RouDi"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("final stop written"), std::string::npos) << daemon.err;
  // Within the RouDi watch's second of the new RouDi, not at --seconds.
  EXPECT_LT(ended - second_up, 3'000'000'000) << daemon.err;
}

// A daemon killed outright (SIGKILL, a crash) and started again at once, as a service's restart
// does: what it published is still in RouDi's registry until RouDi misses its keep-alives. That is
// not a second daemon: the new one waits for RouDi to clean up, then runs.
TEST_F(Daemon, ADaemonStartedRightAfterOneWasKilledWaitsForRouDiToCleanUpInsteadOfRefusing) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  test::ProcessResult again;
  {
    IoxRoudi roudi(test::source_dir() + "/config/roudi.toml");
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    DaemonRun run({ARCHANGEL_CLI, "run", "--config", external_sim_config(dir_, "archangel_killed")});
    EXPECT_GT(run.wait_until_running(), 0.0);
    const test::ProcessResult& killed = run.stop(SIGKILL);
    ASSERT_EQ(killed.status, 128 + SIGKILL) << killed.err;
    ASSERT_NE(killed.err.find("archangel run: started"), std::string::npos) << killed.err;
    // Asked at once, RouDi still has its last status, which says running: said to be gone, exit 1
    // (or, had RouDi already removed it, no status at all).
    const auto status = test::run_process({ARCHANGEL_CLI, "status", "--timeout", "2"});
    EXPECT_EQ(status.status, 1) << status.out << status.err;
    const bool said_gone = status.err.find("archangel status: the daemon (pid ") != std::string::npos &&
                           status.err.find(") is gone (killed or crashed): what is shown is its last status") !=
                               std::string::npos;
    EXPECT_TRUE(said_gone || status.err.find("no daemon published a status") != std::string::npos)
        << status.out << status.err;
    again = test::run_process({ARCHANGEL_CLI, "run", "--config", external_sim_config(dir_, "archangel_again"),
                               "--seconds", "1"});
  }
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.err.find("another daemon"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("final stop written"), std::string::npos) << again.err;
}

// The same for a vision process: killed and started again at once, it is not "another process
// publishing world frames" to itself; a second one beside a running one is.
TEST_F(Daemon, AVisionProcessIsRefusedBesideAnotherButNotAfterOneThatWasKilled) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  const std::string config = (dir_ / "vision.xml").string();
  std::ofstream(config) << R"(<archangel>
  <include file=")" << test::source_dir() << R"(/config/defaults.xml"/>
  <vision source="shm" address="127.0.0.1" port=")" << free_port() << R"("/>
  <shm roudi="external" app_name="archangel_eye"/>
</archangel>
)";
  test::ProcessResult killed, beside, again;
  {
    IoxRoudi roudi(test::source_dir() + "/config/roudi.toml");
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    DaemonRun first({ARCHANGEL_CLI, "vision", "--config", config});
    EXPECT_GT(first.wait_until_vision_runs(), 0.0);
    std::string other = test::read_text(config);
    other.replace(other.find("archangel_eye"), 13, "archangel_two");
    std::ofstream((dir_ / "vision2.xml").string()) << other;
    beside = test::run_process({ARCHANGEL_CLI, "vision", "--config", (dir_ / "vision2.xml").string(), "--seconds", "1"});
    killed = first.stop(SIGKILL);
    again = test::run_process({ARCHANGEL_CLI, "vision", "--config", config, "--seconds", "1"});
  }
  ASSERT_EQ(killed.status, 128 + SIGKILL) << killed.err;
  EXPECT_EQ(beside.status, 1) << beside.err;
  EXPECT_NE(beside.err.find("archangel vision: " + (dir_ / "vision2.xml").string() +
                            ": another process publishes world frames on this RouDi"),
            std::string::npos)
      << beside.err;
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.err.find("another process"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("archangel vision: receiving on "), std::string::npos) << again.err;
}

// RouDi shutting down sends SIGTERM to every process connected to it. The daemon, a status watch
// and a recorder each say that it was RouDi, not a stop somebody asked for, and exit 1 (so a
// service's Restart=on-failure starts the daemon again); the daemon stops every robot first.
TEST_F(Daemon, ARouDiShuttingDownIsSaidByEveryProcessItEndsAndIsNotAStopAskedFor) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  test::ProcessResult daemon;
  test::ProcessResult watch;
  test::ProcessResult recorder;
  {
    IoxRoudi roudi(test::source_dir() + "/config/roudi.toml");
    ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
    const std::string path = external_sim_config(dir_, "archangel_ended");
    const std::int64_t launch = rt::monotonic_ns();
    std::thread runner([&] { daemon = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--seconds", "20"}); });
    EXPECT_GT(daemon_runs_after(launch), 0.0);
    std::thread watcher([&] { watch = test::run_process({ARCHANGEL_CLI, "status", "--watch", "--json", "--timeout", "20"}); });
    const std::string out = (dir_ / "ended.rec").string();
    std::thread recording([&] { recorder = test::run_process({ARCHANGEL_CLI, "record", "--out", out, "--seconds", "20"}); });
    rt::sleep_until(rt::monotonic_ns() + 2'000'000'000);
    const std::int64_t stopped = rt::monotonic_ns();
    roudi.stop();
    runner.join();
    watcher.join();
    recording.join();
    EXPECT_LT(rt::monotonic_ns() - stopped, 10'000'000'000) << "each ended soon after RouDi's SIGTERM";
  }
  const std::string said = ": RouDi is shutting down, which ends every process connected to it";
  EXPECT_EQ(daemon.status, 1) << daemon.err;
  EXPECT_NE(daemon.err.find("archangel run: SIGTERM from pid "), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find(" (iox-roudi): stopped every robot" + said), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("(a service's Restart=on-failure does)"), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("final stop written"), std::string::npos) << daemon.err;
  EXPECT_EQ(watch.status, 1) << watch.err;
  EXPECT_NE(watch.err.find("archangel status: SIGTERM from pid "), std::string::npos) << watch.err;
  EXPECT_NE(watch.err.find(" (iox-roudi)" + said + " (the daemon too)"), std::string::npos) << watch.err;
  EXPECT_FALSE(watch.out.empty()) << "it showed the daemon's status before";
  EXPECT_EQ(recorder.status, 1) << recorder.err;
  EXPECT_NE(recorder.err.find(" (iox-roudi): stopped" + said), std::string::npos) << recorder.err;
  EXPECT_NE(recorder.err.find(" frames into " + (dir_ / "ended.rec").string()), std::string::npos) << recorder.err;
  // What it recorded before is whole.
  const auto info = test::run_process({ARCHANGEL_CLI, "replay", (dir_ / "ended.rec").string(), "--info"});
  EXPECT_EQ(info.status, 0) << info.err << info.out;
}

// The line a space limit of 1 MB says when it deletes one of those (after the command's prefix).
std::string deleted_for_1_mb(const std::string& path) {
  return "deleted the oldest recording " + path + " (600 kB) to keep the recordings within 1.0 MB\n";
}

// A file in `dir` (an earlier run's recording, by its name, for a space limit to delete): its path.
std::string file_of_600_kb(const fs::path& dir, const std::string& name) {
  std::ofstream((dir / name).string(), std::ios::binary) << std::string(600'000, 'x');
  return (dir / name).string();
}

// A copy of the goal-scoring set whose set-up point lies farther behind the ball.
fs::path farther_behind(const fs::path& dir) {
  const fs::path farther = dir / "farther";
  test::copy_edited(test::library_dir() + "/goal_scoring", farther, [](const std::string&, std::string& text) {
    text = test::replace_all(text, "offsetPos=\"behind\"", "offsetPos=\"farBehind\"");
  });
  return farther;
}

// CI's deterministic replay: record what the running daemon's vision publishes, replay it twice
// through the controller, get the same command hash; a truncated copy is reported and the intact
// frames still replayed.
TEST_F(Daemon, RecordThenReplayGivesTheSameCommandsEveryTime) {
  const std::string rec = (dir_ / "scene.rec").string();
  const fs::path sessions = dir_ / "sessions";
  fs::create_directories(sessions);
  DaemonRun run({ARCHANGEL_CLI, "run"});  // its default: the simulator, until the recordings are made
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  const auto r = test::run_process({ARCHANGEL_CLI, "record", "--out", rec, "--seconds", "2"});
  // Given a directory, a new file in it named for the run.
  const auto into_dir = test::run_process({ARCHANGEL_CLI, "record", "--out", sessions.string(), "--frames", "5"});
  // With --max-mb the earlier recordings in it are deleted, oldest first, to keep them all within the
  // limit; nothing else in the directory is touched.
  const fs::path limited = dir_ / "limited";
  fs::create_directories(limited);
  const std::string oldest = file_of_600_kb(limited, "archangel-20260101-000000-1.rec");
  const std::string newer = file_of_600_kb(limited, "archangel-20260102-000000-1.rec");
  const std::string notes = file_of_600_kb(limited, "notes.txt");
  const auto within =
      test::run_process({ARCHANGEL_CLI, "record", "--out", limited.string(), "--frames", "5", "--max-mb", "1"});
  // An old recording that cannot be deleted (immutable, where the file system can say so) and takes
  // the space already: said, nothing recorded, exit 1.
  const fs::path stuck = dir_ / "stuck";
  fs::create_directories(stuck);
  const std::string immutable = file_of_600_kb(stuck, "archangel-20260101-000000-2.rec");
  std::ofstream(immutable, std::ios::app) << std::string(600'000, 'y');
  const bool can_pin = test::run_process({"/usr/bin/chattr", "+i", immutable}).status == 0;
  const auto pinned = can_pin ? test::run_process({ARCHANGEL_CLI, "record", "--out", stuck.string(), "--frames",
                                                   "5", "--max-mb", "1"})
                              : test::ProcessResult{};
  if (can_pin) (void)test::run_process({"/usr/bin/chattr", "-i", immutable});
  // --config names the configuration the frames are for in the recording; replay then runs it. A
  // configuration with errors is said where and what, and nothing is recorded.
  const std::string named = (dir_ / "named.rec").string();
  const std::string daemons = test::source_dir() + "/config/control-pc-sim.xml";
  // Given relative to the working directory, it is named absolute: a replay from elsewhere finds it.
  const std::string relative = fs::relative(daemons, fs::current_path()).string();
  ASSERT_FALSE(fs::path(relative).is_absolute());
  const auto with_config =
      test::run_process({ARCHANGEL_CLI, "record", "--out", named, "--frames", "5", "--config", relative});
  // --config of another configuration than the daemon runs: named, and the difference said.
  const std::string grsim_config = test::source_dir() + "/config/control-pc.xml";
  const auto other_config = test::run_process(
      {ARCHANGEL_CLI, "record", "--out", (dir_ / "other.rec").string(), "--frames", "2", "--config", grsim_config});
  const std::string broken = (dir_ / "broken.xml").string();
  std::ofstream(broken) << "<archangel>\n  <robot name=\"x\"\n</archangel>\n";
  const std::string unrecorded = (dir_ / "unrecorded.rec").string();
  const auto bad_config =
      test::run_process({ARCHANGEL_CLI, "record", "--out", unrecorded, "--frames", "5", "--config", broken});
  const test::ProcessResult& daemon = run.stop();
  ASSERT_EQ(with_config.status, 0) << with_config.err;
  EXPECT_EQ(with_config.err.find("note:"), std::string::npos) << "the daemon runs that one: " << with_config.err;
  EXPECT_EQ(other_config.status, 0) << other_config.err;
  EXPECT_NE(other_config.err.find("control-pc-sim.xml (source hash "), std::string::npos) << other_config.err;
  EXPECT_NE(other_config.err.find(", not " + grsim_config + " ("), std::string::npos) << other_config.err;
  EXPECT_NE(other_config.err.find("; the recording names " + grsim_config), std::string::npos) << other_config.err;
  const auto named_info =
      nlohmann::json::parse(test::run_process({ARCHANGEL_CLI, "replay", named, "--info", "--json"}).out);
  const std::string named_config = named_info["origin"]["configuration"].get<std::string>();
  EXPECT_TRUE(fs::path(named_config).is_absolute()) << named_config;
  EXPECT_TRUE(fs::equivalent(named_config, daemons)) << named_config;
  EXPECT_TRUE(named_info["origin"]["configuration_hash"].is_string()) << named_info.dump();
  const auto named_replay = test::run_process({ARCHANGEL_CLI, "replay", named});
  EXPECT_EQ(named_replay.status, 0) << named_replay.err;
  EXPECT_NE(named_replay.err.find("configuration " + named_config + ", as the recording says"), std::string::npos)
      << named_replay.err;
  EXPECT_EQ(bad_config.status, 1);
  EXPECT_EQ(bad_config.err.rfind(broken + ":3:", 0), 0U) << bad_config.err;
  EXPECT_FALSE(fs::exists(unrecorded));
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("frames into " + rec), std::string::npos) << r.err;
  ASSERT_EQ(into_dir.status, 0) << into_dir.err;
  std::vector<fs::path> made;
  for (const auto& e : fs::directory_iterator(sessions)) made.push_back(e.path());
  ASSERT_EQ(made.size(), 1U);
  EXPECT_TRUE(std::regex_match(made[0].filename().string(), std::regex(R"(archangel-\d{8}-\d{6}-\d+\.rec)")))
      << made[0];
  EXPECT_NE(into_dir.err.find("5 frames into " + made[0].string()), std::string::npos) << into_dir.err;
  EXPECT_EQ(drivers::read_recording(made[0].string()).frames.size(), 5U);
  ASSERT_EQ(within.status, 0) << within.err;
  EXPECT_NE(within.err.find("archangel record: " + deleted_for_1_mb(oldest)), std::string::npos) << within.err;
  EXPECT_FALSE(fs::exists(oldest));
  EXPECT_TRUE(fs::exists(newer)) << "600 kB and the new recording fit in 1 MB";
  EXPECT_TRUE(fs::exists(notes)) << "only archangel-*.rec files are recordings";
  std::smatch into;
  ASSERT_TRUE(std::regex_search(within.err, into, std::regex(R"(5 frames into (\S+/archangel-\d{8}-\d{6}-\d+\.rec)\n)")))
      << within.err;
  EXPECT_EQ(drivers::read_recording(into[1].str()).error, "");
  if (can_pin) {
    EXPECT_EQ(pinned.status, 1) << pinned.err;
    EXPECT_NE(pinned.err.find("archangel record: cannot delete the old recording " + immutable + ": "), std::string::npos)
        << pinned.err;
    EXPECT_NE(pinned.err.find("the recordings reached their limit of 1.0 MB (--max-mb): this one ends after 0 frames"),
              std::string::npos)
        << pinned.err;
    EXPECT_EQ(drivers::recordings_in(stuck.string()).size(), 1U) << "no empty recording is left beside it";
  }

  // Without --config the recording names the configuration the daemon says it runs, absolute (the
  // daemon ran its default); replay runs it.
  EXPECT_NE(r.err.find("the frames are for the configuration of the daemon (pid "), std::string::npos) << r.err;
  const auto a = test::run_process({ARCHANGEL_CLI, "replay", rec, "--json"});
  const auto b = test::run_process({ARCHANGEL_CLI, "replay", rec, "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  const std::string daemon_config = nlohmann::json::parse(a.out)["origin"]["configuration"].get<std::string>();
  EXPECT_TRUE(fs::path(daemon_config).is_absolute()) << daemon_config;
  EXPECT_TRUE(fs::equivalent(daemon_config, daemons)) << daemon_config;
  EXPECT_NE(a.err.find("configuration " + daemon_config + ", as the recording says"), std::string::npos) << a.err;
  EXPECT_EQ(a.err.find("note:"), std::string::npos) << "the hash the daemon said is the file's: " << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out);
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_GT(ja["frames"].get<std::uint64_t>(), 40U) << "30 Hz for 2 s";
  EXPECT_EQ(ja["command_hash"].get<std::string>().size(), 16U) << ja.dump();
  EXPECT_EQ(ja["command_hash"], jb["command_hash"]);
  EXPECT_TRUE(ja["complete"].get<bool>());
  EXPECT_GT(ja["robots"][0]["moving"].get<std::uint64_t>(), 20U);
  // What the file holds, without replaying it.
  const auto info = test::run_process({ARCHANGEL_CLI, "replay", rec, "--info", "--json"});
  ASSERT_EQ(info.status, 0) << info.err;
  const auto ji = nlohmann::json::parse(info.out);
  EXPECT_EQ(ji["kind"], "world frames");
  EXPECT_EQ(ji["frames"], ja["frames"]);
  EXPECT_GT(ji["span_s"].get<double>(), 1.5) << "2 s of frames";
  EXPECT_GE(ji["last_frame"].get<std::uint64_t>(), ji["first_frame"].get<std::uint64_t>() + 40);
  // What recorded it, when and where (no configuration or behaviours decided world frames).
  EXPECT_EQ(ji["version"], 4);
  EXPECT_EQ(ji["origin"]["recorder"], "archangel record");
  EXPECT_TRUE(ji["origin"]["started"].is_string());
  EXPECT_TRUE(ji["origin"]["behaviours"].is_null());
  EXPECT_EQ(ji["origin"]["configuration_hash"], named_info["origin"]["configuration_hash"]);
  EXPECT_EQ(ja["origin"], ji["origin"]) << "replay --json says the same";
  const auto info_text = test::run_process({ARCHANGEL_CLI, "replay", rec, "--info"});
  EXPECT_NE(info_text.out.find(": world frames (version 4): "), std::string::npos) << info_text.out;
  EXPECT_NE(info_text.out.find("\n  recorded by archangel record (archangel "), std::string::npos) << info_text.out;
  // Drawn as these behaviours decide on the frames, then replayed as ever (the same hash).
  const std::string picture = (dir_ / "scene.svg").string();
  const auto drawn = test::run_process({ARCHANGEL_CLI, "replay", rec, "--svg", picture, "--json"});
  ASSERT_EQ(drawn.status, 0) << drawn.err;
  EXPECT_NE(drawn.err.find("the replayed run's picture is in " + picture), std::string::npos) << drawn.err;
  EXPECT_EQ(nlohmann::json::parse(drawn.out)["command_hash"], ja["command_hash"]);
  const std::string svg = test::read_text(picture);
  const std::string frames = std::to_string(ja["frames"].get<std::uint64_t>());
  EXPECT_NE(svg.find("<title>" + rec + ": " + frames + " world frames over "), std::string::npos)
      << svg.substr(0, 600);
  EXPECT_NE(svg.find("striker"), std::string::npos) << "the robot's name in the legend";
  EXPECT_NE(svg.find("moveBehindBallAndAim / "), std::string::npos) << "a stretch named by the behaviour that ran";

  // A behaviour author's replay: the shipped set against itself decides the same; against a copy
  // whose set-up point lies farther behind the ball, the first differing cycle is shown with both
  // sides' decisions and candidates, from behaviour files and from their table file alike.
  const std::string shipped = test::library_dir() + "/goal_scoring";
  const auto same = test::run_process({ARCHANGEL_CLI, "replay", rec, "--against", shipped});
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_NE(same.out.find("the two behaviour sets decide the same in all"), std::string::npos) << same.out;
  const fs::path farther = farther_behind(dir_);
  const auto differs = test::run_process({ARCHANGEL_CLI, "replay", rec, "--against", farther.string(), "--json"});
  EXPECT_EQ(differs.status, 1) << differs.err;
  const auto jd = nlohmann::json::parse(differs.out);
  ASSERT_TRUE(jd["differs"].get<bool>()) << differs.out;
  const auto& first = jd["first_difference"];
  EXPECT_EQ(first["robot"], "striker");
  EXPECT_EQ(jd["frames"].get<std::uint64_t>(), first["index"].get<std::uint64_t>() + 1);
  EXPECT_EQ(first["cycle"], first["index"]) << "a recording of frames has no cycle numbers of its own";
  EXPECT_NE(first["configured"], first["against"]);
  EXPECT_FALSE(first["configured"]["candidates"].empty());
  const std::string table = (dir_ / "farther.atbl").string();
  ASSERT_EQ(test::run_process({ARCHANGEL_CLI, "flatten", farther.string(), "-o", table}).status, 0);
  const auto from_table = test::run_process({ARCHANGEL_CLI, "replay", rec, "--against", table, "--json"});
  EXPECT_EQ(from_table.status, 1) << from_table.err;
  EXPECT_EQ(nlohmann::json::parse(from_table.out)["first_difference"], first);
  const auto human = test::run_process({ARCHANGEL_CLI, "replay", rec, "--against", farther.string()});
  EXPECT_NE(human.out.find("first difference at frame"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("activation"), std::string::npos) << human.out;

  fs::resize_file(rec, fs::file_size(rec) - 100);
  const auto t = test::run_process({ARCHANGEL_CLI, "replay", rec, "--json"});
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.err.find("truncated: the last frame has"), std::string::npos) << t.err;
  const auto jt = nlohmann::json::parse(t.out);
  EXPECT_EQ(jt["frames"].get<std::uint64_t>() + 1, ja["frames"].get<std::uint64_t>());
  EXPECT_FALSE(jt["complete"].get<bool>());
  const auto damaged = test::run_process({ARCHANGEL_CLI, "replay", rec, "--info"});
  EXPECT_EQ(damaged.status, 1);
  EXPECT_NE(damaged.out.find("  damaged: " + rec + ": byte "), std::string::npos) << damaged.out;
}

// The flight recorder: `run --record` writes every control cycle of the real threads (cycle time,
// frame, command, decision); replay runs the controller over the same inputs and gets every
// command and decision back, bit for bit. With another behaviour set configured it names the first
// cycle that is not as recorded and shows both; damage is located and the cycles before it checked.
TEST_F(Daemon, RunRecordsEveryCycleAndReplayReproducesThemBitForBit) {
  const std::string rec = (dir_ / "run.rec").string();
  const auto daemon = test::run_process({ARCHANGEL_CLI, "run", "--seconds", "3", "--record", rec});
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_NE(daemon.err.find("recording: every control cycle into " + rec), std::string::npos) << daemon.err;
  EXPECT_NE(daemon.err.find("frames into " + rec + "\n"), std::string::npos) << daemon.err;

  const auto a = test::run_process({ARCHANGEL_CLI, "replay", rec, "--json"});
  ASSERT_EQ(a.status, 0) << a.err << a.out;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["kind"], "control cycles");
  EXPECT_TRUE(ja["same_as_recorded"].get<bool>()) << a.out;
  EXPECT_GT(ja["recorded_cycles"].get<std::uint64_t>(), 250U) << "100 Hz for 3 s";
  EXPECT_EQ(ja["verified"], ja["recorded_cycles"]);
  EXPECT_GT(ja["robots"][0]["moving"].get<std::uint64_t>(), 200U) << "the robot was driven";
  const auto text = test::run_process({ARCHANGEL_CLI, "replay", rec});
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("the same as recorded in all"), std::string::npos) << text.out;

  // Replayed with another behaviour set than the one it ran with.
  const std::string table = (dir_ / "farther.atbl").string();
  ASSERT_EQ(test::run_process({ARCHANGEL_CLI, "flatten", farther_behind(dir_).string(), "-o", table}).status, 0);
  const std::string other = (dir_ / "other.xml").string();
  std::ofstream(other) << "<archangel>\n  <include file=\"" << test::source_dir()
                       << "/config/control-pc-sim.xml\"/>\n  <table file=\"" << table << "\"/>\n</archangel>\n";
  const auto b = test::run_process({ARCHANGEL_CLI, "replay", rec, "--config", other, "--json"});
  EXPECT_EQ(b.status, 1) << b.err;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_FALSE(jb["same_as_recorded"].get<bool>());
  const auto& m = jb["first_mismatch"];
  EXPECT_EQ(m["robot"], "striker");
  EXPECT_EQ(jb["verified"], m["index"]);
  EXPECT_NE(m["what"].get<std::string>().find("decision"), std::string::npos) << b.out;
  EXPECT_NE(m["recorded"]["intent"], m["replayed"]["intent"]) << "the set-up point is farther behind the ball";
  // The recording names the behaviours it was decided by, so replay says up front that these are others.
  EXPECT_EQ(ja["recorded_behaviours"], ja["behaviours"]);
  EXPECT_EQ(jb["recorded_behaviours"], ja["behaviours"]);
  EXPECT_NE(jb["behaviours"], ja["behaviours"]);
  EXPECT_NE(b.err.find("was decided by the behaviour set of source hash " + ja["behaviours"].get<std::string>() +
                       ", these behaviours have " + jb["behaviours"].get<std::string>()),
            std::string::npos)
      << b.err;
  EXPECT_EQ(a.err.find("was decided by"), std::string::npos) << a.err;
  // --behaviours: the same other set with the default configuration, the same first mismatch.
  const auto with = test::run_process({ARCHANGEL_CLI, "replay", rec, "--behaviours", table, "--json"});
  EXPECT_EQ(with.status, 1) << with.err;
  EXPECT_EQ(nlohmann::json::parse(with.out)["first_mismatch"], m);
  const auto human = test::run_process({ARCHANGEL_CLI, "replay", rec, "--config", other});
  EXPECT_NE(human.out.find("differs from the recording at cycle"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("recorded: shooting"), std::string::npos) << human.out;
  // --against names the recorded cycle that differs, as the check of the recording does.
  const auto vs = test::run_process({ARCHANGEL_CLI, "replay", rec, "--against", table, "--json"});
  EXPECT_EQ(vs.status, 1) << vs.err;
  const auto jvs = nlohmann::json::parse(vs.out);
  const auto& first = jvs["first_difference"];
  const auto number = [](const nlohmann::json& j) {
    return j["cycle"].get<std::int64_t>() - j["index"].get<std::int64_t>();
  };
  EXPECT_EQ(number(first), number(m)) << "the recorded cycle numbers, not the order in the file";
  EXPECT_GE(first["index"].get<std::int64_t>(), m["index"].get<std::int64_t>()) << "a different path or command is a "
                                                                                      "different decision";

  // A flipped bit half-way: where, and the cycles before it still checked (exit 1).
  {
    std::fstream f(rec, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(rec) / 2));
    f.put('\x5a');
  }
  const auto c = test::run_process({ARCHANGEL_CLI, "replay", rec, "--json"});
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("is corrupt (CRC mismatch); the "), std::string::npos) << c.err;
  const auto jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["verified"], jc["recorded_cycles"]);
  EXPECT_LT(jc["recorded_cycles"].get<std::uint64_t>(), ja["recorded_cycles"].get<std::uint64_t>());
  EXPECT_GT(jc["recorded_cycles"].get<std::uint64_t>(), 50U);
}

// SIGHUP (systemctl reload): the configuration's behaviours are read, checked and flattened again
// off the RT threads and swapped in at a cycle boundary, the robots running on; a set with errors
// is said where and what, and the running one stays. A recording ends before the first cycle of
// the reloaded set, and replays bit for bit with the set it was made with.
TEST_F(Daemon, SighupReloadsTheBehavioursAtACycleBoundaryAndKeepsThemWhenBroken) {
  const std::string src = test::source_dir();
  const fs::path behaviours = dir_ / "goal_scoring";
  fs::copy(test::library_dir() + "/goal_scoring", behaviours);
  const std::string cfg = (dir_ / "reload.xml").string();
  std::ofstream(cfg) << R"(<archangel>
  <include file=")" << src << R"(/config/defaults.xml"/>
  <behaviours path=")" << behaviours.string() << R"("/>
  <robot name="striker" team="blue" id="0" kind="lego" root="shooting" x="1000" y="760" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <challenge name="goal_scoring" type="goal_scoring" seconds="300" replace_delay_ms="1000" stuck_ball_ms="20000">
    <ball x="1600" y="900"/>
    <ball_region x="400" y="250" width="1900" height="1020"/>
  </challenge>
  <vision source="sim"/>
  <shm roudi="in_process" app_name="archangel_reload"/>
</archangel>
)";
  const std::string configuration = test::read_text(cfg);
  const fs::path kick = behaviours / "kickForward.xml";
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = test::read_text(kick);
    const auto at = t.find(from);
    ASSERT_NE(at, std::string::npos);
    t.replace(at, from.size(), to);
    std::ofstream(kick) << t;
  };
  const std::string rec = (dir_ / "reload.rec").string();
  // From its first status: the signals a daemon takes before its main loop runs are one pending
  // SIGHUP, however many came (a slow start-up, under a sanitizer, would merge the first two).
  DaemonRun run({ARCHANGEL_CLI, "run", "--config", cfg, "--record", rec});  // until 4.0 s after it runs
  ASSERT_GT(run.wait_until_running(), 0.0) << run.stop().err;
  const std::int64_t start = rt::monotonic_ns();
  const auto scene_at = [&](std::int64_t ms) { rt::sleep_until(start + ms * 1'000'000); };
  scene_at(700);
  run.signal(SIGHUP);  // nothing edited yet
  scene_at(1200);
  edit("<robot within=\"200\">", "<robot within=\"150\">");
  run.signal(SIGHUP);
  scene_at(1900);
  const test::ProcessResult status = test::run_process({ARCHANGEL_CLI, "status", "--json", "--timeout", "2"});
  scene_at(2200);
  edit("</behaviour>", "</behaviour><behaviour name=\"half\"");
  // The configuration itself edited too: SIGHUP does not apply that, and says so.
  std::string edited = test::read_text(cfg);
  edited.replace(edited.find("interval_ms=\"10\""), 16, "interval_ms=\"20\"");
  std::ofstream(cfg) << edited;
  run.signal(SIGHUP);
  scene_at(2400);
  const test::ProcessResult edited_status = test::run_process({ARCHANGEL_CLI, "status", "--timeout", "2"});
  scene_at(2700);
  edited = test::read_text(cfg);
  edited.replace(edited.find("kind=\"lego\""), 11, "kind=lego");
  std::ofstream(cfg) << edited;
  run.signal(SIGHUP);
  scene_at(4000);
  const test::ProcessResult& r = run.stop();
  ASSERT_EQ(r.status, 0) << r.err;
  // The same set again changes nothing: no robot starts afresh, the recording goes on (it ends at
  // the reload of the edited set, below, half a second later), and it is not counted as a reload
  // (the status and the statistics below say 1).
  const auto unchanged = r.err.find("SIGHUP: behaviours unchanged (4 behaviours, source hash ");
  ASSERT_NE(unchanged, std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", the same table): not swapped in, every robot runs on as it was\n", unchanged),
            std::string::npos)
      << r.err;
  EXPECT_LT(unchanged, r.err.find("SIGHUP: behaviours reloaded")) << r.err;
  const std::string changed = "SIGHUP: note: " + cfg + " has changed since start-up (source hash ";
  const auto said_changed = r.err.find(changed);
  ASSERT_NE(said_changed, std::string::npos) << r.err;
  EXPECT_GT(said_changed, r.err.find("SIGHUP: behaviours reloaded")) << "not before the edit: " << r.err;
  EXPECT_NE(r.err.find("; SIGHUP reloads only the behaviours: restart the daemon to run the rest of it",
                       said_changed),
            std::string::npos)
      << r.err;
  // Edited into errors: said, with where and what, as a restart would refuse it.
  EXPECT_NE(r.err.find("SIGHUP: note: " + cfg + ", as read at start-up (source hash "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("), does not load now (below), so a restart would refuse it; SIGHUP reloads only"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("\n" + cfg + ":4:"), std::string::npos) << r.err;
  std::ofstream(cfg) << configuration;  // as the daemon ran it, for the replay below
  // `archangel status` says so too: the configuration it shows is not the file's any more.
  ASSERT_EQ(edited_status.status, 0) << edited_status.err;
  EXPECT_NE(edited_status.out.find("configuration: " + cfg + ", source hash "), std::string::npos)
      << edited_status.out;
  EXPECT_NE(edited_status.err.find("archangel status: note: " + cfg + " has changed since the daemon's start (source "
                                   "hash "),
            std::string::npos)
      << edited_status.err;
  EXPECT_NE(edited_status.err.find("); restart the daemon to run it"), std::string::npos) << edited_status.err;
  EXPECT_EQ(status.err.find("has changed"), std::string::npos) << "before the edit: " << status.err;
  const auto dump = test::run_process({ARCHANGEL_CLI, "flatten", "--dump", "text", behaviours.string()});
  EXPECT_NE(dump.status, 0) << "the set is broken now";
  const auto shipped = test::run_process({ARCHANGEL_CLI, "flatten", "--dump", "text", test::library_dir() + "/goal_scoring"});
  ASSERT_EQ(shipped.status, 0) << shipped.err;
  std::smatch m;
  const std::regex reloaded(R"(SIGHUP: behaviours reloaded \(4 behaviours, source hash ([0-9a-f]{16})\): every )"
                            R"(robot starts them afresh at the next control cycle \(after cycle (\d+)\))");
  ASSERT_TRUE(std::regex_search(r.err, m, reloaded)) << r.err;
  const int offered_after = std::stoi(m[2].str());
  EXPECT_EQ(shipped.out.find("source-hash " + m[1].str()), std::string::npos) << "the changed set, not the shipped one";
  EXPECT_NE(shipped.out.find("source-hash "), std::string::npos) << shipped.out;
  EXPECT_NE(r.err.find("kickForward.xml:"), std::string::npos) << "the broken set's errors, located: " << r.err;
  EXPECT_NE(r.err.find("SIGHUP: not reloaded: the behaviours have errors (above); the running ones stay"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("behaviours: reloaded 1 time, running source hash " + m[1].str()), std::string::npos) << r.err;
  // `archangel status` in between says which set runs.
  ASSERT_EQ(status.status, 0) << status.err;
  const auto js = nlohmann::json::parse(status.out);
  EXPECT_EQ(js["behaviours"]["reloads"], 1) << status.out;
  EXPECT_EQ(js["behaviours"]["source_hash"], m[1].str());
  EXPECT_EQ(js["behaviours"]["count"], 4);
  EXPECT_NE(r.err.find("final stop written"), std::string::npos) << r.err;
  std::smatch at;
  ASSERT_TRUE(std::regex_search(r.err, at, std::regex(R"(behaviours reloaded at cycle (\d+): the recording ends with cycle (\d+))")))
      << r.err;
  // It also says the recording stopped at the reload, and where it went.
  const auto& recording = js["recording"];
  EXPECT_EQ(recording["path"], rec);
  EXPECT_TRUE(recording["stopped"].get<bool>()) << status.out;
  EXPECT_EQ(recording["cycles"].get<int>(), std::stoi(at[2].str()));
  // Without the path, which is beside it: the reason gets the field's room.
  EXPECT_EQ(recording["why"].get<std::string>().rfind("recording: behaviours reloaded at cycle " + at[1].str() +
                                                          ": the recording ends with cycle " + at[2].str(),
                                                      0),
            0U)
      << status.out;
  // At the first cycle boundary after the SIGHUP: later than the cycle the daemon had begun when
  // it offered the set, and soon after (at 100 Hz, 10 cycles are 0.1 s), before the second SIGHUP.
  const int reloaded_at = std::stoi(at[1].str());
  EXPECT_GT(reloaded_at, offered_after) << r.err;
  EXPECT_LE(reloaded_at, offered_after + 10) << r.err;
  EXPECT_GT(offered_after, 0) << "the daemon was running its cycles";
  EXPECT_LT(reloaded_at, 250);
  // The recording: every cycle before the reload, checked with the set it was made with.
  const auto check = test::run_process(
      {ARCHANGEL_CLI, "replay", rec, "--config", cfg, "--behaviours", test::library_dir() + "/goal_scoring", "--json"});
  ASSERT_EQ(check.status, 0) << check.err << check.out;
  const auto j = nlohmann::json::parse(check.out);
  EXPECT_TRUE(j["same_as_recorded"].get<bool>());
  EXPECT_EQ(j["recorded_cycles"].get<int>(), std::stoi(at[2].str()));
  EXPECT_EQ(j["recorded_cycles"].get<int>() + 1, reloaded_at);
}

// `archangel status --watch`: every status the daemon publishes (once a second), one JSON document
// per line, until the daemon's last one.
TEST_F(Daemon, StatusWatchFollowsTheDaemonUntilItStops) {
  test::ProcessResult watch;
  // From 0.7 s after the launch, as soon as the daemon's RouDi runs (later under a sanitizer).
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--seconds", "3.5"},
                                   {{700, [&](int) {
                                       for (const std::int64_t until = rt::monotonic_ns() + 5'000'000'000;;) {
                                         watch = test::run_process({ARCHANGEL_CLI, "status", "--watch", "--json"});
                                         if (watch.err.find("no RouDi runs") == std::string::npos) break;
                                         if (rt::monotonic_ns() >= until) break;
                                         rt::sleep_until(rt::monotonic_ns() + 100'000'000);
                                       }
                                     }}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(watch.status, 0) << watch.err;
  EXPECT_NE(watch.err.find("archangel status: the daemon (pid "), std::string::npos) << watch.err;
  std::istringstream lines(watch.out);
  std::vector<nlohmann::json> seen;
  for (std::string line; std::getline(lines, line);) seen.push_back(nlohmann::json::parse(line));
  ASSERT_GE(seen.size(), 3U) << watch.out;
  for (std::size_t k = 1; k < seen.size(); ++k) {
    EXPECT_GT(seen[k]["cycles"].get<std::uint64_t>(), seen[k - 1]["cycles"].get<std::uint64_t>()) << k;
  }
  EXPECT_TRUE(seen.front()["running"].get<bool>());
  EXPECT_FALSE(seen.back()["running"].get<bool>()) << "it ends with the daemon's last status";
}

// Under systemd (Type=notify, WatchdogSec=): a datagram socket stands in for systemd's, named by
// NOTIFY_SOCKET as systemd names it to the service's main process, with a watchdog of 400 ms.
// What the processes started meanwhile tell it is collected until finish().
class SystemdNotifications {
 public:
  explicit SystemdNotifications(const std::string& path) : fake_(path, 100) {
    thread_ = std::thread([this] {
      while (!done_.load()) {
        if (std::string m = fake_.next(); !m.empty()) told_.push_back(std::move(m));
      }
    });
    ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "400000", 1);
  }
  SystemdNotifications(const SystemdNotifications&) = delete;
  SystemdNotifications& operator=(const SystemdNotifications&) = delete;
  ~SystemdNotifications() { (void)finish(); }
  [[nodiscard]] bool bound() const { return fake_.bound(); }
  // Once the processes have ended: what they told, in order.
  const std::vector<std::string>& finish() {
    if (thread_.joinable()) {
      ::unsetenv("NOTIFY_SOCKET");
      ::unsetenv("WATCHDOG_USEC");
      rt::sleep_until(rt::monotonic_ns() + 200'000'000);
      done_ = true;
      thread_.join();
    }
    return told_;
  }

 private:
  test::FakeSystemd fake_;
  std::atomic<bool> done_{false};
  std::vector<std::string> told_;
  std::thread thread_;
};

TEST_F(Daemon, TellsSystemdWhenItRunsReloadsAndStopsAndPetsTheWatchdogWhileItCycles) {
  SystemdNotifications systemd((dir_ / "notify.sock").string());
  ASSERT_TRUE(systemd.bound());
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--seconds", "3"}, "", SIGHUP, 1500);
  const std::vector<std::string>& told = systemd.finish();
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("cannot notify"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("watchdog"), std::string::npos) << "it cycled all along: " << r.err;
  ASSERT_GE(told.size(), 4U);
  EXPECT_EQ(told.front().rfind("READY=1\nSTATUS=running: 1 robot, configuration ", 0), 0U) << told.front();
  EXPECT_EQ(told.back(), "STOPPING=1");
  // Petted every 200 ms (half the interval) over the 3 s it ran.
  const auto pets = std::count(told.begin(), told.end(), std::string("WATCHDOG=1"));
  EXPECT_GE(pets, 8) << "petted " << pets << " times";
  // SIGHUP: reloading, then ready again.
  const auto reloading = std::find_if(told.begin(), told.end(), [](const std::string& m) {
    return m.rfind("RELOADING=1\nMONOTONIC_USEC=", 0) == 0;
  });
  ASSERT_NE(reloading, told.end());
  EXPECT_NE(std::find_if(reloading, told.end(), [](const std::string& m) { return m.rfind("READY=1\n", 0) == 0; }),
            told.end());
  EXPECT_NE(r.err.find("SIGHUP: behaviours unchanged"), std::string::npos) << r.err;

  // A notification socket that is not there: said once, and the daemon runs as it would.
  ::setenv("NOTIFY_SOCKET", (dir_ / "nobody.sock").c_str(), 1);
  const auto lost = test::run_process({ARCHANGEL_CLI, "run", "--seconds", "1"});
  ::unsetenv("NOTIFY_SOCKET");
  EXPECT_EQ(lost.status, 0) << lost.err;
  EXPECT_EQ(occurrences(lost.err, "archangel run: warning: cannot notify systemd at " + (dir_ / "nobody.sock").string() +
                                      ": No such file or directory (said once; this process runs on)\n"),
            1U)
      << lost.err;
  EXPECT_NE(lost.err.find("final stop written"), std::string::npos) << lost.err;
}

// The vision process is a Type=notify unit with a watchdog too (tools/systemd/archangel-vision.service):
// ready once it receives, what it receives on as its status, petted while its loop turns (heard
// or not), stopping at the end.
TEST_F(Daemon, TheVisionProcessTellsSystemdWhenItRunsAndPetsTheWatchdogWhileItTurns) {
  const std::uint16_t vision_port = free_port();
  const std::string config = write_config(vision_port, free_port());
  SystemdNotifications systemd((dir_ / "vision-notify.sock").string());
  ASSERT_TRUE(systemd.bound());
  const auto r = test::run_process({ARCHANGEL_CLI, "vision", "--config", config, "--seconds", "3"});
  const std::vector<std::string>& told = systemd.finish();
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("cannot notify"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("watchdog"), std::string::npos) << "it turned all along: " << r.err;
  ASSERT_GE(told.size(), 3U);
  EXPECT_EQ(told.front(), "READY=1\nSTATUS=receiving on UDP 127.0.0.1:" + std::to_string(vision_port)) << told.front();
  EXPECT_EQ(told.back(), "STOPPING=1");
  // Petted every 200 ms (half the interval) over the 3 s it ran, and nothing else said meanwhile.
  const auto pets = std::count(told.begin(), told.end(), std::string("WATCHDOG=1"));
  EXPECT_GE(pets, 8) << "petted " << pets << " times";
  EXPECT_EQ(static_cast<std::size_t>(pets) + 2, told.size());
}

// The watchdog's other half: a control thread that stops cycling is not covered for. A thread of
// this test, SCHED_FIFO just above the daemon's control thread on its CPU, takes that CPU for
// 1.2 s; the daemon's main thread (not real-time, free to run on the other CPU) pets no watchdog
// meanwhile and says why, and pets it again once the control thread cycles again.
TEST_F(Daemon, AControlThreadThatStopsCyclingIsNotCoveredForTheWatchdog) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for SCHED_FIFO";
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs a second CPU for the daemon's main thread";
  const std::string src = test::source_dir();
  const std::string config = (dir_ / "pinned.xml").string();
  std::ofstream(config) << R"(<archangel>
  <include file=")" << src << R"(/config/control-pc-sim.xml"/>
  <shm roudi="in_process" app_name="archangel_stall"/>
  <control priority="10" cpu="1" sender_priority="5" sender_cpu="1"/>
</archangel>
)";
  const std::string path = (dir_ / "notify.sock").string();
  test::FakeSystemd fake(path, 20);
  ASSERT_TRUE(fake.bound()) << path;
  std::atomic<bool> done{false};
  std::atomic<std::int64_t> ready_ns{0};
  std::vector<std::pair<std::int64_t, std::string>> told;  // when each came, and what
  std::thread systemd([&] {
    while (!done.load()) {
      std::string m = fake.next();
      if (m.empty()) continue;
      const std::int64_t now = rt::monotonic_ns();
      if (m.rfind("READY=1\n", 0) == 0 && ready_ns.load() == 0) ready_ns = now;
      told.emplace_back(now, std::move(m));
    }
  });
  std::int64_t hog_from = 0;
  std::int64_t hog_to = 0;
  std::string hog_error;
  std::thread hog([&] {
    while (ready_ns.load() == 0 && !done.load()) rt::sleep_until(rt::monotonic_ns() + 5'000'000);
    if (done.load()) return;
    rt::sleep_until(ready_ns.load() + 800'000'000);  // a few pets first
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(1, &one);
    const sched_param above{11};
    if (::sched_setaffinity(0, sizeof one, &one) != 0) {
      hog_error = std::string("sched_setaffinity: ") + std::strerror(errno);
      return;
    }
    if (const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &above); err != 0) {
      hog_error = std::string("SCHED_FIFO 11: ") + std::strerror(err);
      return;
    }
    hog_from = rt::monotonic_ns();
    while (rt::monotonic_ns() - hog_from < 1'200'000'000) {
    }
    hog_to = rt::monotonic_ns();
    const sched_param none{0};
    (void)::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &none);
  });
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", config, "--seconds", "4"});
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  done = true;
  hog.join();
  systemd.join();
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(hog_error.empty()) << "the test's thread could not take CPU 1: " << hog_error;
  ASSERT_NE(hog_from, 0) << "the daemon never said READY=1: " << r.err;
  EXPECT_NE(r.err.find(", cpu 1, period "), std::string::npos) << "pinned as configured: " << r.err;
  // The start-up summary says what machine it runs on (rt's Machine tests judge other machines).
  utsname u{};
  ASSERT_EQ(::uname(&u), 0);
  EXPECT_NE(r.err.find(std::string("\nmachine: kernel ") + u.release + " "), std::string::npos) << r.err;
  EXPECT_EQ(occurrences(r.err, "archangel run: warning: the control thread has not cycled for 200.00 ms: the service's "
                               "watchdog is not petted, and systemd ends this process (WatchdogSec=400.00 ms) unless "
                               "it goes on\n"),
            1U)
      << r.err;
  std::vector<std::int64_t> pets;
  for (const auto& [when, m] : told) {
    if (m == "WATCHDOG=1") pets.push_back(when);
  }
  // Before the CPU was taken and after it was given back, petted every 200 ms; while it was
  // taken, not at all (the pacer's look may fall up to 200 ms after either edge).
  const auto in = [&](std::int64_t from, std::int64_t to) {
    return std::count_if(pets.begin(), pets.end(), [&](std::int64_t t) { return t >= from && t < to; });
  };
  EXPECT_GE(in(ready_ns.load(), hog_from), 2) << "before";
  EXPECT_EQ(in(hog_from + 250'000'000, hog_to), 0) << "while the control thread could not run";
  EXPECT_GE(in(hog_to, hog_to + 1'000'000'000), 3) << "after";
  EXPECT_EQ(told.back().second, "STOPPING=1");
}

TEST_F(Daemon, ExternalRouDiNotRunningIsAClearErrorAtStart) {
  const std::string src = test::source_dir();
  const std::string path = (dir_ / "external.xml").string();
  std::ofstream(path) << R"(<archangel>
  <include file=")" << src << R"(/config/control-pc.xml"/>
  <vision source="udp" address="127.0.0.1" port=")" << free_port() << R"("/>
  <shm roudi="external"/>
</archangel>
)";
  const std::int64_t t0 = rt::monotonic_ns();
  const auto r = test::run_process({ARCHANGEL_CLI, "run", "--config", path});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("no iceoryx RouDi is running (nothing answers on /tmp/roudi): start it with `iox-roudi`"),
            std::string::npos)
      << r.err;
  EXPECT_LT(rt::monotonic_ns() - t0, 5'000'000'000) << "at once, not after iceoryx's minute of waiting";
  // Recording into a directory, as the systemd unit can: a start that fails leaves no file behind
  // (systemd may retry every few seconds); a recording that cannot be made is said before anything
  // starts.
  const fs::path runs = dir_ / "runs";
  fs::create_directories(runs);
  const auto recorded = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--record", runs.string()});
  EXPECT_EQ(recorded.status, 1) << recorded.err;
  EXPECT_NE(recorded.err.find("no iceoryx RouDi is running"), std::string::npos) << recorded.err;
  EXPECT_TRUE(fs::is_empty(runs)) << "an empty recording left behind";
  // ... but a device it records into stays (`--record /dev/null`; a node of /dev/null's, made
  // here, so that a fault would remove it and not /dev/null: root may remove a device).
  const std::string null_node = (dir_ / "null").string();
  if (::mknod(null_node.c_str(), S_IFCHR | 0600, ::makedev(1, 3)) == 0) {
    const auto into_null = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--record", null_node});
    EXPECT_EQ(into_null.status, 1) << into_null.err;
    EXPECT_NE(into_null.err.find("no iceoryx RouDi is running"), std::string::npos) << into_null.err;
    EXPECT_TRUE(fs::is_character_file(null_node)) << "the device recorded into was removed";
  }
  const auto unwritable = test::run_process({ARCHANGEL_CLI, "run", "--config", path, "--record", "/nonexistent/x.rec"});
  EXPECT_EQ(unwritable.status, 1);
  EXPECT_EQ(unwritable.err.find("RouDi"), std::string::npos) << "the recording is checked first: " << unwritable.err;
  EXPECT_NE(unwritable.err.find("archangel run: --record: cannot write recording /nonexistent/x.rec: "),
            std::string::npos)
      << unwritable.err;
}

// --record DIR --record-max-mb N, as the systemd unit can run it: the recordings of earlier runs
// are deleted, oldest first, only as this run needs their room; a start-up that fails deletes none.
TEST_F(Daemon, TheFlightRecorderKeepsItsDirectoryWithinItsSpaceLimit) {
  const fs::path runs = dir_ / "limited";
  fs::create_directories(runs);
  const auto old = [&](const std::string& name) { return file_of_600_kb(runs, name); };
  const std::string oldest = old("archangel-20260101-000000-11.rec");
  const std::string older = old("archangel-20260102-000000-12.rec");
  EXPECT_EQ(test::run_process({ARCHANGEL_CLI, "run", "--record-max-mb", "1"}).status, 2) << "it needs --record";

  const std::string external = (dir_ / "external-limited.xml").string();
  std::ofstream(external) << "<archangel>\n  <include file=\"" << test::source_dir()
                          << "/config/control-pc.xml\"/>\n  <vision source=\"udp\" address=\"127.0.0.1\" port=\""
                          << free_port() << "\"/>\n  <shm roudi=\"external\"/>\n</archangel>\n";
  const auto failed =
      test::run_process({ARCHANGEL_CLI, "run", "--config", external, "--record", runs.string(), "--record-max-mb", "1"});
  EXPECT_EQ(failed.status, 1) << failed.err;
  EXPECT_TRUE(fs::exists(oldest)) << "a start-up that failed deleted a recording";

  const auto daemon = test::run_process(
      {ARCHANGEL_CLI, "run", "--seconds", "2", "--record", runs.string(), "--record-max-mb", "1"});
  ASSERT_EQ(daemon.status, 0) << daemon.err;
  EXPECT_NE(daemon.err.find("the recordings in " + runs.string() + " within 1 MB (the oldest deleted first)"),
            std::string::npos)
      << daemon.err;
  EXPECT_NE(daemon.err.find("archangel run: flight recorder: " + deleted_for_1_mb(oldest)), std::string::npos)
      << daemon.err;
  EXPECT_FALSE(fs::exists(oldest));
  EXPECT_TRUE(fs::exists(older)) << "600 kB and two seconds of cycles fit in 1 MB";
  const auto left = drivers::recordings_in(runs.string());
  ASSERT_EQ(left.size(), 2U);
  EXPECT_EQ(left[0].path, older);
  std::uint64_t total = 0;
  for (const auto& f : left) total += f.bytes;
  EXPECT_LE(total, 1'000'000U);
  const auto replayed = test::run_process({ARCHANGEL_CLI, "replay", left[1].path});
  EXPECT_EQ(replayed.status, 0) << replayed.err << replayed.out;
  EXPECT_NE(replayed.out.find("the same as recorded in all"), std::string::npos) << replayed.out;
}

// A RouDi that is there but does not answer (stopped, hung): said after 10 s, where iceoryx
// waits a minute and then aborts the process.
TEST_F(Daemon, ARouDiThatDoesNotAnswerIsSaidNotWaitedForAMinute) {
  ASSERT_FALSE(shm::Middleware::roudi_running()) << "another RouDi runs on this machine";
  const IoxRoudi roudi(test::source_dir() + "/config/roudi.toml");
  ASSERT_TRUE(roudi.up()) << "iox-roudi did not come up (is the iceoryx package installed?)";
  roudi.pause();
  const std::int64_t t0 = rt::monotonic_ns();
  const auto r = test::run_process({ARCHANGEL_CLI, "status", "--timeout", "1"});
  const std::int64_t took = rt::monotonic_ns() - t0;
  roudi.resume();
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("archangel: shm: iceoryx's RouDi (/tmp/roudi) takes messages but has not answered this "
                       "process's registration as 'archangel_status_"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("in 10 s: it is stopped, hung or overloaded; restart it"), std::string::npos) << r.err;
  EXPECT_LT(took, 20'000'000'000) << "not iceoryx's minute";
  // The daemon recording into a directory leaves no empty recording behind when it gives up.
  const fs::path runs = dir_ / "unanswered";
  fs::create_directories(runs);
  roudi.pause();
  const auto run = test::run_process({ARCHANGEL_CLI, "run", "--config", external_sim_config(dir_, "archangel_hung"),
                                      "--record", runs.string()});
  roudi.resume();
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_NE(run.err.find("archangel: shm: iceoryx's RouDi (/tmp/roudi) takes messages but has not answered this "
                         "process's registration as 'archangel_hung'"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(fs::is_empty(runs)) << "an empty recording left behind";
  // Answering again, it takes the next process.
  EXPECT_NE(test::run_process({ARCHANGEL_CLI, "status", "--timeout", "1"}).err.find("no daemon published a status"),
            std::string::npos);
}

// An in-process RouDi that cannot have its shared memory: a file size limit below its segments
// (iceoryx 2.0.3 crashes when its ftruncate fails), or a /dev/shm without room for them (a
// container's 64 MB: iceoryx ends the process with SIGBUS as it zeroes them). Refused at start,
// exit 1, saying what it needs and what to do; a recording asked for is not left behind empty.
TEST_F(Daemon, AnInProcessRouDiWithoutRoomForItsSharedMemoryIsRefusedAtStart) {
  const fs::path runs = dir_ / "no-room";
  fs::create_directories(runs);
  const std::string run = std::string(ARCHANGEL_CLI) + " run --seconds 2 --record " + runs.string();
  const auto limited = test::run_process({"/bin/sh", "-c", "ulimit -f 2000 && exec " + run});
  EXPECT_EQ(limited.status, 1) << limited.err;
  EXPECT_NE(limited.err.find(": iceoryx's RouDi in this process needs "), std::string::npos) << limited.err;
  EXPECT_NE(limited.err.find(" of shared memory in /dev/shm (a segment of "), std::string::npos) << limited.err;
  EXPECT_NE(limited.err.find("but this process may not make a file larger than 1.0 MB (its file size limit: "
                             "ulimit -f, a service's LimitFSIZE=): raise the limit, or connect to an external RouDi"),
            std::string::npos)
      << limited.err;
  EXPECT_TRUE(fs::is_empty(runs)) << "an empty recording left behind";
  // `check --machine` says it before: what `run` would refuse on this machine.
  const auto judged = test::run_process(
      {"/bin/sh", "-c",
       "ulimit -f 2000 && exec " + std::string(ARCHANGEL_CLI) + " check --machine --werror --config " +
           test::source_dir() + "/config/control-pc-sim.xml"});
  EXPECT_EQ(judged.status, 1) << judged.err;
  EXPECT_NE(judged.err.find("control-pc-sim.xml: warning: <shm roudi=\"in_process\">: iceoryx's RouDi in this process "
                            "needs "),
            std::string::npos)
      << judged.err;
  EXPECT_NE(judged.err.find("(its file size limit: ulimit -f, a service's LimitFSIZE=)"), std::string::npos) << judged.err;
  // A /dev/shm of 32 MB of its own, in a mount namespace of its own (root's, as on this machine;
  // unshare is util-linux's, essential in Debian).
  if (!fs::exists("/usr/bin/unshare")) GTEST_SKIP() << "no /usr/bin/unshare for a /dev/shm of its own";
  const auto small = test::run_process(
      {"/usr/bin/unshare", "--mount", "/bin/sh", "-c", "mount -t tmpfs -o size=32m tmpfs /dev/shm && exec " + run});
  if (small.err.find("unshare failed") != std::string::npos || small.err.find("mount: ") != std::string::npos) {
    GTEST_SKIP() << "no mount namespace with a tmpfs of its own here: " << small.err;
  }
  EXPECT_EQ(small.status, 1) << small.err;
  EXPECT_NE(small.err.find(" of shared memory in /dev/shm (a segment of "), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("), which has 33.6 MB free (a container's /dev/shm is 64 MB unless it is given more: "
                           "docker run --shm-size=256m, or shm_size in compose)"),
            std::string::npos)
      << small.err;
  EXPECT_EQ(small.err.find("SIGBUS"), std::string::npos) << small.err;
  EXPECT_TRUE(fs::is_empty(runs)) << "an empty recording left behind";
}

TEST_F(Daemon, StatusWithoutADaemonSaysSo) {
  const auto r = test::run_process({ARCHANGEL_CLI, "status", "--timeout", "0.5"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no RouDi runs on this machine"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace archangel
