// `archangel run` (the control-PC daemon), `archangel vision` (the SSL-Vision receiver as its own
// process, publishing world frames into shared memory) and `archangel status` (reads the daemon's
// status and cycle reports from shared memory).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/control_pc.hpp>
#include <archangel/behaviours/dump.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/service_notify.hpp>
#include <archangel/drivers/sim/svg.hpp>
#include <archangel/drivers/status.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/signals.hpp>
#include <archangel/shm/middleware.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "paths.hpp"

namespace archangel::cli {

namespace {

// The embedded default: the goal-scoring scenario run by the simulator inside the daemon, with an
// in-process RouDi (config/control-pc-sim.xml).
std::string default_config(const std::string& config_dir_arg) {
  return config_dir(config_dir_arg) + "/control-pc-sim.xml";
}

// Behaviour files and directories checked and flattened for the configuration's robots (their
// roots must be in the set), or one table file from `archangel flatten`. Prints what is wrong,
// and the set's warnings (the start-up summary's "which warnings").
int load_behaviours(const std::string& who, const config::SystemConfig& cfg, const std::vector<std::string>& paths,
                    behaviours::Table& table) {
  if (paths.size() == 1 && behaviours::is_table_file(paths[0])) {
    std::string why;
    auto t = behaviours::read_table_file(paths[0], why);
    if (!t) {
      std::cerr << who << ": " << why << "\n";
      return kExitInput;
    }
    table = std::move(*t);
    return kExitOk;
  }
  auto t = compile_behaviours(cfg, paths);
  if (!t) return kExitInput;
  table = std::move(*t);
  return kExitOk;
}

using behaviours::hex64;

// The behaviours a loaded configuration names: its <table file>, else its <behaviours path>s.
// Prints what is wrong.
int configured_behaviours(const std::string& who, const std::string& file, const config::SystemConfig& cfg,
                          behaviours::Table& table) {
  if (!cfg.table_file.empty()) {
    std::string error;
    auto t = behaviours::read_table_file(cfg.table_file, error);
    if (!t) {
      std::cerr << who << ": " << error << "\n";
      return kExitInput;
    }
    table = std::move(*t);
    return kExitOk;
  }
  if (cfg.behaviour_paths.empty()) {
    std::cerr << file << ": error: no behaviours: expected <behaviours path=\"...\"/> or <table file=\"...\"/>\n";
    return kExitInput;
  }
  return load_behaviours(who, cfg, cfg.behaviour_paths, table);
}

// Loads the configuration and its behaviours (XML, or a flattened table), or `instead` of those
// (files, directories, or a table file) when given. Prints what is wrong.
int load(const std::string& who, const std::string& file, config::SystemConfig& cfg, behaviours::Table& table,
         const std::vector<std::string>& instead = {}, config::Diagnostics* files = nullptr) {
  config::Diagnostics diags;
  auto loaded = config::load_config(file, diags, {.behaviours = instead.empty()});
  config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);  // the errors, or the warnings
  if (files != nullptr) *files = diags;
  if (!loaded) return kExitInput;
  cfg = std::move(*loaded);
  if (!instead.empty()) return load_behaviours(who, cfg, instead, table);
  return configured_behaviours(who, file, cfg, table);
}

// What the daemon refuses to start with (a robot without a link, a root or kind that is not there,
// links that do not fit), each at its element as `archangel check --config` says it; `loaded` holds
// the files the configuration was read from. True when there is nothing.
bool says_no_refusals(const config::Diagnostics& loaded, const config::SystemConfig& cfg,
                      const behaviours::Table& table) {
  const auto problems = drivers::configuration_problems(cfg, table);
  if (problems.empty()) return true;
  config::Diagnostics diags;
  for (std::uint32_t f = 1; f < loaded.file_count(); ++f) (void)diags.add_file(loaded.file_name(f));
  const config::Location top{1, 0, 0};
  for (const auto& p : problems) diags.error(p.where.value_or(top), "daemon-refuses", p.message);
  config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
  return false;
}

// Whether the configuration `file` (with what it includes) is no longer what was read at `since`
// with source hash `hash`: then says so on stderr after `who`, and `then`: "... has changed since
// <since> (source hash H, now H2)", or, when it does not load now, that and its diagnostics (a
// restart would refuse it). The daemon reads its configuration only at start.
bool say_if_configuration_changed(const std::string& who, const std::string& file, std::uint64_t hash,
                                  const char* since, const char* then) {
  config::Diagnostics diags;
  const auto now = config::load_config(file, diags, {.behaviours = false});  // only its hash, or its errors
  if (now && now->source_hash == hash) return false;
  if (now) {
    std::cerr << who << ": note: " << file << " has changed since " << since << " (source hash " << hex64(hash)
              << ", now " << hex64(now->source_hash) << "); " << then << "\n";
  } else {
    std::cerr << who << ": note: " << file << ", as read at " << since << " (source hash " << hex64(hash)
              << "), does not load now (below), so a restart would refuse it; " << then << "\n";
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
  }
  std::cerr << std::flush;
  return true;
}

// SIGHUP: the configuration's behaviours read, checked and flattened again (on this, the main
// thread) and swapped in at the next control cycle; with errors, the running ones stay.
void reload(drivers::ControlPc& pc, const std::string& file, const config::SystemConfig& cfg) {
  const char* who = "archangel run";
  // SIGHUP reloads only the behaviours (of the paths the daemon started with): an edit of the rest
  // of the configuration is said, so it does not seem applied.
  if (!cfg.files.empty()) {
    (void)say_if_configuration_changed(std::string(who) + ": SIGHUP", file, cfg.source_hash, "start-up",
                                       "SIGHUP reloads only the behaviours: restart the daemon to run the rest of it");
  }
  auto table = std::make_unique<behaviours::Table>();
  try {
    if (configured_behaviours(who, file, cfg, *table) != kExitOk) {
      std::cerr << who << ": SIGHUP: not reloaded: the behaviours have errors (above); the running ones stay\n"
                << std::flush;
      return;
    }
  } catch (const std::exception& e) {
    // Whatever goes wrong reading the new set (out of memory, say), the robots run on with the old.
    const bool memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    std::cerr << who << ": SIGHUP: not reloaded: " << (memory ? "out of memory" : e.what())
              << " while loading the behaviours; the running ones stay\n"
              << std::flush;
    return;
  }
  const std::size_t behaviours = table->behaviours.size();
  const std::string hash = hex64(table->source_hash);
  // The same set again (a reload with nothing edited, as configuration management does): swapping
  // it in would only start every robot's behaviours afresh and end the flight recording.
  if (pc.runs(*table)) {
    std::cerr << who << ": SIGHUP: behaviours unchanged (" << behaviours << " behaviours, source hash " << hash
              << ", the same table): not swapped in, every robot runs on as it was\n"
              << std::flush;
    return;
  }
  std::string why;
  const std::uint64_t ran = pc.cycles();  // read before the offer: the switch comes at a later cycle
  if (!pc.reload(std::move(table), why)) {
    std::cerr << who << ": SIGHUP: not reloaded: " << why << "; the running behaviours stay\n" << std::flush;
    return;
  }
  std::cerr << who << ": SIGHUP: behaviours reloaded (" << behaviours << " behaviours, source hash " << hash
            << "): every robot starts them afresh at the next control cycle (after cycle " << ran << ")\n"
            << std::flush;
}

// `run` and `vision`.
struct ProcessArgs {
  std::string config;
  std::string config_dir;  // run only: where the embedded default lives
  std::string record;      // run only: a recording of every control cycle
  std::uint64_t record_max_mb = 0;  // run only: the recordings' space (0: no limit)
  double seconds = 0;
};

// The running RouDi (iox-roudi) going away while a process runs: iceoryx 2.0 clients cannot
// reconnect. The processes already connected still share frames through the segments they have
// mapped, so the robots go on as long as those frames come; but nothing new can connect
// (`archangel status`, a restarted vision process), and a RouDi started again is a new one that
// knows nothing of the processes before it. Said once when it stops answering and once when one
// answers again (replaced()).
class RouDiWatch {
 public:
  RouDiWatch(bool external, const char* who) : external_(external), who_(who) {}
  // Asks RouDi at most once a second, or at once (`now_please`).
  void check(std::int64_t now, bool now_please = false) {
    if (!external_ || (now < next_ns_ && !now_please)) return;
    next_ns_ = now + 1'000'000'000;
    const bool up = shm::Middleware::roudi_running();
    if (up == up_) return;
    up_ = up;
    if (!up) {
      std::cerr << who_ << ": warning: RouDi stopped answering (/tmp/roudi): the processes already connected still "
                << "share frames, but nothing new can connect (archangel status, a restarted vision process); "
                << "restart this process once RouDi runs again\n"
                << std::flush;
    } else {
      replaced_ = true;
      std::cerr << who_ << ": warning: a RouDi answers again, but a new one that does not know this process "
                << "(iceoryx cannot reconnect): restart it\n"
                << std::flush;
    }
  }
  // A RouDi answers that is not the one this process connected to.
  [[nodiscard]] bool replaced() const noexcept { return replaced_ && up_; }
  [[nodiscard]] drivers::RouDiNow now() const noexcept {
    return !up_ ? drivers::RouDiNow::gone : replaced_ ? drivers::RouDiNow::replaced : drivers::RouDiNow::answers;
  }

 private:
  bool external_;
  const char* who_;
  bool up_ = true;  // it answered at start, or the process would not have started
  bool replaced_ = false;
  std::int64_t next_ns_ = 0;
};

// The service manager (systemd, Type=notify; docs/deployment.md): told when the process runs,
// reloads and stops, given a status line for `systemctl status`, and its watchdog (WatchdogSec=)
// petted while `progress` goes up (the daemon's control cycles; the vision process's frames or
// turns of its loop). Outside systemd every call does nothing.
class ServiceManager {
 public:
  explicit ServiceManager(const char* who)
      : who_(who), notifier_(drivers::ServiceNotifier::from_environment()), pacer_(notifier_.watchdog_ns()) {}
  void tell(const std::string& message) {
    if (notifier_.send(message) || said_error_) return;
    said_error_ = true;  // once: the process runs on without it
    std::cerr << who_ << ": warning: " << notifier_.error() << " (said once; this process runs on)\n" << std::flush;
  }
  void ready(const std::string& status) { tell("READY=1\nSTATUS=" + status); }
  void status(const std::string& status) { tell("STATUS=" + status); }
  void reloading() {
    tell("RELOADING=1\nMONOTONIC_USEC=" + std::to_string(rt::monotonic_ns() / 1000));
  }
  void stopping() { tell("STOPPING=1"); }
  // `what` names what did not go up ("the control thread has not cycled").
  void pet(std::int64_t now, std::uint64_t progress, const char* what) {
    if (!notifier_.active() || notifier_.watchdog_ns() == 0) return;
    if (pacer_.due(now, progress)) {
      tell("WATCHDOG=1");
      said_stall_ = false;
    } else if (pacer_.stalled() && !said_stall_) {
      said_stall_ = true;
      std::cerr << who_ << ": warning: " << what << " for " << rt::format_ns(notifier_.watchdog_ns() / 2)
                << ": the service's watchdog is not petted, and systemd ends this process (WatchdogSec="
                << rt::format_ns(notifier_.watchdog_ns()) << ") unless it goes on\n"
                << std::flush;
    }
  }

 private:
  const char* who_;
  drivers::ServiceNotifier notifier_;
  drivers::WatchdogPacer pacer_;
  bool said_error_ = false;
  bool said_stall_ = false;
};

// The signal that ends a process connected to shared memory, as said: by whom, and whether it is
// RouDi shutting down (it sends SIGTERM to every process connected to it), which is not a stop the
// operator asked for: the process exits 1, so a service's Restart=on-failure starts it again.
struct StopSignal {
  StopSignal(const rt::ReceivedSignal& s, bool external)
      : text(s ? rt::ShutdownSignals::describe(s) : ""), by_roudi(s && external && rt::ShutdownSignals::from_roudi(s)) {
    if (by_roudi) {
      roudi_note = ": RouDi is shutting down, which ends every process connected to it; start this one again once "
                   "RouDi runs (a service's Restart=on-failure does)";
    }
  }
  std::string text;
  bool by_roudi;
  std::string roudi_note;
};

// A camera that stops or sends again, said when it happens (`said`: the silent ones last said);
// silent: none for the configuration's <vision camera_silent_ms>.
void say_cameras(const char* who, const config::SystemConfig& cfg, std::uint32_t silent, std::uint32_t seen,
                 std::uint32_t& said) {
  if (silent == said) return;
  if (const std::uint32_t back = said & ~silent; back != 0) {
    std::cerr << who << ": vision: camera" << ((back & (back - 1)) == 0 ? " " : "s ") << drivers::camera_list(back)
              << " sending again\n";
  }
  if (const std::uint32_t stopped = silent & ~said; stopped != 0) {
    std::cerr << who << ": warning: vision: " << drivers::describe_silent_cameras(stopped, seen & ~(said & silent),
                                                                             cfg.vision.camera_silent_us / 1000)
              << "\n";
  }
  std::cerr << std::flush;
  said = silent;
}

// Each object the vision has seen in two places at once, said once, when it first is (`said`: those said).
void say_doubled(const char* who, std::uint64_t seen, const float* apart_mm, std::uint64_t& said) {
  for (const auto& line : drivers::doubled_news(seen, apart_mm, said)) {
    std::cerr << who << ": warning: vision: " << line << "\n" << std::flush;
  }
}

// Each camera more than drivers::kFarCameraOffsetMm off the cameras' mean, said once, when the
// filter has learnt it (`said`: the cameras said); of only two `cameras`, the pair, once.
void say_offsets(const char* who, const drivers::CameraOffsets& offsets, std::uint32_t cameras, std::uint32_t& said) {
  for (const auto& line : drivers::camera_offset_news(offsets, said, cameras)) {
    std::cerr << who << ": warning: vision: " << line << "\n" << std::flush;
  }
}

// The vision field's geometry and what it means for the behaviour frame, when it first comes and
// when it changes (`said`: its updates last said).
void say_geometry(const char* who, const drivers::SslGeometry& g, const drivers::VisionTransform& t,
                  std::uint32_t& said) {
  if (const auto news = drivers::geometry_news(g, t, said)) {
    std::cerr << who << (news->warning ? ": warning: vision: " : ": vision: ") << news->line << "\n" << std::flush;
  }
}

int run_daemon(const ProcessArgs& a) {
  const std::string file = a.config.empty() ? default_config(a.config_dir) : a.config;
  config::SystemConfig cfg;
  behaviours::Table table;
  config::Diagnostics files;
  if (const int rc = load("archangel run", file, cfg, table, {}, &files); rc != kExitOk) return rc;
  if (!says_no_refusals(files, cfg, table)) return kExitInput;

  rt::ShutdownSignals::block();  // before any thread exists, so every thread inherits the mask
  const rt::RealtimeReport rt_report = rt::prepare_process({});
  for (const auto& w : rt_report.warnings) std::cerr << "archangel run: warning: " << w << "\n";
  drivers::ControlPcOptions options;
  options.fifo_allowed = rt_report.fifo_allowed;
  options.config_name = file;
  options.sim_seconds = a.seconds;
  options.record_path = a.record.empty() ? a.record : drivers::recording_path(a.record, std::time(nullptr), ::getpid());
  options.record_max_bytes = a.record_max_mb * 1'000'000;
  if (options.record_path != a.record) options.record_directory = a.record;  // a directory: a file in it
  std::unique_ptr<drivers::ControlPc> pc;
  std::vector<std::string> warnings;
  try {
    pc = std::make_unique<drivers::ControlPc>(cfg, table, options);
    warnings = pc->start();
  } catch (const drivers::RecordingError& e) {
    std::cerr << "archangel run: --record: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "archangel run: " << file << ": " << e.what() << "\n";
    return kExitInput;
  }
  std::cerr << "archangel run: started (pid " << ::getpid() << "), " << version_line() << "\n" << pc->summary();
  for (const auto& w : warnings) std::cerr << "archangel run: warning: " << w << "\n";
  std::cerr << std::flush;
  ServiceManager service("archangel run");
  const std::string driving = "running: " + std::to_string(cfg.robots.size()) + " robot" +
                              (cfg.robots.size() == 1 ? "" : "s") + ", configuration " + file;
  service.ready(driving);

  const std::int64_t end = a.seconds > 0 ? rt::monotonic_ns() + static_cast<std::int64_t>(a.seconds * 1e9) : 0;
  RouDiWatch roudi(cfg.shm.roudi == config::RouDiMode::external, "archangel run");
  rt::ReceivedSignal signal;
  bool on_new_roudi = false;
  bool said_recording = false;
  std::size_t said_deletions = 0;
  const auto say_recorder = [&] {
    const auto* rec = pc->recording();
    if (rec == nullptr) return;
    for (; said_deletions < rec->deletions().size(); ++said_deletions) {
      std::cerr << "archangel run: flight recorder: " << rec->deletions()[said_deletions] << "\n" << std::flush;
    }
    if (!rec->error().empty() && !said_recording) {
      said_recording = true;
      std::cerr << "archangel run: warning: " << rec->error() << ": recording stopped, the robots run on\n"
                << std::flush;
    }
  };
  say_recorder();  // what the limit deleted at start-up
  // Datagrams from a second vision system: said once for each other sender, when it first comes.
  drivers::ForeignSenders said_senders;
  std::uint32_t said_silent = 0;  // the silent cameras last said
  std::uint64_t said_doubled = 0;  // objects said to be seen in two places at once
  std::uint32_t said_offsets = 0;  // cameras said to be far off the cameras' mean
  std::uint32_t said_geometry = 0;  // the geometry's updates last said
  const drivers::VisionTransform transform = drivers::vision_receiver_config(cfg).transform;
  const auto say_vision = [&] {  // as the vision thread sees it now, not the status's second-old snapshot
    const auto v = pc->vision_now();
    say_geometry("archangel run", v.geometry, transform, said_geometry);
    say_cameras("archangel run", cfg, v.cameras_silent & v.cameras, v.cameras, said_silent);
    say_doubled("archangel run", v.doubled_seen, v.doubled_apart_mm.data(), said_doubled);
    say_offsets("archangel run", v.camera_offsets, v.cameras, said_offsets);
    if (v.foreign == 0 || !said_senders.first_time(v.other_sender)) return;
    std::cerr << "archangel run: warning: vision: " << pc->vision_warning() << "\n" << std::flush;
  };
  while (!signal) {
    if (!pc->service()) break;                       // a simulated scenario has run its time
    say_recorder();
    say_vision();
    for (const std::string& news : pc->link_news()) std::cerr << "archangel run: " << news << "\n" << std::flush;
    const std::int64_t now = rt::monotonic_ns();
    const auto roudi_now = [&] {  // looked at when the why is said, not up to a second before
      roudi.check(now, true);
      return roudi.now();
    };
    if (const std::string news = pc->standstill_news(roudi_now); !news.empty()) {
      std::cerr << "archangel run: " << news << "\n" << std::flush;  // robots standing for want of vision, and why
      service.status(pc->robots_standing() ? news : driving);
    }
    service.pet(now, pc->cycles(), "the control thread has not cycled");
    if (end != 0 && now >= end) break;
    roudi.check(now);
    // A new RouDi, and the robots stand for want of vision: whatever publishes frames now can only
    // reach the new RouDi, which this process cannot join. Stopping costs nothing (every robot
    // stands already); exit 1 so that the service's Restart=on-failure starts it on the new one.
    if (roudi.replaced() && pc->robots_standing()) {
      on_new_roudi = true;
      break;
    }
    signal = rt::ShutdownSignals::receive(5'000'000);  // the main thread's pace: 5 ms
    if (signal.number == SIGHUP) {
      service.reloading();
      reload(*pc, file, cfg);
      service.ready(pc->robots_standing() ? "every robot stands for want of vision" : driving);
      signal = {};
    }
  }
  // Who sent it, asked while the sender still runs (RouDi waits for its processes to go).
  const StopSignal stopped(signal, cfg.shm.roudi == config::RouDiMode::external);
  service.stopping();
  pc->stop();
  if (signal) std::cerr << "archangel run: " << stopped.text << ": stopped every robot" << stopped.roudi_note << "\n";
  if (on_new_roudi) {
    std::cerr << "archangel run: a new RouDi runs and every robot stands for want of vision: stopped every robot, "
                 "exit 1 to be started again on the new RouDi (a service's Restart=on-failure does it; iceoryx "
                 "cannot reconnect)\n";
  }
  std::cerr << pc->statistics();
  return stopped.by_roudi || on_new_roudi ? kExitInput : kExitOk;
}

// The vision receiver as its own process: UDP -> decoder -> perceptual filter -> shared memory.
int run_vision(const ProcessArgs& a) {
  config::SystemConfig cfg;
  {
    config::Diagnostics diags;
    auto loaded = config::load_config(a.config, diags, {.behaviours = false});
    // The file is the daemon's configuration too (the vision service and the daemon's run one
    // file): a daemon that makes world frames itself refuses to start beside this process.
    if (loaded && loaded->vision.source != config::VisionSource::shm) {
      const bool said = loaded->vision.loc.line != 0;
      diags.warning(said ? loaded->vision.loc : config::Location{1, 0, 0}, "vision-source",
                    std::string(loaded->vision.source == config::VisionSource::sim
                                    ? "a daemon of this configuration (<vision source=\"sim\">) runs its own simulator"
                                    : "a daemon of this configuration (<vision source=\"udp\">, the default) "
                                      "receives vision itself") +
                        ", and refuses to start while this process publishes world frames (and this process "
                        "beside it): the daemon that runs on this process's frames has <vision source=\"shm\">");
    }
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    if (!loaded) return kExitInput;
    cfg = std::move(*loaded);
  }
  rt::ShutdownSignals::block();
  std::unique_ptr<shm::Middleware> middleware;
  std::unique_ptr<drivers::VisionReceiver> receiver;
  std::unique_ptr<shm::Publisher<shm::WorldFrame>> publisher;
  std::unique_ptr<shm::Publisher<drivers::VisionProcessStatus>> status_pub;  // what it hears, for the daemon
  try {
    // Beside a running RouDi (the daemon's own, or iox-roudi) it connects; alone it starts one
    // only when the configuration asks for an in-process RouDi.
    shm::MiddlewareConfig mc;
    mc.roudi = cfg.shm.roudi == config::RouDiMode::in_process && !shm::Middleware::roudi_running()
                   ? shm::RouDi::in_process
                   : shm::RouDi::external;
    mc.app_name = cfg.shm.app_name + "_vision";
    middleware = std::make_unique<shm::Middleware>(mc);
    if (std::string conflict = drivers::shared_memory_conflict(*middleware, false, true); !conflict.empty()) {
      throw std::runtime_error(conflict);
    }
    receiver = std::make_unique<drivers::VisionReceiver>(drivers::vision_receiver_config(cfg));
    publisher = std::make_unique<shm::Publisher<shm::WorldFrame>>(shm::kWorldFrameTopic);
    status_pub = std::make_unique<shm::Publisher<drivers::VisionProcessStatus>>(drivers::kVisionStatusTopic);
  } catch (const std::exception& e) {
    std::cerr << "archangel vision: " << a.config << ": " << e.what() << "\n";
    return kExitInput;
  }
  std::cerr << "archangel vision: receiving on " << receiver->describe() << ", publishing world frames to shared memory\n";
  ServiceManager service("archangel vision");
  service.ready("receiving on " + receiver->describe());
  std::uint64_t turns = 0;  // of its loop, for the watchdog: it turns at least every 20 ms
  const std::int64_t start = rt::monotonic_ns();
  const std::int64_t end = a.seconds > 0 ? start + static_cast<std::int64_t>(a.seconds * 1e9) : 0;
  std::int64_t next_line = start + 10'000'000'000LL;
  rt::ReceivedSignal signal;
  // Frames published, and not (no shared-memory chunk: RouDi's pools used up): the publisher counts.
  const auto published = [&] { return publisher->bytes().published(); };
  const auto unpublished = [&] { return publisher->bytes().failed(); };
  drivers::VisionProcessStatus status;
  std::int64_t next_status = start;  // every VisionProcessStatus::kPeriodNs, from the start
  const auto publish_status = [&](std::int64_t now, bool running) {
    drivers::fill_vision_status(status, *receiver, cfg.vision, now, published(), unpublished());
    status.running = running ? 1 : 0;
    (void)status_pub->publish(status);
  };
  RouDiWatch roudi(middleware->roudi() == shm::RouDi::external, "archangel vision");
  drivers::ForeignSenders said_senders;
  std::uint32_t said_silent = 0;  // the silent cameras last said
  const auto sender_line = [&] {
    const auto& s = receiver->stats();
    return "sender " + drivers::describe_sender(s.sender, s.sender_configured);
  };
  // Nothing heard in the first <control standstill_warning_ms> (2 s): what the daemon on these
  // frames would warn about then, said here with what to check.
  bool said_nothing = false;
  std::uint64_t said_doubled = 0;  // objects said to be seen in two places at once
  std::uint32_t said_offsets = 0;  // cameras said to be far off the cameras' mean
  std::uint32_t said_geometry = 0;  // the geometry's updates last said
  const drivers::VisionTransform transform = drivers::vision_receiver_config(cfg).transform;
  const std::int64_t nothing_heard_ns = static_cast<std::int64_t>(cfg.control.standstill_warning_us) * 1000;
  while (!signal && (end == 0 || rt::monotonic_ns() < end)) {
    if (receiver->poll(20)) (void)publisher->publish(receiver->frame(rt::monotonic_ns()));
    if (const auto& s = receiver->stats(); !said_nothing && rt::monotonic_ns() - start >= nothing_heard_ns) {
      said_nothing = true;
      if (s.ssl.packets + s.oversized + s.foreign == 0) {
        std::cerr << "archangel vision: warning: nothing has come on " << receiver->describe()
                  << " in the " << drivers::seconds_text(cfg.control.standstill_warning_us / 1000)
                  << " since the start: " << drivers::describe_nothing_heard(cfg.vision) << "\n"
                  << std::flush;
      }
    }
    say_cameras("archangel vision", cfg, drivers::silent_cameras(receiver->stats(), rt::monotonic_ns()),
                receiver->stats().cameras, said_silent);
    say_doubled("archangel vision", receiver->stats().doubled.seen, receiver->stats().doubled.apart_mm.data(),
                said_doubled);
    say_offsets("archangel vision", receiver->camera_offsets(), receiver->stats().cameras, said_offsets);
    say_geometry("archangel vision", receiver->geometry(), transform, said_geometry);
    if (const auto& s = receiver->stats(); s.foreign != 0 && said_senders.first_time(s.other_sender)) {
      std::cerr << "archangel vision: warning: "
                << drivers::describe_foreign(s.foreign, s.other_sender, s.sender, s.sender_configured) << "\n"
                << std::flush;
    }
    signal = rt::ShutdownSignals::receive(0);
    roudi.check(rt::monotonic_ns());
    service.pet(rt::monotonic_ns(), ++turns, "the vision loop has not turned");
    if (const std::int64_t now = rt::monotonic_ns(); now >= next_status) {
      next_status = now + drivers::VisionProcessStatus::kPeriodNs;
      publish_status(now, true);
    }
    if (rt::monotonic_ns() >= next_line) {
      next_line += 10'000'000'000LL;
      const auto& s = receiver->stats();
      std::cerr << "archangel vision: " << s.ssl.packets << " packets, " << published() << " frames, "
                << s.ssl.malformed << " malformed, " << s.oversized << " oversized, " << unpublished()
                << " not published, " << s.foreign << " from another sender; " << sender_line() << "\n";
    }
  }
  const StopSignal stopped(signal, middleware->roudi() == shm::RouDi::external);
  service.stopping();
  publish_status(rt::monotonic_ns(), false);  // the daemon knows at once that it is gone
  if (signal) std::cerr << "archangel vision: " << stopped.text << ": stopped" << stopped.roudi_note << "\n";
  const auto& s = receiver->stats();
  std::cerr << "archangel vision: " << s.ssl.packets << " packets, " << published() << " frames published, "
            << s.ssl.malformed << " malformed, " << s.oversized << " oversized dropped, " << unpublished()
            << " not published (no shared-memory chunk), " << s.foreign << " from another sender dropped; "
            << sender_line() << "\n";
  if (const std::string offsets = drivers::describe_camera_offsets(receiver->camera_offsets()); !offsets.empty()) {
    std::cerr << "archangel vision: cameras' offsets " << offsets << "\n";
  }
  return stopped.by_roudi ? kExitInput : kExitOk;
}

// What the daemon on this machine runs (kDaemonTopic), as it published it at start-up: kept once
// taken and checked; a daemon of another version is said once on stderr and not shown.
class DaemonWatch {
 public:
  explicit DaemonWatch(const char* command) : command_(command), sub_(drivers::kDaemonTopic) {}
  // Takes what arrived since the last call.
  void poll() {
    const auto n = sub_.bytes().take_latest(taken_.get(), sizeof *taken_);
    if (n == 0) return;
    if (std::string wrong = drivers::check_daemon_info(*taken_, n); !wrong.empty()) {
      if (wrong != problem_) std::cerr << command_ << ": note: " << wrong << "\n";
      problem_ = std::move(wrong);
      have_ = false;
      return;
    }
    *info_ = *taken_;
    have_ = true;
  }
  // Polls until the information came, or none did within `ns`.
  void wait(std::int64_t ns) {
    const std::int64_t end = rt::monotonic_ns() + ns;
    for (poll(); !have_ && problem_.empty() && rt::monotonic_ns() < end; poll()) {
      rt::sleep_until(rt::monotonic_ns() + 10'000'000);
    }
  }
  [[nodiscard]] const drivers::DaemonInfo* info() const noexcept { return have_ ? info_.get() : nullptr; }

 private:
  const char* command_;
  shm::Subscriber<drivers::DaemonInfo> sub_;
  std::unique_ptr<drivers::DaemonInfo> taken_ = std::make_unique<drivers::DaemonInfo>();
  std::unique_ptr<drivers::DaemonInfo> info_ = std::make_unique<drivers::DaemonInfo>();
  std::string problem_;
  bool have_ = false;
};

// Whether a RouDi runs that this user may talk to; else says why not after `who`: none runs, so
// `then`; or it refuses this user.
bool roudi_answers(const char* who, const char* then) {
  switch (shm::Middleware::probe_roudi()) {
    case shm::Middleware::Probe::answers: return true;
    case shm::Middleware::Probe::none:
      std::cerr << who << ": no RouDi runs on this machine, so " << then << "\n";
      break;
    case shm::Middleware::Probe::not_permitted:
      std::cerr << who << ": " << shm::Middleware::not_permitted_advice() << "\n";
      break;
  }
  return false;
}

// The daemon reads its configuration only at start: one edited since is said (on stderr), for a restart.
void say_if_daemon_configuration_changed(const drivers::StatusReport& s, const drivers::DaemonInfo* d) {
  if (d == nullptr || d->pid != s.pid || d->configuration[0] == '\0' || s.running == 0) return;
  (void)say_if_configuration_changed("archangel status", d->configuration.data(), d->configuration_hash,
                                     "the daemon's start", "restart the daemon to run it");
}

// A daemon killed or crashed a moment ago: RouDi still has its last status (until it misses the
// daemon's keep-alives), which says running. Said on stderr; true when it is so.
bool say_if_gone(const drivers::StatusReport& s, const drivers::DaemonInfo* d) {
  if (d == nullptr || d->pid != s.pid || s.running == 0 || !drivers::daemon_gone(*d)) return false;
  std::cerr << "archangel status: the daemon (pid " << s.pid << ") is gone (killed or crashed): what is shown is its "
            << "last status, which RouDi keeps until it notices (a second or two); its robots get no more commands "
            << "(a receiver that keeps the last one drives on): start it again\n";
  return true;
}

struct StatusArgs {
  bool json = false;
  double timeout = 3;
  bool watch = false;
};

// Prints a status (after `before`) with the newest cycle report; false when the status is refused
// (said on stderr). A cycle report that is not whole is left out: the status's own last commands
// are shown.
bool show_status(const StatusArgs& a, drivers::StatusReport& s, std::uint32_t status_bytes,
                 const rt::CycleReport& c, std::uint32_t cycle_bytes, const drivers::DaemonInfo* daemon,
                 const char* before) {
  if (const std::string wrong = drivers::check_status(s, status_bytes); !wrong.empty()) {
    std::cerr << "archangel status: " << wrong << "\n";
    return false;
  }
  const rt::CycleReport* cycle = cycle_bytes != 0 && drivers::check_cycle_report(c, cycle_bytes) ? &c : nullptr;
  std::cout << before << (a.json ? drivers::status_json(s, cycle, daemon) : drivers::status_text(s, cycle, daemon))
            << std::flush;
  return true;
}

// What a vision process running alone (its service started first, or the daemon stopped) hears,
// "; the vision process (pid N) on UDP ...: ...", or empty when none runs.
std::string lone_vision_process(shm::Subscriber<drivers::VisionProcessStatus>& vision_sub) {
  drivers::VisionProcessStatus v;
  const auto n = vision_sub.bytes().take_latest(&v, sizeof v);
  const bool live = n != 0 && drivers::check_vision_status(v, n).empty() && v.running != 0 &&
                    rt::monotonic_ns() - v.time_ns < drivers::VisionProcessStatus::kLiveNs;
  return live ? "; " + drivers::describe_vision_process(v) : std::string();
}

// --watch: every new status as the daemon publishes it (once a second), until it stops, goes
// quiet for the timeout (exit 1) or a signal ends the watch. On a terminal the text is redrawn in
// place; otherwise (and with --json, one document per line) each status follows the last.
int watch_status(const StatusArgs& a, shm::Subscriber<drivers::StatusReport>& status_sub,
                 shm::Subscriber<rt::CycleReport>& cycle_sub,
                 shm::Subscriber<drivers::VisionProcessStatus>& vision_sub, DaemonWatch& daemon) {
  const bool terminal = !a.json && isatty(STDOUT_FILENO) != 0;
  auto s = std::make_unique<drivers::StatusReport>();
  auto c = std::make_unique<rt::CycleReport>();
  std::uint32_t cycle_bytes = 0;
  std::uint64_t last = 0;
  bool shown = false;
  const auto quiet_ns = static_cast<std::int64_t>(a.timeout * 1e9);
  std::int64_t deadline = rt::monotonic_ns() + quiet_ns;
  for (;;) {
    if (const auto signal = rt::ShutdownSignals::receive(10'000'000)) {
      // RouDi shutting down ends every process connected to it: the daemon too, so the watch ends.
      if (!rt::ShutdownSignals::from_roudi(signal)) return kExitOk;
      std::cerr << "archangel status: " << rt::ShutdownSignals::describe(signal)
                << ": RouDi is shutting down, which ends every process connected to it (the daemon too)\n";
      return kExitInput;
    }
    if (const auto n = cycle_sub.bytes().take_latest(c.get(), sizeof *c); n != 0) cycle_bytes = n;
    daemon.poll();
    const auto n = status_sub.bytes().take_latest(s.get(), sizeof *s);
    const std::int64_t now = rt::monotonic_ns();
    if (n == 0 || (shown && s->sequence == last)) {
      const auto* d = daemon.info();
      if (shown && d != nullptr && d->pid == s->pid && drivers::daemon_gone(*d)) {
        std::cerr << "archangel status: the daemon (pid " << s->pid << ") is gone (killed or crashed) without its last "
                  << "status; its robots get no more commands (a receiver that keeps the last one drives on): "
                  << "start it again\n";
        return kExitInput;
      }
      if (now < deadline) continue;
      std::cerr << "archangel status: no " << (shown ? "new " : "") << "status from a daemon within " << a.timeout
                << " s" << (shown ? ": it is gone" : lone_vision_process(vision_sub)) << "\n";
      return kExitInput;
    }
    const char* before = terminal ? "\033[H\033[2J" : shown && !a.json ? "\n" : "";
    if (!show_status(a, *s, n, *c, cycle_bytes, daemon.info(), before)) return kExitInput;
    if (say_if_gone(*s, daemon.info())) return kExitInput;
    if (!shown) say_if_daemon_configuration_changed(*s, daemon.info());
    shown = true;
    last = s->sequence;
    deadline = now + quiet_ns;
    if (s->running == 0) {
      std::cerr << "archangel status: the daemon (pid " << s->pid << ") stopped\n";
      return kExitOk;
    }
  }
}

int run_status(const StatusArgs& a) {
  if (!roudi_answers("archangel status", "no daemon does either (start one with `archangel run`)")) return kExitInput;
  // --watch ends on a signal: blocked before iceoryx's threads exist, so every thread inherits the
  // mask and none is killed by one the watch waits for (a single status keeps the default action).
  if (a.watch) rt::ShutdownSignals::block();
  std::unique_ptr<shm::Middleware> middleware;
  std::unique_ptr<shm::Subscriber<drivers::StatusReport>> status_sub;
  std::unique_ptr<shm::Subscriber<rt::CycleReport>> cycle_sub;
  std::unique_ptr<shm::Subscriber<drivers::VisionProcessStatus>> vision_sub;  // said when no daemon runs
  std::unique_ptr<DaemonWatch> daemon;
  try {
    shm::MiddlewareConfig mc;
    mc.roudi = shm::RouDi::external;
    mc.app_name = "archangel_status_" + std::to_string(::getpid());
    middleware = std::make_unique<shm::Middleware>(mc);
    status_sub = std::make_unique<shm::Subscriber<drivers::StatusReport>>(drivers::kStatusTopic);
    cycle_sub = std::make_unique<shm::Subscriber<rt::CycleReport>>(shm::kCycleReportTopic);
    vision_sub = std::make_unique<shm::Subscriber<drivers::VisionProcessStatus>>(drivers::kVisionStatusTopic);
    daemon = std::make_unique<DaemonWatch>("archangel status");
  } catch (const std::exception& e) {
    std::cerr << "archangel status: " << e.what() << "\n";
    return kExitInput;
  }
  if (a.watch) return watch_status(a, *status_sub, *cycle_sub, *vision_sub, *daemon);
  auto s = std::make_unique<drivers::StatusReport>();
  auto c = std::make_unique<rt::CycleReport>();
  std::uint32_t status_bytes = 0;  // of the newest of each
  std::uint32_t cycle_bytes = 0;
  const std::int64_t end = rt::monotonic_ns() + static_cast<std::int64_t>(a.timeout * 1e9);
  while (rt::monotonic_ns() < end && (status_bytes == 0 || cycle_bytes == 0)) {
    if (const auto n = status_sub->bytes().take_latest(s.get(), sizeof *s); n != 0) status_bytes = n;
    if (const auto n = cycle_sub->bytes().take_latest(c.get(), sizeof *c); n != 0) cycle_bytes = n;
    daemon->poll();
    rt::sleep_until(rt::monotonic_ns() + 10'000'000);
  }
  if (status_bytes == 0) {
    std::cerr << "archangel status: no daemon published a status within " << a.timeout << " s"
              << lone_vision_process(*vision_sub) << "\n";
    return kExitInput;
  }
  // Published once at the daemon's start, it comes with the status (a daemon without it: not shown).
  if (daemon->info() == nullptr) daemon->wait(500'000'000);
  if (!show_status(a, *s, status_bytes, *c, cycle_bytes, daemon->info(), "")) return kExitInput;
  if (say_if_gone(*s, daemon->info())) return kExitInput;
  say_if_daemon_configuration_changed(*s, daemon->info());
  return kExitOk;
}

struct RecordArgs {
  std::string out;
  std::string config;  // the configuration the frames are for: named in the recording, for replay
  double seconds = 0;
  std::uint64_t frames = 0;
  std::uint64_t max_mb = 0;  // the recordings' space (0: no limit)
};

// The configuration a recording of world frames names: --config's (a note when the daemon runs
// another), else the daemon's; said on stderr either way.
void name_daemon_configuration(const RecordArgs& a, const config::SystemConfig& cfg, const drivers::DaemonInfo* d,
                               drivers::RecordingOrigin& origin) {
  const std::string pid = d != nullptr ? " (pid " + std::to_string(d->pid) + ")" : "";
  if (!a.config.empty()) {
    if (d != nullptr && d->configuration_hash != cfg.source_hash) {
      std::cerr << "archangel record: note: the daemon" << pid << " runs "
                << (d->configuration[0] != '\0' ? std::string(d->configuration.data()) : "another configuration")
                << " (source hash " << hex64(d->configuration_hash) << "), not " << a.config << " ("
                << hex64(cfg.source_hash) << "); the recording names " << origin.configuration << "\n";
    }
    return;
  }
  if (d == nullptr) {
    std::cerr << "archangel record: note: no daemon says what it runs (the frames may come from `archangel vision` "
                 "alone), so the recording names no configuration (--config names one)\n";
  } else if (d->configuration[0] != '\0') {
    origin.configuration = d->configuration.data();
    origin.configuration_hash = d->configuration_hash;
    std::cerr << "archangel record: the frames are for the configuration of the daemon" << pid << ", "
              << origin.configuration << ", which the recording names (replay runs it)\n";
  } else if (d->configuration_hash != 0) {
    std::cerr << "archangel record: note: the daemon" << pid << "'s configuration has a path too long to publish, "
              << "so the recording names none (--config names it)\n";
  } else {
    std::cerr << "archangel record: note: the daemon" << pid << " runs a configuration from no file, so the "
              << "recording names none (--config names one)\n";
  }
}

// Writes the world frames published in shared memory (by `archangel run`, `archangel vision`)
// into a recording until SIGINT/SIGTERM, --seconds or --frames.
int run_record(const RecordArgs& a) {
  if (!roudi_answers("archangel record",
                     "nothing publishes world frames (start `archangel run` or `archangel vision` first)")) {
    return kExitInput;
  }
  // Where the frames come from: no behaviours decided them, so the origin says what recorded
  // them, when and where, and the configuration they are for, which replay then runs: --config,
  // else the one the daemon runs (it publishes it at start-up); none when no daemon says.
  config::SystemConfig cfg;  // none: files empty, so the origin names no configuration
  if (!a.config.empty()) {
    config::Diagnostics diags;
    auto loaded = config::load_config(a.config, diags, {.behaviours = false});
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    if (!loaded) return kExitInput;
    cfg = std::move(*loaded);
  }
  rt::ShutdownSignals::block();
  std::unique_ptr<shm::Middleware> middleware;
  std::unique_ptr<DaemonWatch> daemon;
  std::unique_ptr<shm::Subscriber<shm::WorldFrame>> sub;
  std::unique_ptr<drivers::RecordingWriter> writer;
  // A directory gets a new file named for the run, as `run --record` does.
  const std::string path = drivers::recording_path(a.out, std::time(nullptr), ::getpid());
  try {
    middleware = std::make_unique<shm::Middleware>(
        shm::MiddlewareConfig{shm::RouDi::external, "archangel_record_" + std::to_string(::getpid())});
    daemon = std::make_unique<DaemonWatch>("archangel record");
    daemon->wait(1'000'000'000);  // it comes at once when a daemon runs (20 ms here)
    drivers::RecordingOrigin origin = drivers::RecordingOrigin::of(cfg, "archangel record");
    origin.stamp_wall_clock();
    name_daemon_configuration(a, cfg, daemon->info(), origin);
    sub = std::make_unique<shm::Subscriber<shm::WorldFrame>>(shm::kWorldFrameTopic);
    writer = std::make_unique<drivers::RecordingWriter>(path, origin);
  } catch (const std::exception& e) {
    std::cerr << "archangel record: " << e.what() << "\n";
    return kExitInput;
  }
  // --max-mb: this recording and, given a directory, the earlier ones in it (the oldest deleted
  // first, each said); at the limit this one ends, whole, as --frames ends it.
  std::size_t said = 0;
  const auto say_deletions = [&] {
    for (; said < writer->deletions().size(); ++said) std::cerr << "archangel record: " << writer->deletions()[said] << "\n";
  };
  if (a.max_mb != 0) {
    writer->limit_space(a.max_mb * 1'000'000,
                        path != a.out ? drivers::recordings_in(a.out, path) : std::vector<drivers::RecordingFile>{},
                        "--max-mb");
    say_deletions();
    if (writer->full()) {  // old recordings it cannot delete take the space already: nothing is recorded
      std::cerr << "archangel record: " << writer->error() << "\n";
      writer->discard_if_empty();
      return kExitInput;
    }
  }
  const std::int64_t start = rt::monotonic_ns();
  const std::int64_t end = a.seconds > 0 ? start + static_cast<std::int64_t>(a.seconds * 1e9) : 0;
  auto frame = std::make_unique<shm::WorldFrame>();
  rt::ReceivedSignal signal;
  while (!signal && !writer->full() && (end == 0 || rt::monotonic_ns() < end) &&
         (a.frames == 0 || writer->frames() < a.frames)) {
    while (sub->take_latest_whole(*frame)) {
      const bool written = writer->write(*frame);
      say_deletions();
      if (written) continue;
      std::cerr << "archangel record: " << writer->error() << "\n";
      if (!writer->full()) return kExitInput;
      break;
    }
    if (!writer->full()) signal = rt::ShutdownSignals::receive(2'000'000);
  }
  const StopSignal stopped(signal, true);  // record connects to a running RouDi only
  if (stopped.by_roudi) std::cerr << "archangel record: " << stopped.text << ": stopped" << stopped.roudi_note << "\n";
  if (!writer->close() && !writer->full()) {
    std::cerr << "archangel record: " << writer->error() << "\n";
    return kExitInput;
  }
  std::cerr << "archangel record: " << writer->kept() << "\n";
  if (sub->bytes().wrong_size() != 0) {
    std::cerr << "archangel record: " << sub->bytes().wrong_size() << " frames not recorded: not of this build's size ("
              << sizeof(shm::WorldFrame) << " bytes; a publisher of another version)\n";
  }
  return stopped.by_roudi ? kExitInput : kExitOk;  // whole, but shorter than asked
}

struct ReplayArgs {
  std::string recording;
  std::string config;
  std::string config_dir;
  std::vector<std::string> behaviours;  // instead of the configuration's
  std::vector<std::string> against;     // another behaviour set (files, directories, or a table file)
  bool json = false;
  bool info = false;                    // say what the recording holds, without replaying it
  std::string svg;                      // draw the recorded run into this file
};

nlohmann::json view_json(const drivers::DecisionView& v) {
  nlohmann::json j;
  j["path"] = v.path;
  j["intent"] = v.intent;
  const shm::Command& c = v.command;
  j["command"] = {{"kind", shm::name(c.kind)}, {"vx", c.vx}, {"vy", c.vy}, {"omega", c.omega},
                  {"kick", shm::name(c.kick)}, {"kick_speed", c.kick_speed}, {"duration_us", c.duration_us}};
  j["candidates"] = nlohmann::json::array();
  for (const auto& k : v.candidates) {
    j["candidates"].push_back({{"behaviour", k.behaviour}, {"depth", k.depth}, {"applicability", k.applicability},
                               {"activation", k.activation}});
  }
  return j;
}

void print_view(const char* side, const drivers::DecisionView& v) {
  std::string path;
  for (const auto& p : v.path) path += (path.empty() ? "" : " > ") + p;
  const shm::Command& c = v.command;
  const std::string kind(shm::name(c.kind));
  std::printf("  %s: %s\n     %s; command %s vx %.1f vy %.1f omega %.3f%s\n", side,
              path.empty() ? "(nothing runs)" : path.c_str(), v.intent.c_str(), kind.c_str(), static_cast<double>(c.vx),
              static_cast<double>(c.vy), static_cast<double>(c.omega),
              c.kick != shm::KickCommand::none || c.duration_us > 0 ? ", kick" : "");
  for (const auto& k : v.candidates) {
    std::printf("     %*s%-28s applicability %.3f activation %.3f\n", static_cast<int>(2 * k.depth), "",
                k.behaviour.c_str(), static_cast<double>(k.applicability), static_cast<double>(k.activation));
  }
}

// A pass after the summary's reads the same records (the same file and bytes, rewound), up to
// where it stops (a difference may end it early): false (said) when it met damage the summary did
// not, the file having been cut since.
bool changed_while_read(const drivers::RecordingReader& reader, const drivers::RecordingSummary& rec) {
  if (reader.error().empty() || reader.error() == rec.error) return true;
  std::cerr << "archangel replay: error: " << reader.error() << " (the recording was changed while being replayed)\n";
  return false;
}

// The recording replayed with the configuration's behaviours and with --against: the first cycle
// where a robot's decision differs, and why. Exit 0 when none does, 1 when one does (as diff).
int run_replay_against(const ReplayArgs& a, const config::SystemConfig& cfg, const behaviours::Table& table,
                       const drivers::RecordingSummary& rec, drivers::RecordingReader& reader) {
  behaviours::Table other;
  if (const int rc = load_behaviours("archangel replay", cfg, a.against, other); rc != kExitOk) return rc;
  drivers::ReplayDifference d;
  reader.rewind();
  try {
    d = drivers::first_difference(cfg, table, other, reader);
  } catch (const std::exception& e) {
    std::cerr << "archangel replay: --against: " << e.what() << "\n";
    return kExitInput;
  }
  if (!changed_while_read(reader, rec)) return kExitInput;
  // A recording of control cycles names its cycles; a recording of frames has only their order.
  const bool cycles = rec.of_cycles();
  const std::uint64_t cycle = cycles ? d.recorded_cycle : d.cycle;
  if (a.json) {
    nlohmann::json j;
    j["recording"] = a.recording;
    j["complete"] = rec.error.empty();
    j["frames"] = d.frames;
    j["differs"] = d.differs;
    if (d.differs) {
      j["first_difference"] = {{"index", d.cycle},
                               {"cycle", cycle},
                               {"capture_time_ns", d.capture_time_ns},
                               {"robot", d.robot},
                               {"configured", view_json(d.a)},
                               {"against", view_json(d.b)}};
    }
    std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (!d.differs) {
    std::printf("%s: the two behaviour sets decide the same in all %llu cycles\n", a.recording.c_str(),
                static_cast<unsigned long long>(d.frames));
  } else {
    std::printf("%s: first difference at %s %llu (%s %.3f s), robot %s\n", a.recording.c_str(),
                cycles ? "cycle" : "frame", static_cast<unsigned long long>(cycle),
                cycles ? "cycle time" : "captured at",
                static_cast<double>(d.capture_time_ns) * 1e-9, d.robot.c_str());
    print_view("configured", d.a);
    print_view("against   ", d.b);
  }
  if (!rec.error.empty()) return kExitInput;
  return d.differs ? kExitInput : kExitOk;
}

// The configuration a replay runs: --config, else the one the recording names (when it is here),
// else the default; said on stderr when it is not --config.
std::string replay_config(const ReplayArgs& a, const drivers::RecordingOrigin& origin) {
  if (!a.config.empty()) return a.config;
  const std::string fallback = default_config(a.config_dir);
  if (origin.configuration.empty()) {
    if (!origin.recorder.empty()) {
      std::cerr << "archangel replay: configuration " << fallback
                << ", the default: the recording names none (--config chooses another; `archangel record` beside a "
                   "daemon, or with --config, names one)\n";
    }
    return fallback;
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(origin.configuration, ec)) {
    std::cerr << "archangel replay: configuration " << origin.configuration
              << ", as the recording says (--config chooses another)\n";
    return origin.configuration;
  }
  std::cerr << "archangel replay: note: the recording's configuration " << origin.configuration
            << " is not here; replaying with " << fallback << " (--config chooses another)\n";
  return fallback;
}

// What made the recording, in one line ("" when it does not say).
std::string origin_line(const drivers::RecordingOrigin& o) {
  if (o.recorder.empty()) return "";
  std::string t = "recorded by " + o.recorder;
  if (!o.version.empty()) t += " (archangel " + o.version + ")";
  if (!o.started.empty()) t += ", started " + o.started + (o.host.empty() ? "" : " on " + o.host);
  return t;
}

nlohmann::json origin_json(const drivers::RecordingOrigin& o) {
  const auto text = [](const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json(s); };
  const auto hash = [](std::uint64_t h) { return h == 0 ? nlohmann::json() : nlohmann::json(hex64(h)); };
  return {{"behaviours", hash(o.behaviours_hash)}, {"configuration", text(o.configuration)},
          {"configuration_hash", hash(o.configuration_hash)}, {"recorder", text(o.recorder)},
          {"version", text(o.version)}, {"started", text(o.started)}, {"host", text(o.host)}};
}

// --info: what the recording holds and where it comes from, without a configuration. Exit 1 when
// it is damaged (what is intact is still described).
int recording_info(const ReplayArgs& a, const drivers::RecordingSummary& rec) {
  const bool cycles = rec.of_cycles();
  // The time the intact part spans: cycle times, or capture times of frames.
  const double span_s = static_cast<double>(rec.last_ns - rec.first_ns) * 1e-9;
  const std::uint64_t first_n = rec.first_number;
  const std::uint64_t last_n = rec.last_number;
  const drivers::RecordingOrigin& o = rec.origin;
  if (a.json) {
    nlohmann::json j;
    j["recording"] = a.recording;
    j["version"] = rec.version;
    j["kind"] = cycles ? "control cycles" : "world frames";
    j["complete"] = rec.error.empty();
    if (!rec.error.empty()) j["error"] = rec.error;
    j["frames"] = rec.frames;
    j["span_s"] = span_s;
    if (cycles) {
      j["cycles"] = rec.cycles;
      j["first_cycle"] = first_n;
      j["last_cycle"] = last_n;
      j["robots"] = rec.robots;
    } else {
      j["first_frame"] = first_n;
      j["last_frame"] = last_n;
    }
    j["origin"] = origin_json(o);  // all null for a recording of version 1, which says none
    std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (cycles) {
    std::string robots;
    for (const auto& r : rec.robots) robots += (robots.empty() ? "" : ", ") + r;
    std::printf("%s: control cycles (version %u): %llu cycles (%llu to %llu, %.3f s), %llu frames; robots %s\n",
                a.recording.c_str(), rec.version, static_cast<unsigned long long>(rec.cycles),
                static_cast<unsigned long long>(first_n), static_cast<unsigned long long>(last_n), span_s,
                static_cast<unsigned long long>(rec.frames), robots.c_str());
    std::printf("  behaviours: %s\n",
                o.behaviours_hash != 0 ? ("source hash " + hex64(o.behaviours_hash)).c_str() : "not said");
    if (!o.configuration.empty() || o.configuration_hash != 0) {
      std::printf("  configuration: %s%s\n", o.configuration.empty() ? "(file not said)" : o.configuration.c_str(),
                  o.configuration_hash != 0 ? (", source hash " + hex64(o.configuration_hash)).c_str() : "");
    }
    if (const std::string line = origin_line(o); !line.empty()) std::printf("  %s\n", line.c_str());
  } else {
    std::printf("%s: world frames (version %u): %llu frames (frame numbers %llu to %llu, captured over %.3f s)\n",
                a.recording.c_str(), rec.version, static_cast<unsigned long long>(rec.frames),
                static_cast<unsigned long long>(first_n), static_cast<unsigned long long>(last_n), span_s);
    if (const std::string line = origin_line(o); !line.empty()) std::printf("  %s\n", line.c_str());
  }
  if (!a.json) std::printf("  %s%s\n", rec.error.empty() ? "whole: every record intact" : "damaged: ", rec.error.c_str());
  std::cout << std::flush;
  return rec.error.empty() ? kExitOk : kExitInput;
}

// --svg into `out` (opened before any work, so a path that cannot be written is said at once): a
// recording of control cycles drawn as it was recorded (what vision saw, what ran on each robot);
// one of world frames drawn as these behaviours decide on it (what vision saw, what the replay
// runs), from the replay whose result goes into `replayed`, so it is not run twice. False when it
// cannot be drawn (said on stderr).
bool draw_recording(const ReplayArgs& a, const config::SystemConfig& cfg, const behaviours::Table& table,
                    const drivers::RecordingSummary& rec, drivers::RecordingReader& reader, std::ofstream& out,
                    drivers::ReplayResult& replayed) {
  drivers::sim::SvgPlot plot(cfg, table);
  const std::int64_t first_ns = rec.first_ns;
  const double span_s = static_cast<double>(rec.last_ns - first_ns) * 1e-9;
  char span[128];
  reader.rewind();
  if (rec.of_cycles()) {
    plot.recording(reader);
    std::snprintf(span, sizeof span, ": %llu control cycles over %.1f s", static_cast<unsigned long long>(rec.cycles),
                  span_s);
  } else {
    try {
      replayed = drivers::replay(cfg, table, reader, [&](const drivers::CycleInput& in, const rt::Controller& c) {
        plot.replayed(static_cast<double>(in.now_ns - first_ns) * 1e-9, c, in.frame);
      });
    } catch (const std::exception& e) {
      std::cerr << "archangel replay: --svg: " << e.what() << "\n";
      return false;
    }
    std::snprintf(span, sizeof span, ": %llu world frames over %.1f s, replayed with the behaviours of source hash %s",
                  static_cast<unsigned long long>(rec.frames), span_s, hex64(table.source_hash).c_str());
  }
  if (!changed_while_read(reader, rec)) return false;
  const std::string origin = origin_line(rec.origin);
  out << plot.finish(a.recording + span + (origin.empty() ? "" : "\n" + origin));
  out.close();
  if (!out) {
    std::cerr << "archangel replay: --svg: cannot write " << a.svg << "\n";
    return false;
  }
  std::cerr << "archangel replay: the " << (rec.of_cycles() ? "recorded" : "replayed") << " run's picture is in "
            << a.svg << " (open it in a browser)\n";
  return true;
}

// The controller over a recording, deterministically: the same inputs give the same hash; a
// recording of control cycles is checked cycle by cycle against what was recorded.
int run_replay(const ReplayArgs& a) {
  // A first pass says what the recording holds and where it is damaged before anything runs; each
  // pass after it streams the same file again from its first record, so a recording of any length
  // replays in the memory of one record (and one still being written reads the same in every pass).
  drivers::RecordingReader reader(a.recording);
  const drivers::RecordingSummary rec = drivers::summarize_recording(reader);
  if (a.info && rec.version != 0) return recording_info(a, rec);
  if (!rec.error.empty()) std::cerr << "archangel replay: error: " << rec.error << "\n";
  const bool cycles = rec.of_cycles();
  if (cycles ? rec.cycles == 0 : rec.frames == 0) return kExitInput;
  const std::string file = replay_config(a, rec.origin);
  config::SystemConfig cfg;
  behaviours::Table table;
  if (const int rc = load("archangel replay", file, cfg, table, a.behaviours); rc != kExitOk) return rc;
  // A recording says which configuration and behaviours decided it (since it says so at all):
  // replayed with others, it need not be the same, and the first difference would otherwise look
  // like a fault.
  const std::uint64_t recorded_cfg = rec.origin.configuration_hash;
  if (recorded_cfg != 0 && recorded_cfg != cfg.source_hash) {
    std::cerr << "archangel replay: note: " << a.recording << " was recorded with the configuration "
              << (rec.origin.configuration.empty() ? std::string() : rec.origin.configuration + " ")
              << "of source hash " << hex64(recorded_cfg) << ", " << file << " (with what it includes) has "
              << hex64(cfg.source_hash) << ", so it may not replay the same\n";
  }
  const std::uint64_t recorded_behaviours = rec.origin.behaviours_hash;
  if (recorded_behaviours != 0 && recorded_behaviours != table.source_hash && a.against.empty()) {
    std::cerr << "archangel replay: note: " << a.recording << " was decided by the behaviour set of source hash "
              << hex64(recorded_behaviours) << ", these behaviours have " << hex64(table.source_hash)
              << ", so it will not replay the same (--behaviours replays with others; --against compares two sets)\n";
  }
  drivers::ReplayResult r;
  bool replayed = false;  // by the drawing, which replays a recording of world frames to draw it
  if (!a.svg.empty()) {
    std::ofstream svg(a.svg);
    if (!svg) {
      std::cerr << "archangel replay: --svg: cannot write " << a.svg << ": " << std::strerror(errno) << "\n";
      return kExitInput;
    }
    if (!draw_recording(a, cfg, table, rec, reader, svg, r)) return kExitInput;
    replayed = !cycles;
  }
  if (!a.against.empty()) return run_replay_against(a, cfg, table, rec, reader);
  if (!replayed) {
    reader.rewind();
    try {
      r = drivers::replay(cfg, table, reader);
    } catch (const std::exception& e) {
      std::cerr << "archangel replay: " << file << ": " << e.what() << "\n";
      return kExitInput;
    }
    if (!changed_while_read(reader, rec)) return kExitInput;
  }
  const std::string hash = hex64(r.hash);
  const drivers::ReplayMismatch& m = r.first_mismatch;
  if (a.json) {
    nlohmann::json j;
    j["recording"] = a.recording;
    j["kind"] = cycles ? "control cycles" : "world frames";
    j["complete"] = rec.error.empty();
    j["frames"] = r.frames;
    j["stale_cycles"] = r.stale_cycles;
    j["future_frames"] = r.future_frames;
    j["implausible_objects"] = r.implausible_objects;
    j["command_hash"] = hash;  // as sim --json names it
    j["robots"] = nlohmann::json::array();
    for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
      j["robots"].push_back({{"name", cfg.robots[i].name}, {"moving", r.moving[i]}, {"kicks", r.kicks[i]}});
    }
    j["origin"] = origin_json(rec.origin);
    if (cycles) {
      j["recorded_cycles"] = rec.cycles;
      j["recorded_behaviours"] = j["origin"]["behaviours"];
      j["behaviours"] = hex64(table.source_hash);
      j["configuration"] = {{"file", file}, {"source_hash", hex64(cfg.source_hash)}};
      j["verified"] = r.verified;
      j["same_as_recorded"] = !r.mismatch && r.missing_cycles == 0 && r.verified == rec.cycles;
      if (r.mismatch) {
        j["first_mismatch"] = {{"index", m.index},   {"cycle", m.cycle},
                               {"cycle_time_ns", m.now_ns}, {"robot", m.robot},
                               {"what", m.what},     {"recorded", view_json(m.recorded)},
                               {"replayed", view_json(m.replayed)}};
      }
      if (r.missing_cycles != 0) j["missing"] = {{"after_cycle", r.missing_after}, {"cycles", r.missing_cycles}};
    }
    std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << a.recording << ": " << r.frames << (cycles ? " control cycles, " : " frames, ") << r.stale_cycles
              << " safe stops, command hash " << hash << "\n";
    if (const std::string origin = origin_line(rec.origin); !origin.empty()) std::cout << "  " << origin << "\n";
    if (r.future_frames != 0 || r.implausible_objects != 0) {
      std::cout << "  refused: " << r.future_frames << " frames dated after their cycle, " << r.implausible_objects
                << " implausible objects (taken as not seen)\n";
    }
    for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
      std::cout << "  " << cfg.robots[i].name << ": " << r.moving[i] << " moving commands, " << r.kicks[i] << " kicks\n";
    }
    if (cycles && r.mismatch) {
      std::printf("  differs from the recording at cycle %llu (cycle time %.3f s), robot %s: its %s (the %llu cycles "
                  "before are the same)\n",
                  static_cast<unsigned long long>(m.cycle), static_cast<double>(m.now_ns) * 1e-9, m.robot.c_str(),
                  m.what.c_str(), static_cast<unsigned long long>(r.verified));
      print_view("recorded", m.recorded);
      print_view("replayed", m.replayed);
    } else if (cycles && r.missing_cycles != 0) {
      std::printf("  the same as recorded for %llu cycles; then %llu cycles after cycle %llu are not in the recording "
                  "(the daemon's telemetry ring was full), so the rest cannot be reproduced\n",
                  static_cast<unsigned long long>(r.verified), static_cast<unsigned long long>(r.missing_cycles),
                  static_cast<unsigned long long>(r.missing_after));
    } else if (cycles) {
      std::printf("  the same as recorded in all %llu cycles: every command and decision, bit for bit\n",
                  static_cast<unsigned long long>(r.verified));
    }
    std::cout << std::flush;
  }
  if (!rec.error.empty() || r.mismatch || r.missing_cycles != 0) return kExitInput;
  return kExitOk;
}

}  // namespace

void add_daemon(CLI::App& app, Runner& run) {
  {
    auto a = std::make_shared<ProcessArgs>();
    auto* cmd = app.add_subcommand(
        "run", "the control-PC daemon: vision from shared memory, the control thread, the senders and robot links "
               "(SIGINT/SIGTERM stop every robot and exit; SIGHUP reloads the behaviours)");
    cmd->add_option("--config", a->config,
                    "system configuration (default: config/control-pc-sim.xml, the simulator with an in-process RouDi)");
    cmd->add_option("--config-dir", a->config_dir, "where config/ lives (default: found from the binary)")
        ->check(existing_directory());
    cmd->add_option("--seconds", a->seconds, "stop after this long (default: until SIGINT/SIGTERM)")
        ->check(positive_seconds());
    cmd->add_option("--record", a->record,
                    "write every control cycle (its time, the frame it used, each robot's command and decision) "
                    "into this recording, for `archangel replay`; a directory gets a new file per run, "
                    "archangel-YYYYMMDD-HHMMSS-PID.rec");
    cmd->add_option("--record-max-mb", a->record_max_mb,
                    "the recordings take at most this many megabytes: this run's and, for a --record directory, "
                    "the earlier runs' in it, the oldest deleted first; this run's recording ends when it alone "
                    "would pass it (the robots run on)")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}))
        ->needs(cmd->get_option("--record"));
    cmd->callback([a, &run] { run = [a] { return run_daemon(*a); }; });
  }
  {
    auto a = std::make_shared<ProcessArgs>();
    auto* cmd = app.add_subcommand(
        "vision", "receive SSL-Vision / grSim packets (<vision>) and publish world frames into shared memory");
    cmd->add_option("--config", a->config, "system configuration (its <field>, <perception>, <vision>, <shm>)")
        ->required();
    cmd->add_option("--seconds", a->seconds, "stop after this long (default: until SIGINT/SIGTERM)")
        ->check(positive_seconds());
    cmd->callback([a, &run] { run = [a] { return run_vision(*a); }; });
  }
  {
    auto a = std::make_shared<RecordArgs>();
    auto* cmd = app.add_subcommand("record", "write the world frames published in shared memory into a recording");
    cmd->add_option("--out", a->out,
                    "the recording file to write (a directory: a new file in it, archangel-YYYYMMDD-HHMMSS-PID.rec)")
        ->required();
    cmd->add_option("--seconds", a->seconds, "stop after this long (default: until SIGINT/SIGTERM)")
        ->check(positive_seconds());
    cmd->add_option("--frames", a->frames, "stop after this many frames")->check(whole_number());
    cmd->add_option("--max-mb", a->max_mb,
                    "the recordings take at most this many megabytes: this one and, for an --out directory, the "
                    "earlier ones in it (archangel-*.rec), the oldest deleted first; this one ends, whole, when it "
                    "alone would pass it")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}));
    cmd->add_option("--config", a->config,
                    "the configuration the frames are for (default: the one the daemon says it runs): named in the "
                    "recording, `replay` runs it");
    cmd->callback([a, &run] { run = [a] { return run_record(*a); }; });
  }
  {
    auto a = std::make_shared<ReplayArgs>();
    auto* cmd = app.add_subcommand(
        "replay", "run the controller over a recording and print a hash of its commands; a recording of control "
                  "cycles (run --record) is checked against what the daemon commanded, cycle by cycle (exit 1 when "
                  "it differs)");
    cmd->add_option("recording", a->recording, "a file made by `archangel run --record` or `archangel record`")
        ->required();
    cmd->add_option("--config", a->config,
                    "system configuration: robots, behaviours (default: the one a recording of control cycles "
                    "names, when it is here; else config/control-pc-sim.xml)");
    cmd->add_option("--config-dir", a->config_dir, "where config/ lives (default: found from the binary)")
        ->check(existing_directory());
    cmd->add_option("--behaviours", a->behaviours,
                    "replay with these behaviours (files, directories or a table file) instead of the configuration's");
    cmd->add_option("--against", a->against,
                    "another behaviour set (files, directories or a table file): print the first cycle where a "
                    "robot decides otherwise, with both sides' candidates (exit 1 when one does)");
    cmd->add_option("--svg", a->svg,
                    "draw the run into this SVG file (what vision saw, each robot's path coloured by the behaviour "
                    "that ran, what the behaviours drew): a recording of control cycles as it was recorded, one of "
                    "world frames as these behaviours decide on it; then replay it");
    cmd->add_flag("--info", a->info,
                  "say what the recording holds (its kind, cycles or frames, robots, time span) and where it comes "
                  "from, without replaying it (exit 1 when it is damaged)");
    cmd->add_flag("--json", a->json, "print the result as JSON");
    cmd->callback([a, &run] { run = [a] { return run_replay(*a); }; });
  }
  {
    auto a = std::make_shared<StatusArgs>();
    auto* cmd = app.add_subcommand("status", "print the running daemon's statistics (read from shared memory)");
    cmd->add_flag("--json", a->json, "print them as JSON");
    cmd->add_option("--timeout", a->timeout, "seconds to wait for the daemon's status (--watch: for each new one)")
        ->check(positive_seconds());
    cmd->add_flag("--watch", a->watch,
                  "show every new status as the daemon publishes it (once a second) until it stops; with --json, "
                  "one JSON document per line");
    cmd->callback([a, &run] { run = [a] { return run_status(*a); }; });
  }
}

}  // namespace archangel::cli
