// `archangel status` reads what another process published: a status of another version, a short
// or faulty one, and a cycle report that is not whole are refused or left out, and nothing shown
// reads outside the messages.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include <archangel/drivers/links.hpp>
#include <archangel/drivers/status.hpp>

#include "test_paths.hpp"
#include "text_files.hpp"

namespace archangel::drivers {
namespace {

std::unique_ptr<StatusReport> status_with_robots(std::uint8_t n) {
  auto s = std::make_unique<StatusReport>();
  s->pid = 42;
  s->cycles = 1000;
  s->robot_count = n;
  for (std::uint8_t i = 0; i < n && i < s->robots.size(); ++i) {
    std::snprintf(s->robots[i].name.data(), s->robots[i].name.size(), "robot-%d", i);
    std::snprintf(s->robots[i].link.data(), s->robots[i].link.size(), "grsim 127.0.0.1:20011");
    s->robots[i].writes = 10U + i;
  }
  return s;
}

TEST(Status, AWholeStatusOfThisVersionIsShownAsTextAndJson) {
  auto s = status_with_robots(2);
  EXPECT_EQ(check_status(*s, sizeof *s), "");
  const std::string text = status_text(*s, nullptr);
  EXPECT_NE(text.find("archangel run (pid 42): running"), std::string::npos) << text;
  EXPECT_EQ(text.find("refused"), std::string::npos) << text;
  s->vision_wrong_size = 3;
  const std::string wrong = status_text(*s, nullptr);
  EXPECT_NE(wrong.find("refused: 3 world frames not of this build's size"), std::string::npos) << wrong;
  EXPECT_NE(text.find("robot-1"), std::string::npos) << text;
  s->robots[1].failed = 2;
  s->robots[1].would_block = 5;
  EXPECT_NE(status_text(*s, nullptr).find("; writes 11 failed 2 would block 5 keep-alives 0 starvation stops 0;"),
            std::string::npos)
      << status_text(*s, nullptr);
  const auto j = nlohmann::json::parse(status_json(*s, nullptr));
  ASSERT_EQ(j["robots"].size(), 2U);
  EXPECT_EQ(j["robots"][1]["name"], "robot-1");
  EXPECT_EQ(j["robots"][1]["writes"], 11);
  EXPECT_EQ(j["vision"]["wrong_size"], 3);
  s->behaviours_hash = 0x7ec6a08ee61802dcULL;
  s->behaviours = 4;
  s->reloads = 1;
  EXPECT_NE(status_text(*s, nullptr).find("behaviours: 4, source hash 7ec6a08ee61802dc, reloaded 1 time\n"),
            std::string::npos);
  const auto b = nlohmann::json::parse(status_json(*s, nullptr))["behaviours"];
  EXPECT_EQ(b["source_hash"], "7ec6a08ee61802dc");
  EXPECT_EQ(b["reloads"], 1);
}

// A daemon is gone when its pid is not there (or a zombie), asked only in its own pid namespace:
// elsewhere the same number may be another process, or none.
TEST(Status, ADaemonIsGoneOnlyWhenItsPidIsNotThereInItsOwnNamespace) {
  ASSERT_NE(pid_namespace(), 0u) << "no /proc/self/ns/pid here";
  DaemonInfo d;
  d.pid = static_cast<std::int32_t>(::getpid());
  d.pid_namespace = pid_namespace();
  EXPECT_FALSE(daemon_gone(d));
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  d.pid = child;
  // Dead but not reaped: a zombie is gone too.
  for (int i = 0; i < 200 && !daemon_gone(d); ++i) ::usleep(5000);
  EXPECT_TRUE(daemon_gone(d));
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(daemon_gone(d));
  d.pid_namespace = pid_namespace() + 1;  // another namespace: its pids are not ours to ask
  EXPECT_FALSE(daemon_gone(d));
  d.pid_namespace = 0;  // a daemon that could not tell
  EXPECT_FALSE(daemon_gone(d));
}

// The vision sender the daemon takes its frames from, and what it dropped from another.
TEST(Status, SaysWhichVisionSenderTheFramesComeFromAndWhatAnotherSent) {
  auto s = status_with_robots(1);
  s->vision_source = static_cast<std::uint8_t>(config::VisionSource::udp);
  EXPECT_NE(status_text(*s, nullptr).find("vision sender: none yet, cameras none\n"), std::string::npos)
      << status_text(*s, nullptr);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["vision"]["sender"].is_null());
  s->vision_sender = 0x0a000005;  // 10.0.0.5
  s->vision_foreign = 120;
  s->vision_other_sender = 0x0a000007;
  const std::string text = status_text(*s, nullptr);
  EXPECT_NE(text.find("vision sender: 10.0.0.5 (the first heard), cameras none\n"
                      "warning: 120 datagrams from another sender (10.0.0.7) dropped: two vision systems send to this "
                      "group and port, and the frames come from the first heard (10.0.0.5); say which is this "
                      "field's with <vision sender=\"...\">\n"),
            std::string::npos)
      << text;
  s->vision_sender_configured = 1;
  s->vision_cameras = 0b1111;
  s->vision_cameras_silent = 0b0100;
  s->vision_camera_silent_ms = 1000;  // <vision camera_silent_ms>, as the daemon's vision thread takes it
  const std::string cameras = status_text(*s, nullptr);
  EXPECT_NE(cameras.find("vision sender: 10.0.0.5 (configured), cameras 0 1 2 3\n"
                         "warning: camera 2 has sent no detection for over 1 s while the others send"),
            std::string::npos)
      << cameras;
  const auto j = nlohmann::json::parse(status_json(*s, nullptr))["vision"];
  EXPECT_EQ(j["sender"], "10.0.0.5");
  EXPECT_TRUE(j["sender_configured"].get<bool>());
  EXPECT_EQ(j["foreign"], 120);
  EXPECT_EQ(j["other_sender"], "10.0.0.7");
  EXPECT_EQ(j["cameras"], nlohmann::json::parse("[0, 1, 2, 3]"));
  EXPECT_EQ(j["cameras_silent"], nlohmann::json::parse("[2]"));
  EXPECT_EQ(j["camera_silent_ms"], 1000);
  EXPECT_TRUE(j["cameras_far"].empty());
  EXPECT_TRUE(j["camera_far_mm"].is_null());
  s->vision_camera_silent_ms = 2500;
  EXPECT_NE(status_text(*s, nullptr).find("warning: camera 2 has sent no detection for over 2.5 s while"),
            std::string::npos);
  // A camera whose calibration is far off the others' (as the filter has learnt it), said until it
  // is calibrated again: the log said it once.
  s->vision_cameras_far = 0b0010;
  s->vision_camera_far_mm = 41.4F;
  const std::string far = status_text(*s, nullptr);
  EXPECT_NE(far.find("warning: camera 1's calibration is 41 mm off the cameras' mean: calibrate it again (meanwhile "
                     "the filter takes the offsets off their views; the log gives each)\n"),
            std::string::npos)
      << far;
  const auto jf = nlohmann::json::parse(status_json(*s, nullptr))["vision"];
  EXPECT_EQ(jf["cameras_far"], nlohmann::json::parse("[1]"));
  EXPECT_EQ(jf["camera_far_mm"], 41);
  s->vision_cameras_far = 0b1001;
  EXPECT_NE(status_text(*s, nullptr).find("warning: cameras 0 3' calibrations are up to 41 mm off the cameras' mean: "
                                          "calibrate them again"),
            std::string::npos);
  // Of only two cameras, both are as far off their mean: they are said as a pair that disagrees.
  const std::uint32_t sending = s->vision_cameras;
  s->vision_cameras = 0b1001;
  EXPECT_NE(status_text(*s, nullptr).find("warning: cameras 0 and 3 disagree by 83 mm where they overlap: calibrate "
                                          "one of them again (with two cameras it cannot be told which is off; "
                                          "meanwhile the filter takes half the difference off each one's views; the "
                                          "log gives it)\n"),
            std::string::npos)
      << status_text(*s, nullptr);
  // A status whose figure is not a number: the cameras are still said.
  s->vision_camera_far_mm = std::numeric_limits<float>::quiet_NaN();
  ASSERT_EQ(check_status(*s, sizeof(StatusReport)), "");
  EXPECT_NE(status_text(*s, nullptr).find("cameras 0 and 3 disagree by over 50 mm"), std::string::npos);
  s->vision_cameras = sending;
  EXPECT_NE(status_text(*s, nullptr).find("cameras 0 3' calibrations are over 25 mm off"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["vision"]["camera_far_mm"].is_null());
  s->vision_cameras_far = 0;
  // Frames from shared memory or the simulator: no sender to name.
  s->vision_source = static_cast<std::uint8_t>(config::VisionSource::shm);
  EXPECT_EQ(status_text(*s, nullptr).find("vision sender"), std::string::npos);
}

// With <vision source="shm"> the counters, sender and cameras are the vision process's, and it is
// named; without one that says, that is said instead.
TEST(Status, FramesFromAVisionProcessShowWhatItHearsAndWhichProcessItIs) {
  auto s = status_with_robots(1);
  s->vision_source = static_cast<std::uint8_t>(config::VisionSource::shm);
  const std::string none = status_text(*s, nullptr);
  EXPECT_NE(none.find("vision process: none says what it hears (none runs, or the frames come from another program "
                      "than `archangel vision`)\n"),
            std::string::npos)
      << none;
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["vision"]["process_pid"].is_null());
  s->vision_process_pid = 4242;
  s->vision_packets = 900;
  s->vision_sender = 0x0a000005;
  s->vision_cameras = 0b11;
  s->vision_cameras_silent = 0b10;
  s->vision_camera_silent_ms = 1000;  // the vision process's
  s->vision_foreign = 3;
  s->vision_other_sender = 0x0a000007;
  const std::string text = status_text(*s, nullptr);
  EXPECT_EQ(text.find("vision process: none"), std::string::npos) << text;
  EXPECT_NE(text.find("vision: 0 frames, 900 packets"), std::string::npos) << text;
  EXPECT_NE(text.find("vision process (pid 4242): sender 10.0.0.5 (the first heard), cameras 0 1\n"
                      "warning: camera 1 has sent no detection for over 1 s while the others send"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("warning: 3 datagrams from another sender (10.0.0.7) dropped"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(status_json(*s, nullptr))["vision"];
  EXPECT_EQ(j["process_pid"], 4242);
  EXPECT_EQ(j["packets"], 900);
  EXPECT_EQ(j["sender"], "10.0.0.5");
  EXPECT_EQ(j["cameras_silent"], nlohmann::json::parse("[1]"));
  s->vision_cameras_far = 0b01;  // what the vision process's filter learnt
  s->vision_camera_far_mm = 30;
  EXPECT_NE(status_text(*s, nullptr).find("warning: camera 0's calibration is 30 mm off the cameras' mean"),
            std::string::npos);
  // The daemon's own vision, or the simulator: no process to name.
  s->vision_source = static_cast<std::uint8_t>(config::VisionSource::udp);
  EXPECT_EQ(status_text(*s, nullptr).find("vision process"), std::string::npos);
}

// What a vision process says of itself names the cameras its filter found far off the others.
TEST(Status, AVisionProcessSaysWhichCamerasAreFarOffTheOthers) {
  VisionProcessStatus v;
  v.pid = 77;
  v.cameras = 0b1111;
  std::snprintf(v.endpoint.data(), v.endpoint.size(), "UDP 224.5.23.2:10006");
  EXPECT_EQ(describe_vision_process(v).find("calibration"), std::string::npos);
  v.cameras_far = 0b0100;
  v.camera_far_mm = 39.6F;
  EXPECT_NE(describe_vision_process(v).find("; cameras 0 1 2 3; camera 2's calibration is 40 mm off the cameras' mean"),
            std::string::npos)
      << describe_vision_process(v);
  v.camera_far_mm = -1;  // not a figure a filter gives: not said, the camera still is
  ASSERT_EQ(check_vision_status(v, sizeof v), "");
  EXPECT_NE(describe_vision_process(v).find("camera 2's calibration is over 25 mm off"), std::string::npos);
  v.cameras = v.cameras_far = 0b0110;  // the only two: a pair that disagrees
  v.camera_far_mm = 20;
  EXPECT_NE(describe_vision_process(v).find("; cameras 1 2; cameras 1 and 2 disagree by 40 mm where they overlap"),
            std::string::npos)
      << describe_vision_process(v);
}

// What a vision process publishes is read only when it is whole and of this version, its texts
// terminated whatever came.
TEST(Status, AVisionProcessStatusIsTakenOnlyWholeAndOfThisVersion) {
  VisionProcessStatus v;
  v.endpoint.fill('x');
  v.nothing_heard.fill('y');
  EXPECT_EQ(check_vision_status(v, sizeof v), "");
  EXPECT_EQ(std::strlen(v.endpoint.data()), v.endpoint.size() - 1);
  EXPECT_EQ(std::strlen(v.nothing_heard.data()), v.nothing_heard.size() - 1);
  EXPECT_NE(check_vision_status(v, sizeof v - 8).find("the vision process publishes its status in version 4 (504 "
                                                     "bytes), this archangel reads version 4 (512 bytes)"),
            std::string::npos);
  // What makes its cameras silent is a time <vision camera_silent_ms> allows, or it is not a status at all.
  v.camera_silent_ms = 99;
  EXPECT_EQ(check_vision_status(v, sizeof v),
            "the vision process's status says a camera is silent after 99 ms, outside 100..60000: not a status of a "
            "working archangel vision");
  v.camera_silent_ms = 60'000;
  EXPECT_EQ(check_vision_status(v, sizeof v), "");
  EXPECT_NE(check_vision_status(v, 4).find("no version mark"), std::string::npos);
  v.version = 7;
  EXPECT_NE(check_vision_status(v, sizeof v).find("a vision process of another archangel"), std::string::npos);
  v.magic = 0;
  EXPECT_NE(check_vision_status(v, sizeof v).find("is not a vision process's status"), std::string::npos);
}

// What a robot's link hears back: nothing for a link that only sends; the answers, their errors and
// the ball contact for one whose far end answers (the SSL simulation protocol's simulator).
TEST(Status, SaysWhatARobotsLinkHearsBack) {
  auto s = status_with_robots(2);
  EXPECT_EQ(status_text(*s, nullptr).find("link answers"), std::string::npos);
  auto j = nlohmann::json::parse(status_json(*s, nullptr));
  EXPECT_TRUE(j["robots"][0]["link_answers"].is_null()) << "a link that only sends";
  s->robots[1].link_answers = 1;
  s->robots[1].answers = 1200;
  s->robots[1].answer_errors = 3;
  s->robots[1].ball_contact = static_cast<std::uint8_t>(BallContact::yes);
  const std::string text = status_text(*s, nullptr);
  EXPECT_NE(text.find("    link answers 1200, errors 3; ball contact yes\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("link answers"), text.rfind("link answers")) << "robot-0's link only sends";
  j = nlohmann::json::parse(status_json(*s, nullptr));
  EXPECT_EQ(j["robots"][1]["link_answers"], nlohmann::json::parse(R"({"answers":1200,"errors":3,"ball_contact":true})"));
  s->robots[1].ball_contact = static_cast<std::uint8_t>(BallContact::no);
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, nullptr))["robots"][1]["link_answers"]["ball_contact"], false);
  s->robots[1].ball_contact = static_cast<std::uint8_t>(BallContact::unknown);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["robots"][1]["link_answers"]["ball_contact"].is_null());
  EXPECT_NE(status_text(*s, nullptr).find("ball contact unknown"), std::string::npos);
}

// A serial bridge that does not read: its writes succeed (the discards make room), so only the
// discards say that the robot gets nothing. Not said for a link that has had none.
TEST(Status, SaysARobotsLinkWhoseFarEndDoesNotRead) {
  auto s = status_with_robots(2);
  EXPECT_EQ(status_text(*s, nullptr).find("did not read"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, nullptr))["robots"][0]["stale_discards"], 0);
  s->robots[1].stale_discards = 7;
  const std::string text = status_text(*s, nullptr);
  const std::string said = "    link: 7 times the far end did not read until the tty's buffer was full: the commands "
                           "waiting there were discarded\n";
  ASSERT_NE(text.find(said), std::string::npos) << text;
  EXPECT_GT(text.find(said), text.find("robot-1")) << "under robot-1: " << text;
  s->robots[1].stale_discards = 1;
  EXPECT_NE(status_text(*s, nullptr).find("    link: 1 time the far end"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, nullptr))["robots"][1]["stale_discards"], 1);
}

// The flight recorder's state: not said when the daemon does not record; what it has written
// while it records; why it stopped when it did.
// docs/deployment.md documents every field of `status --json`, nested ones too.
TEST(Status, TheDeploymentGuideDocumentsEveryJsonField) {
  const std::string guide = test::read_text(test::source_dir() + "/docs/deployment.md");
  const auto at = guide.find("### What `archangel status --json` says");
  ASSERT_NE(at, std::string::npos) << "docs/deployment.md has no section on status --json";
  const std::string section = guide.substr(at, guide.find("\n#", at + 1) - at);
  auto s = status_with_robots(1);
  s->recorder = StatusReport::kRecording;
  s->robots[0].link_answers = 1;
  const auto d = std::make_unique<DaemonInfo>();
  d->pid = s->pid;
  d->configuration_hash = 1;
  std::snprintf(d->configuration.data(), d->configuration.size(), "/etc/archangel/control-pc.xml");
  const auto j = nlohmann::json::parse(status_json(*s, nullptr, d.get()));
  std::size_t fields = 0;
  const auto documented = [&](const std::string& where, const nlohmann::json& object) {
    for (const auto& [key, value] : object.items()) {
      ++fields;
      EXPECT_NE(section.find("`" + key + "`"), std::string::npos) << where << key << " is not in docs/deployment.md";
    }
  };
  documented("", j);
  for (const auto& [key, value] : j.items()) {
    if (value.is_object()) documented(key + ".", value);
  }
  ASSERT_EQ(j["robots"].size(), 1U);
  documented("robots[].", j["robots"][0]);
  documented("robots[].command.", j["robots"][0]["command"]);
  documented("robots[].link_answers.", j["robots"][0]["link_answers"]);
  EXPECT_GE(fields, 50U);
}

TEST(Status, SaysWhatTheFlightRecorderHasWritten) {
  auto s = status_with_robots(1);
  EXPECT_EQ(status_text(*s, nullptr).find("recording"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["recording"].is_null());
  s->recorder = StatusReport::kRecording;
  s->recorded_cycles = 1200;
  s->recorded_frames = 360;
  std::snprintf(s->recording_path.data(), s->recording_path.size(), "/var/lib/archangel/run.rec");
  EXPECT_NE(status_text(*s, nullptr).find("recording: 1200 cycles and 360 frames into /var/lib/archangel/run.rec\n"),
            std::string::npos)
      << status_text(*s, nullptr);
  s->recorder = StatusReport::kRecorderStopped;
  s->recording_missing = 7;
  std::snprintf(s->recorder_stopped.data(), s->recorder_stopped.size(), "no space left on device");
  EXPECT_NE(status_text(*s, nullptr)
                .find("into /var/lib/archangel/run.rec, 7 cycles missing (the telemetry ring was full); stopped: "
                      "no space left on device\n"),
            std::string::npos)
      << status_text(*s, nullptr);
  const auto j = nlohmann::json::parse(status_json(*s, nullptr))["recording"];
  EXPECT_EQ(j["path"], "/var/lib/archangel/run.rec");
  EXPECT_EQ(j["cycles"], 1200);
  EXPECT_EQ(j["frames"], 360);
  EXPECT_EQ(j["missing_cycles"], 7);
  EXPECT_TRUE(j["stopped"].get<bool>());
  EXPECT_EQ(j["why"], "no space left on device");
}

TEST(Status, AnotherVersionOrSizeOrNoStatusAtAllIsRefusedWithWhatIsWrong) {
  auto s = status_with_robots(1);
  s->version = StatusReport::kVersion + 1;
  const std::string version = check_status(*s, sizeof *s);
  EXPECT_NE(version.find("status of version " + std::to_string(StatusReport::kVersion + 1)), std::string::npos)
      << version;
  EXPECT_NE(version.find("this archangel reads version " + std::to_string(StatusReport::kVersion)), std::string::npos)
      << version;

  s = status_with_robots(1);
  const std::string shorter = check_status(*s, sizeof *s - 8);
  EXPECT_NE(shorter.find("(" + std::to_string(sizeof *s - 8) + " bytes)"), std::string::npos) << shorter;

  s = status_with_robots(1);
  s->magic = 0;
  const std::string other = check_status(*s, sizeof *s);
  EXPECT_NE(other.find("is not a status this archangel can read"), std::string::npos) << other;
  EXPECT_NE(other.find("a daemon of an older archangel"), std::string::npos) << other;
  EXPECT_NE(check_status(*status_with_robots(1), 4), "");
}

// A faulty publisher's counts and texts: the robot count is clamped to the capacity and every text
// ends inside its field (ASan would see a read outside them).
TEST(Status, ACountBeyondTheCapacityAndUnterminatedTextsStayInside) {
  auto s = status_with_robots(0);
  s->robot_count = 255;
  s->time_ns = INT64_MAX;  // an uptime that no int64 holds (found by fuzz_status_report under UBSan)
  s->started_ns = INT64_MIN;
  for (auto& r : s->robots) {
    std::memset(r.name.data(), 'n', r.name.size());
    std::memset(r.link.data(), 'l', r.link.size());
    std::memset(r.behaviour.data(), 'b', r.behaviour.size());
  }
  ASSERT_EQ(check_status(*s, sizeof *s), "");
  EXPECT_EQ(s->robot_count, s->robots.size());
  const auto j = nlohmann::json::parse(status_json(*s, nullptr));
  ASSERT_EQ(j["robots"].size(), s->robots.size());
  EXPECT_EQ(j["robots"][15]["name"].get<std::string>(), std::string(StatusReport::kName - 1, 'n'));
  EXPECT_EQ(j["robots"][15]["behaviour"].get<std::string>(), std::string(StatusReport::kText - 1, 'b'));
  EXPECT_NE(status_text(*s, nullptr).find(std::string(StatusReport::kText - 1, 'l')), std::string::npos);
  EXPECT_GT(j["uptime_s"].get<double>(), 1.8e10);
}

TEST(Status, OnlyAWholeCycleReportGivesTheCommands) {
  auto c = std::make_unique<rt::CycleReport>();
  c->header.robot_count = 1;
  c->robots[0].command.vx = 123;
  EXPECT_TRUE(check_cycle_report(*c, c->bytes()));
  EXPECT_FALSE(check_cycle_report(*c, c->bytes() - 1));
  EXPECT_FALSE(check_cycle_report(*c, 8));
  c->header.robot_count = 200;  // more robots than there is room for
  EXPECT_FALSE(check_cycle_report(*c, sizeof *c));
  c->header.robot_count = 1;
  auto s = status_with_robots(2);
  ASSERT_EQ(check_status(*s, sizeof *s), "");
  const auto j = nlohmann::json::parse(status_json(*s, c.get()));
  EXPECT_EQ(j["robots"][0]["command"]["vx"], 123);
  EXPECT_EQ(j["robots"][1]["command"]["vx"], 0) << "the report has one robot: the second's is the status's own";
  // The command's kind by name, in the text too; a kind no build has (a faulty publisher) is "?".
  c->robots[0].command.kind = shm::CommandKind::velocity;
  s->robots[1].kind = static_cast<std::uint8_t>(shm::CommandKind::stop);
  const auto named = nlohmann::json::parse(status_json(*s, c.get()));
  EXPECT_EQ(named["robots"][0]["command"]["kind"], "velocity");
  EXPECT_EQ(named["robots"][1]["command"]["kind"], "stop");
  const std::string text = status_text(*s, c.get());
  EXPECT_NE(text.find("; command velocity vx 123 vy 0 omega 0.00;"), std::string::npos) << text;
  EXPECT_NE(text.find("; command stop vx 0 vy 0 omega 0.00;"), std::string::npos) << text;
  s->robots[1].kind = 200;
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, c.get()))["robots"][1]["command"]["kind"], "?");
  // A safe stop for want of vision in the newest cycle: said, in the text and the JSON; nothing to
  // say without a cycle report.
  const std::string stopped = "warning: every robot is stopped: the newest control cycle had no fresh world frame";
  EXPECT_FALSE(named["stale"].get<bool>());
  EXPECT_EQ(text.find(stopped), std::string::npos) << text;
  c->header.stale = 1;
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, c.get()))["stale"].get<bool>());
  EXPECT_NE(status_text(*s, c.get()).find(stopped), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["stale"].is_null());
  EXPECT_EQ(status_text(*s, nullptr).find(stopped), std::string::npos);
  // For how long, once the status has seen it (it is made once a second).
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, c.get()))["standing_s"].get<double>(), 0.0);
  s->standing_ms = 12'345;
  EXPECT_EQ(nlohmann::json::parse(status_json(*s, c.get()))["standing_s"].get<double>(), 12.345);
  const std::string standing = status_text(*s, c.get());
  EXPECT_NE(standing.find("warning: every robot is stopped: no fresh world frame for 12.3 s (the daemon's log says "
                          "why once it has lasted 2 s)"),
            std::string::npos)
      << standing;
  c->header.stale = 0;  // fresh again in the newest cycle: the status's second-old figure is not said
  EXPECT_EQ(status_text(*s, c.get()).find("every robot is stopped"), std::string::npos);
}

std::unique_ptr<DaemonInfo> daemon_info(std::int32_t pid, const char* configuration, std::uint64_t hash) {
  auto d = std::make_unique<DaemonInfo>();
  d->pid = pid;
  d->configuration_hash = hash;
  std::snprintf(d->configuration.data(), d->configuration.size(), "%s", configuration);
  std::snprintf(d->archangel.data(), d->archangel.size(), "0.1.0");
  return d;
}

// What the daemon runs comes on its own topic: shown with the status of the same daemon (pid), as
// a configuration file and its source hash; not with another daemon's status; "none from a file"
// for a configuration made in memory; a path that did not fit is not shown cut.
TEST(Status, ShowsTheConfigurationTheDaemonRuns) {
  auto s = status_with_robots(1);
  auto d = daemon_info(42, "/etc/archangel/control-pc.xml", 0xf2a066252c7d2dbfULL);
  ASSERT_EQ(check_daemon_info(*d, sizeof *d), "");
  const std::string text = status_text(*s, nullptr, d.get());
  EXPECT_NE(text.find("running, up 0.0 s, control thread best effort\nconfiguration: /etc/archangel/control-pc.xml, "
                      "source hash f2a066252c7d2dbf (archangel 0.1.0)\n"),
            std::string::npos)
      << text;
  const auto j = nlohmann::json::parse(status_json(*s, nullptr, d.get()))["configuration"];
  EXPECT_EQ(j["file"], "/etc/archangel/control-pc.xml");
  EXPECT_EQ(j["source_hash"], "f2a066252c7d2dbf");
  EXPECT_EQ(j["archangel"], "0.1.0");

  const auto other = daemon_info(43, "/elsewhere.xml", 1);
  EXPECT_EQ(status_text(*s, nullptr, other.get()).find("configuration"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr, other.get()))["configuration"].is_null());
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr))["configuration"].is_null());

  const auto memory = daemon_info(42, "", 0);
  EXPECT_NE(status_text(*s, nullptr, memory.get()).find("\nconfiguration: none from a file (archangel 0.1.0)\n"),
            std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(status_json(*s, nullptr, memory.get()))["configuration"]["file"].is_null());

  auto cut = daemon_info(42, "/a/path/that/was/cut", 7);
  cut->configuration_cut = 1;
  ASSERT_EQ(check_daemon_info(*cut, sizeof *cut), "");
  EXPECT_EQ(cut->configuration[0], '\0');
  EXPECT_NE(status_text(*s, nullptr, cut.get()).find("configuration: (its path is too long to publish), source hash "),
            std::string::npos);
}

TEST(Status, ADaemonsInformationOfAnotherVersionOrSizeIsRefusedAndItsTextsStayInside) {
  auto d = daemon_info(42, "/x.xml", 1);
  d->version = DaemonInfo::kVersion + 1;
  const std::string version = check_daemon_info(*d, sizeof *d);
  EXPECT_NE(version.find("information in version " + std::to_string(DaemonInfo::kVersion + 1)), std::string::npos)
      << version;
  d = daemon_info(42, "/x.xml", 1);
  EXPECT_NE(check_daemon_info(*d, sizeof *d - 4).find("(" + std::to_string(sizeof *d - 4) + " bytes)"),
            std::string::npos);
  d->magic = 0;
  EXPECT_NE(check_daemon_info(*d, sizeof *d).find("is not a daemon's information"), std::string::npos);
  EXPECT_NE(check_daemon_info(*d, 4), "");
  d = daemon_info(42, "", 1);
  std::memset(d->configuration.data(), 'c', d->configuration.size());
  std::memset(d->archangel.data(), 'v', d->archangel.size());
  ASSERT_EQ(check_daemon_info(*d, sizeof *d), "");
  const auto j = nlohmann::json::parse(status_json(*status_with_robots(1), nullptr, d.get()))["configuration"];
  EXPECT_EQ(j["file"].get<std::string>(), std::string(d->configuration.size() - 1, 'c'));
  EXPECT_EQ(j["archangel"].get<std::string>(), std::string(d->archangel.size() - 1, 'v'));
}

}  // namespace
}  // namespace archangel::drivers
