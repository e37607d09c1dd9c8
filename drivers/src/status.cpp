#include "archangel/drivers/status.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include <archangel/behaviours/dump.hpp>
#include <archangel/drivers/links.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <nlohmann/json.hpp>

namespace archangel::drivers {

namespace {

template <std::size_t N>
void terminate_text(std::array<char, N>& text) noexcept {
  text[N - 1] = '\0';
}

[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* format, ...) {
  char line[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (n > 0) out.append(line, std::min(static_cast<std::size_t>(n), sizeof line - 1));
}

using ull = unsigned long long;

// In double: the two times come from another process and their difference may not fit.
double uptime_s(const StatusReport& s) noexcept {
  return (static_cast<double>(s.time_ns) - static_cast<double>(s.started_ns)) * 1e-9;
}

// The robot's newest command: from the cycle report when it has the robot, else the status's.
const shm::Command* command_of(const rt::CycleReport* cycle, std::size_t i) noexcept {
  return cycle != nullptr && i < cycle->header.robot_count ? &cycle->robots[i].command : nullptr;
}

// The daemon's information when it is of the daemon whose status this is.
const DaemonInfo* of_status(const StatusReport& s, const DaemonInfo* daemon) noexcept {
  return daemon != nullptr && daemon->pid == s.pid ? daemon : nullptr;
}

// A robot's ball contact as its link's far end said it last (BallContact).
const char* contact_text(std::uint8_t c) noexcept {
  return c == static_cast<std::uint8_t>(BallContact::yes)  ? "yes"
         : c == static_cast<std::uint8_t>(BallContact::no) ? "no"
                                                           : "unknown";
}

// What a robot's link has heard back from its far end; null for a link that only sends.
nlohmann::json link_answers_json(const StatusReport::Robot& r) {
  if (r.link_answers == 0) return nullptr;
  const auto contact = static_cast<BallContact>(r.ball_contact);
  return {{"answers", r.answers},
          {"errors", r.answer_errors},
          {"ball_contact", contact == BallContact::yes  ? nlohmann::json(true)
                           : contact == BallContact::no ? nlohmann::json(false)
                                                        : nlohmann::json(nullptr)}};
}

nlohmann::json cameras_json(std::uint32_t mask) {
  auto out = nlohmann::json::array();
  for (std::uint32_t c = 0; c < 32; ++c) {
    if ((mask & (1u << c)) != 0) out.push_back(c);
  }
  return out;
}

std::string topic_name(const shm::Topic& t) { return std::string(t.service) + "/" + t.instance + "/" + t.event; }

}  // namespace

std::string check_daemon_info(DaemonInfo& d, std::uint32_t size) {
  if (size < 2 * sizeof(std::uint32_t) || d.magic != DaemonInfo::kMagic) {
    return "what was published on " + topic_name(kDaemonTopic) + " is not a daemon's information this archangel " +
           "can read (" + std::to_string(size) + " bytes, no version mark): not an archangel of this kind";
  }
  if (d.version != DaemonInfo::kVersion || size != sizeof(DaemonInfo)) {
    return "the daemon publishes its information in version " + std::to_string(d.version) + " (" +
           std::to_string(size) + " bytes), this archangel reads version " + std::to_string(DaemonInfo::kVersion) +
           " (" + std::to_string(sizeof(DaemonInfo)) + " bytes): a daemon of another archangel";
  }
  terminate_text(d.archangel);
  terminate_text(d.configuration);
  if (d.configuration_cut != 0) d.configuration[0] = '\0';
  return {};
}

std::string check_status(StatusReport& s, std::uint32_t size) {
  if (size < 2 * sizeof(std::uint32_t) || s.magic != StatusReport::kMagic) {
    return "what was published on " + topic_name(kStatusTopic) + " is not a status this archangel can read (" +
           std::to_string(size) +
           " bytes, no version mark): a daemon of an older archangel, or not an archangel at all";
  }
  if (s.version != StatusReport::kVersion || size != sizeof(StatusReport)) {
    return "the daemon publishes a status of version " + std::to_string(s.version) + " (" + std::to_string(size) +
           " bytes), this archangel reads version " + std::to_string(StatusReport::kVersion) + " (" +
           std::to_string(sizeof(StatusReport)) + " bytes): run the status of the daemon's own archangel";
  }
  s.robot_count = static_cast<std::uint8_t>(std::min<std::size_t>(s.robot_count, s.robots.size()));
  terminate_text(s.recording_path);
  terminate_text(s.recorder_stopped);
  if (!(s.vision_camera_far_mm >= 0 && s.vision_camera_far_mm <= 1e6F)) s.vision_camera_far_mm = 0;  // not known
  for (auto& r : s.robots) {
    terminate_text(r.name);
    terminate_text(r.link);
    terminate_text(r.behaviour);
  }
  return {};
}

std::string check_vision_status(VisionProcessStatus& v, std::uint32_t size) {
  if (size < 2 * sizeof(std::uint32_t) || v.magic != VisionProcessStatus::kMagic) {
    return "what was published on " + topic_name(kVisionStatusTopic) + " is not a vision process's status this " +
           "archangel can read (" + std::to_string(size) + " bytes, no version mark)";
  }
  if (v.version != VisionProcessStatus::kVersion || size != sizeof(VisionProcessStatus)) {
    return "the vision process publishes its status in version " + std::to_string(v.version) + " (" +
           std::to_string(size) + " bytes), this archangel reads version " +
           std::to_string(VisionProcessStatus::kVersion) + " (" + std::to_string(sizeof(VisionProcessStatus)) +
           " bytes): a vision process of another archangel";
  }
  using config::VisionConfig;
  if (v.camera_silent_ms < VisionConfig::kCameraSilentMinMs || v.camera_silent_ms > VisionConfig::kCameraSilentMaxMs) {
    return "the vision process's status says a camera is silent after " + std::to_string(v.camera_silent_ms) +
           " ms, outside " + std::to_string(VisionConfig::kCameraSilentMinMs) + ".." +
           std::to_string(VisionConfig::kCameraSilentMaxMs) + ": not a status of a working archangel vision";
  }
  terminate_text(v.endpoint);
  terminate_text(v.nothing_heard);
  if (!(v.camera_far_mm >= 0 && v.camera_far_mm <= 1e6F)) v.camera_far_mm = 0;  // not known
  return {};
}

bool check_cycle_report(const rt::CycleReport& c, std::uint32_t size) noexcept {
  return size >= sizeof(rt::CycleHeader) && c.header.robot_count <= c.robots.size() && size == c.bytes();
}

std::string status_json(const StatusReport& s, const rt::CycleReport* cycle, const DaemonInfo* daemon) {
  nlohmann::json j;
  j["pid"] = s.pid;
  if (const DaemonInfo* d = of_status(s, daemon); d != nullptr) {
    const bool hashed = d->configuration_hash != 0;
    j["configuration"] = {{"file", d->configuration[0] != '\0' ? nlohmann::json(d->configuration.data()) : nullptr},
                          {"source_hash", hashed ? nlohmann::json(behaviours::hex64(d->configuration_hash)) : nullptr},
                          {"archangel", std::string(d->archangel.data())}};
  } else {
    j["configuration"] = nullptr;
  }
  j["running"] = s.running != 0;
  j["uptime_s"] = uptime_s(s);
  j["control_fifo"] = s.control_fifo != 0;
  j["cycles"] = s.cycles;
  j["stale_cycles"] = s.stale_cycles;
  j["deadline_misses"] = s.deadline_misses;
  j["overruns"] = s.overruns;
  j["wakeup_ns"] = {{"p50", s.wakeup_p50_ns}, {"p99", s.wakeup_p99_ns}, {"max", s.wakeup_max_ns}};
  j["run_ns"] = {{"p50", s.run_p50_ns}, {"p99", s.run_p99_ns}, {"max", s.run_max_ns}};
  j["frame_age_ns"] = cycle != nullptr ? cycle->header.frame_age_ns : s.frame_age_ns;
  j["stale"] = cycle != nullptr ? nlohmann::json(cycle->header.stale != 0) : nullptr;
  j["standing_s"] = static_cast<double>(s.standing_ms) / 1000.0;
  j["vision"] = {{"frames", s.vision_frames},
                 {"packets", s.vision_packets},
                 {"malformed", s.vision_malformed},
                 {"oversized", s.vision_oversized},
                 {"unpublished", s.vision_unpublished},
                 {"wrong_size", s.vision_wrong_size},
                 {"sender", s.vision_sender != 0 ? nlohmann::json(ipv4_text(s.vision_sender)) : nullptr},
                 {"sender_configured", s.vision_sender_configured != 0},
                 {"foreign", s.vision_foreign},
                 {"other_sender",
                  s.vision_foreign != 0 ? nlohmann::json(ipv4_text(s.vision_other_sender)) : nullptr},
                 {"cameras", cameras_json(s.vision_cameras)},
                 {"cameras_silent", cameras_json(s.vision_cameras_silent)},
                 {"cameras_far", cameras_json(s.vision_cameras_far)},
                 {"camera_far_mm", s.vision_cameras_far != 0 && s.vision_camera_far_mm > 0
                                       ? nlohmann::json(std::round(s.vision_camera_far_mm))
                                       : nullptr},
                 {"camera_silent_ms",
                  s.vision_camera_silent_ms != 0 ? nlohmann::json(s.vision_camera_silent_ms) : nullptr},
                 {"future_frames", s.future_frames},
                 {"implausible_objects", s.implausible_objects},
                 {"process_pid", s.vision_process_pid != 0 ? nlohmann::json(s.vision_process_pid) : nullptr}};
  j["reports"] = {{"published", s.reports_published}, {"dropped", s.reports_dropped}};
  j["behaviours"] = {{"source_hash", behaviours::hex64(s.behaviours_hash)}, {"count", s.behaviours},
                     {"reloads", s.reloads}};
  if (s.recorder != StatusReport::kNotRecording) {
    j["recording"] = {{"path", std::string(s.recording_path.data())},
                      {"cycles", s.recorded_cycles},
                      {"frames", s.recorded_frames},
                      {"missing_cycles", s.recording_missing},
                      {"stopped", s.recorder == StatusReport::kRecorderStopped},
                      {"why", std::string(s.recorder_stopped.data())}};
  } else {
    j["recording"] = nullptr;
  }
  j["robots"] = nlohmann::json::array();
  for (std::size_t i = 0; i < s.robot_count && i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    const shm::Command* cmd = command_of(cycle, i);
    j["robots"].push_back({{"name", std::string(r.name.data())},
                           {"link", std::string(r.link.data())},
                           {"link_ok", r.link_ok != 0},
                           {"behaviour", std::string(r.behaviour.data())},
                           {"command", {{"kind", shm::name(cmd ? cmd->kind : static_cast<shm::CommandKind>(r.kind))},
                                        {"vx", cmd ? cmd->vx : r.vx},
                                        {"vy", cmd ? cmd->vy : r.vy},
                                        {"omega", cmd ? cmd->omega : r.omega}}},
                           {"writes", r.writes},
                           {"failed", r.failed},
                           {"would_block", r.would_block},
                           {"stale_discards", r.stale_discards},
                           {"keep_alives", r.keep_alives},
                           {"starvation_stops", r.starvation_stops},
                           {"replans", r.replans},
                           {"link_answers", link_answers_json(r)}});
  }
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string status_text(const StatusReport& s, const rt::CycleReport* cycle, const DaemonInfo* daemon) {
  std::string out;
  const double up = uptime_s(s);
  appendf(out, "archangel run (pid %d): %s, up %.1f s, control thread %s\n", s.pid,
          s.running != 0 ? "running" : "stopped", up, s.control_fifo != 0 ? "SCHED_FIFO" : "best effort");
  if (const DaemonInfo* d = of_status(s, daemon); d != nullptr) {
    if (d->configuration[0] == '\0' && d->configuration_hash == 0) {
      out += "configuration: none from a file";
    } else {
      out += "configuration: ";
      out += d->configuration[0] != '\0' ? d->configuration.data() : "(its path is too long to publish)";
      if (d->configuration_hash != 0) out += ", source hash " + behaviours::hex64(d->configuration_hash);
    }
    out += " (archangel " + std::string(d->archangel.data()) + ")\n";
  }
  appendf(out, "cycles %llu, safe stops (stale vision) %llu, deadline misses %llu, overruns %llu\n",
          static_cast<ull>(s.cycles), static_cast<ull>(s.stale_cycles), static_cast<ull>(s.deadline_misses),
          static_cast<ull>(s.overruns));
  appendf(out, "wake-up p50 %.1f us p99 %.1f us max %.1f us; run p50 %.1f us p99 %.1f us max %.1f us\n",
          static_cast<double>(s.wakeup_p50_ns) * 1e-3, static_cast<double>(s.wakeup_p99_ns) * 1e-3,
          static_cast<double>(s.wakeup_max_ns) * 1e-3, static_cast<double>(s.run_p50_ns) * 1e-3,
          static_cast<double>(s.run_p99_ns) * 1e-3, static_cast<double>(s.run_max_ns) * 1e-3);
  appendf(out, "behaviours: %u, source hash %s, reloaded %u time%s\n", s.behaviours,
          behaviours::hex64(s.behaviours_hash).c_str(), s.reloads, s.reloads == 1 ? "" : "s");
  if (s.recorder != StatusReport::kNotRecording) {
    appendf(out, "recording: %llu cycle%s and %llu frame%s into %s", static_cast<ull>(s.recorded_cycles),
            s.recorded_cycles == 1 ? "" : "s", static_cast<ull>(s.recorded_frames), s.recorded_frames == 1 ? "" : "s",
            s.recording_path.data());
    if (s.recording_missing != 0) {
      appendf(out, ", %llu cycles missing (the telemetry ring was full)", static_cast<ull>(s.recording_missing));
    }
    if (s.recorder == StatusReport::kRecorderStopped) appendf(out, "; stopped: %s", s.recorder_stopped.data());
    out += "\n";
  }
  const std::int64_t age = cycle != nullptr ? cycle->header.frame_age_ns : s.frame_age_ns;
  appendf(out, "vision: %llu frames, %llu packets, %llu malformed, %llu oversized; newest frame age %s\n",
          static_cast<ull>(s.vision_frames), static_cast<ull>(s.vision_packets), static_cast<ull>(s.vision_malformed),
          static_cast<ull>(s.vision_oversized), age < 0 ? "(none)" : (std::to_string(age / 1000) + " us").c_str());
  if (cycle != nullptr && cycle->header.stale != 0 && s.running != 0) {
    // How long: as of the status (made once a second), which may not have seen this standstill yet.
    if (s.standing_ms != 0) {
      appendf(out, "warning: every robot is stopped: no fresh world frame for %.1f s", s.standing_ms / 1000.0);
    } else {
      out += "warning: every robot is stopped: the newest control cycle had no fresh world frame";
    }
    out += " (the daemon's log says why once it has lasted 2 s)\n";
  }
  const bool from_process = s.vision_source == static_cast<std::uint8_t>(config::VisionSource::shm);
  if (from_process && s.vision_process_pid == 0) {
    out += "vision process: none says what it hears (none runs, or the frames come from another program than "
           "`archangel vision`)\n";
  }
  if (s.vision_source == static_cast<std::uint8_t>(config::VisionSource::udp) ||
      (from_process && s.vision_process_pid != 0)) {
    if (from_process) appendf(out, "vision process (pid %d): ", s.vision_process_pid);
    out += std::string(from_process ? "sender " : "vision sender: ") +
           describe_sender(s.vision_sender, s.vision_sender_configured != 0) + ", cameras " +
           camera_list(s.vision_cameras) + "\n";
    const std::uint32_t silent = s.vision_cameras_silent & s.vision_cameras;
    if (silent != 0) {
      out += "warning: " + describe_silent_cameras(silent, s.vision_cameras, s.vision_camera_silent_ms) + "\n";
    }
    if (s.vision_cameras_far != 0) {
      out += "warning: " + describe_far_cameras(s.vision_cameras_far, s.vision_camera_far_mm, s.vision_cameras) + "\n";
    }
    if (s.vision_foreign != 0) {
      out += "warning: " +
             describe_foreign(s.vision_foreign, s.vision_other_sender, s.vision_sender, s.vision_sender_configured != 0) +
             "\n";
    }
  }
  if (s.vision_unpublished != 0) {
    appendf(out, "not published: %llu frames found no shared-memory chunk (RouDi's memory pools are used up)\n",
            static_cast<ull>(s.vision_unpublished));
  }
  if (s.vision_wrong_size != 0) {
    appendf(out,
            "refused: %llu world frames not of this build's size (%zu bytes): a vision process of another version\n",
            static_cast<ull>(s.vision_wrong_size), sizeof(shm::WorldFrame));
  }
  if (s.future_frames != 0 || s.implausible_objects != 0) {
    appendf(out, "refused: %llu frames dated after their cycle, %llu implausible objects (taken as not seen)\n",
            static_cast<ull>(s.future_frames), static_cast<ull>(s.implausible_objects));
  }
  for (std::size_t i = 0; i < s.robot_count && i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    const shm::Command* cmd = command_of(cycle, i);
    appendf(out, "  %-12s %-40s %s\n", r.name.data(), r.link.data(), r.link_ok != 0 ? "" : "LINK DOWN");
    appendf(out,
            "    behaviour %s; command %s vx %.0f vy %.0f omega %.2f; writes %llu failed %llu would block %llu "
            "keep-alives %llu starvation stops %llu; path replans %llu\n",
            r.behaviour.data(), std::string(shm::name(cmd ? cmd->kind : static_cast<shm::CommandKind>(r.kind))).c_str(),
            static_cast<double>(cmd ? cmd->vx : r.vx), static_cast<double>(cmd ? cmd->vy : r.vy),
            static_cast<double>(cmd ? cmd->omega : r.omega), static_cast<ull>(r.writes), static_cast<ull>(r.failed),
            static_cast<ull>(r.would_block), static_cast<ull>(r.keep_alives), static_cast<ull>(r.starvation_stops),
            static_cast<ull>(r.replans));
    if (r.stale_discards != 0) {
      appendf(out,
              "    link: %llu time%s the far end did not read until the tty's buffer was full: the commands "
              "waiting there were discarded\n",
              static_cast<ull>(r.stale_discards), r.stale_discards == 1 ? "" : "s");
    }
    if (r.link_answers != 0) {
      appendf(out, "    link answers %llu, errors %llu; ball contact %s\n", static_cast<ull>(r.answers),
              static_cast<ull>(r.answer_errors), contact_text(r.ball_contact));
    }
  }
  return out;
}

}  // namespace archangel::drivers
