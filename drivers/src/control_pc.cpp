#include "archangel/drivers/control_pc.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/drivers/links.hpp>
#include <archangel/drivers/status.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/histogram.hpp>
#include <archangel/rt/process.hpp>

#include "assembly.hpp"
#include "sim/world.hpp"
#include "text.hpp"

namespace archangel::drivers {

namespace {

using detail::copy_text;
using detail::count;

std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

std::uint32_t at_most_u32(std::uint64_t n) noexcept {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(n, std::numeric_limits<std::uint32_t>::max()));
}

std::string us(std::int64_t ns) { return std::to_string((ns + 500) / 1000) + " us"; }

}  // namespace

// <vision source="udp">: SSL-Vision / grSim packets -> world frames -> shared memory, on a plain
// (non-RT) thread of the daemon.
struct ControlPc::Vision {
  VisionReceiver receiver;
  shm::Publisher<shm::WorldFrame> publisher;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> packets{0}, malformed{0}, oversized{0};  // frames: publisher's counts
  std::atomic<std::uint64_t> foreign{0};                               // datagrams of other senders
  std::atomic<std::uint64_t> unfitted{0};  // detections dropped awaiting a geometry (SslStats)
  std::atomic<std::uint32_t> sender{0}, other_sender{0};
  std::atomic<std::uint32_t> cameras{0}, cameras_silent{0};
  std::array<std::atomic<float>, DoubledViews::kObjects> doubled_apart_mm{};  // each written once, before its bit
  std::atomic<std::uint64_t> doubled_seen{0};
  struct Offset {
    std::atomic<float> x{0}, y{0};
    std::atomic<std::uint64_t> pairs{0};
  };
  std::array<Offset, PerceptualFilter::kAlignedCameras> offsets{};  // the filter's, as of its last poll
  std::atomic<std::int32_t> field_length{0}, field_width{0};          // the geometry's, before its updates
  std::atomic<std::uint32_t> geometry_updates{0};
  const bool sender_configured;
  std::thread thread;

  explicit Vision(const VisionReceiverConfig& c)
      : receiver(c), publisher(shm::kWorldFrameTopic), sender_configured(receiver.stats().sender_configured) {
    sender.store(receiver.stats().sender);
  }
  void run() {
    while (!stop.load(std::memory_order_acquire)) {
      if (receiver.poll(20)) {
        const shm::WorldFrame f = receiver.frame(rt::monotonic_ns());
        (void)publisher.publish(f);  // counted by the publisher (failed: no shared-memory chunk)
      }
      const auto& s = receiver.stats();
      packets.store(s.ssl.packets + s.oversized, std::memory_order_relaxed);
      malformed.store(s.ssl.malformed, std::memory_order_relaxed);
      oversized.store(s.oversized, std::memory_order_relaxed);
      unfitted.store(s.ssl.unfitted, std::memory_order_relaxed);
      sender.store(s.sender, std::memory_order_relaxed);
      other_sender.store(s.other_sender, std::memory_order_relaxed);
      foreign.store(s.foreign, std::memory_order_release);  // after the sender it names
      cameras.store(s.cameras, std::memory_order_relaxed);
      cameras_silent.store(silent_cameras(s, rt::monotonic_ns()), std::memory_order_relaxed);
      if (const std::uint64_t fresh = s.doubled.seen & ~doubled_seen.load(std::memory_order_relaxed); fresh != 0) {
        for (unsigned b = 0; b < DoubledViews::kObjects; ++b) {
          if (((fresh >> b) & 1U) != 0) doubled_apart_mm[b].store(s.doubled.apart_mm[b], std::memory_order_relaxed);
        }
        doubled_seen.store(s.doubled.seen, std::memory_order_release);
      }
      if (const auto& g = receiver.geometry(); g.updates != geometry_updates.load(std::memory_order_relaxed)) {
        field_length.store(g.field_length, std::memory_order_relaxed);
        field_width.store(g.field_width, std::memory_order_relaxed);
        geometry_updates.store(g.updates, std::memory_order_release);
      }
      const auto& learnt = receiver.camera_offsets();
      for (std::size_t k = 0; k < learnt.size(); ++k) {
        offsets[k].x.store(learnt[k].x, std::memory_order_relaxed);
        offsets[k].y.store(learnt[k].y, std::memory_order_relaxed);
        offsets[k].pairs.store(learnt[k].pairs, std::memory_order_relaxed);
      }
    }
  }
  [[nodiscard]] CameraOffsets camera_offsets() const noexcept {
    CameraOffsets out{};
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = {offsets[k].x.load(std::memory_order_relaxed), offsets[k].y.load(std::memory_order_relaxed),
                offsets[k].pairs.load(std::memory_order_relaxed)};
    }
    return out;
  }
};

// <vision source="sim">: the field simulator as the world; its frames go through shared memory
// like a camera's, its robots are driven by their sim links.
struct ControlPc::Sim final : sim::detail::FrameSink {
  sim::Score score;
  std::unique_ptr<sim::detail::World> world;
  shm::Publisher<shm::WorldFrame> publisher;

  Sim(const config::SystemConfig& cfg) : publisher(shm::kWorldFrameTopic) {
    score.challenge = sim::detail::kind_name(cfg.challenge->kind);
    score.seed = cfg.simulation.seed;
    world = std::make_unique<sim::detail::World>(cfg, score, cfg.robots.size());
    world->set_frame_sink(this);
  }
  void frame(const shm::WorldFrame& f) noexcept override {
    (void)publisher.publish(f);  // counted by the publisher
  }
};

std::vector<ConfigurationProblem> configuration_problems(const config::SystemConfig& cfg,
                                                        const behaviours::Table& table) {
  std::vector<ConfigurationProblem> out;
  if (cfg.robots.empty()) out.push_back({std::nullopt, "the configuration has no <robot> to control"});
  if (cfg.robots.size() > capacity::kRobotClients) {
    out.push_back({std::nullopt, "the configuration has " + std::to_string(cfg.robots.size()) + " robots: at most " +
                                     std::to_string(capacity::kRobotClients) + " can be controlled"});
  }
  const bool simulated = cfg.vision.source == config::VisionSource::sim;
  if (simulated && !cfg.challenge) {
    out.push_back(
        {cfg.vision.loc, "<vision source=\"sim\"> runs the field simulator, which needs a <challenge> scenario"});
  }
  // A challenge scenario (config/challenges/) is not a daemon's configuration by itself: its robots
  // drive in the simulator, which the daemon runs only with <vision source="sim">. Said once.
  const auto sim_link = [](const config::RobotConfig& r) { return r.link.type == config::LinkType::sim; };
  const bool scenario = !simulated && cfg.challenge && !cfg.robots.empty() &&
                        std::all_of(cfg.robots.begin(), cfg.robots.end(), sim_link);
  if (scenario) {
    const std::string file = cfg.files.empty() ? std::string("FILE") : cfg.files.front();
    out.push_back({std::nullopt, "a challenge scenario, whose robots drive in the simulator: `archangel sim --challenge " +
                                     file + "` runs it; the daemon runs it from a configuration that includes it "
                                     "and adds <vision source=\"sim\">, as config/control-pc-sim.xml does"});
  }
  for (const auto& r : cfg.robots) {
    if (r.link.type == config::LinkType::none) {
      out.push_back({r.loc, "robot '" + r.name + "' has no <link>"});
    } else if (!scenario && (r.link.type == config::LinkType::sim) != simulated) {
      out.push_back({r.loc, "robot '" + r.name + "': " +
                                (simulated ? "with <vision source=\"sim\"> every robot's <link> is type=\"sim\""
                                           : "a <link type=\"sim\"> needs <vision source=\"sim\">")});
    }
    behaviours::RobotContext ctx;
    std::string why;
    if (!behaviours::make_context(table, cfg, r, ctx, why)) {
      out.push_back({r.loc, why});
    } else if (const std::string link = link_problem(r, *cfg.kind(r.kind)); !link.empty()) {
      out.push_back({r.loc, link});
    }
  }
  // Two robots on one receiver: each would take both robots' commands, one after the other.
  std::vector<std::pair<std::string, const config::RobotConfig*>> taken;
  for (const auto& r : cfg.robots) {
    const auto* kind = cfg.kind(r.kind);
    if (kind == nullptr) continue;  // said above
    for (const auto& receiver : link_receivers(r, *kind)) {
      const auto other = std::find_if(taken.begin(), taken.end(), [&](const auto& t) { return t.first == receiver; });
      if (other != taken.end()) {
        out.push_back({r.loc, "robot '" + r.name + "': its <link> drives " + receiver + ", as the link of robot '" +
                                  other->second->name + "' does: each robot would take both robots' commands; give "
                                  "each its own " +
                                  (r.link.type == config::LinkType::rcx ? std::string("tower (an RCX takes every message in range)")
                                   : r.link.type == config::LinkType::serial ? std::string("id or device")
                                                                             : std::string("channel or transmitter"))});
        break;
      }
      taken.emplace_back(receiver, &r);
    }
  }
  return out;
}

std::uint64_t pid_namespace() noexcept {
  struct stat st {};
  return ::stat("/proc/self/ns/pid", &st) == 0 ? static_cast<std::uint64_t>(st.st_ino) : 0;
}

namespace {
// A process that runs: there, and not a zombie (dead, its parent not told yet).
bool process_runs(std::int32_t pid) {
  if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH)) return false;
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (f == nullptr) return true;  // no /proc to ask: kill(2) said it is there
  char buf[512];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  const char* end = std::strrchr(buf, ')');  // "pid (comm) S ...": comm may hold anything
  return end == nullptr || end[1] == '\0' || end[2] != 'Z';
}
}  // namespace

bool daemon_gone(const DaemonInfo& d) {
  const std::uint64_t ours = pid_namespace();
  return ours != 0 && d.pid_namespace == ours && !process_runs(d.pid);
}

std::string shared_memory_conflict(const shm::Middleware& middleware, bool check_daemon, bool publishes_frames) {
  if (middleware.roudi() == shm::RouDi::in_process) return {};  // its own RouDi: nothing else is there yet
  if (check_daemon && middleware.offered(kDaemonTopic)) {
    // Who: its information, published at its start and kept for late subscribers.
    shm::Subscriber<DaemonInfo> sub(kDaemonTopic);
    auto info = std::make_unique<DaemonInfo>();
    std::string who = "another daemon";
    bool gone = false;
    for (const std::int64_t end = rt::monotonic_ns() + 1'000'000'000; rt::monotonic_ns() < end;) {
      const auto n = sub.bytes().take_latest(info.get(), sizeof *info);
      if (n != 0) {
        if (check_daemon_info(*info, n).empty()) {
          gone = daemon_gone(*info);
          who += " (pid " + std::to_string(info->pid) +
                 (info->configuration[0] != '\0' ? std::string(", configuration ") + info->configuration.data() : "") +
                 ")";
        }
        break;
      }
      rt::sleep_until(rt::monotonic_ns() + 10'000'000);
    }
    if (!gone) {
      return who + " runs on this RouDi: two daemons on one RouDi would take each other's world frames and publish "
                   "into one status; stop it first (`systemctl status archangel` shows the service's pid)";
    }
    // A daemon that died (killed, crashed) and was restarted at once: RouDi removes what it
    // published once it misses its keep-alives (1.5 s in iceoryx 2.0); its world frames with it.
    for (const std::int64_t end = rt::monotonic_ns() + 5'000'000'000;
         rt::monotonic_ns() < end && middleware.offered(kDaemonTopic);) {
      rt::sleep_until(rt::monotonic_ns() + 100'000'000);
    }
  }
  if (publishes_frames && middleware.offered(shm::kWorldFrameTopic)) {
    // A publisher that died (a vision process killed, and restarted at once) stays in the registry
    // until RouDi misses its keep-alives (1.5 s); one that runs stays there.
    for (const std::int64_t end = rt::monotonic_ns() + 2'500'000'000; rt::monotonic_ns() < end;) {
      rt::sleep_until(rt::monotonic_ns() + 100'000'000);
      if (!middleware.offered(shm::kWorldFrameTopic)) return {};
    }
    return "another process publishes world frames on this RouDi (an `archangel vision`, or a daemon with its own "
           "<vision source=\"udp\"> or \"sim\"): a controller takes the newest frame of either, so the two would "
           "mix; stop it first, or have the daemon run on its frames (<vision source=\"shm\">)";
  }
  return {};
}

namespace {

// Where grSim says a robot's status: 0 for no grsim link, or <link status_port="0">.
std::uint16_t grsim_status_port(const config::RobotConfig& r) noexcept {
  if (r.link.type != config::LinkType::grsim) return 0;
  if (r.link.status_port_set) return r.link.status_port;
  return r.team == shm::Team::blue ? kGrSimBlueStatusPort : kGrSimYellowStatusPort;
}

}  // namespace

std::vector<ConfigurationProblem> configuration_warnings(const config::SystemConfig& cfg) {
  std::vector<ConfigurationProblem> out;
  // A sender writes its robots one after the other: their links' time must fit its interval.
  const auto& robots = cfg.robots;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& li = robots[i].link;
    if (!li.sender.empty() && std::any_of(robots.begin(), robots.begin() + static_cast<std::ptrdiff_t>(i),
                                          [&](const auto& r) { return r.link.sender == li.sender; })) {
      continue;  // counted with the first robot of its sender
    }
    std::int64_t busy = 0;
    std::string who;
    for (std::size_t k = i; k < robots.size(); ++k) {
      if (k != i && (li.sender.empty() || robots[k].link.sender != li.sender)) continue;
      if (const auto* kind = cfg.kind(robots[k].kind); kind != nullptr) busy += link_airtime_ns(robots[k], *kind);
      who += (who.empty() ? "" : ", ") + robots[k].name;
    }
    const std::int64_t interval = static_cast<std::int64_t>(li.interval_us) * 1000;
    if (busy > interval) {
      out.push_back({robots[i].loc, "sender " + (li.sender.empty() ? robots[i].name : li.sender) + " (" + who +
                                        "): one round of writes can keep its links busy " + us(busy) +
                                        ", longer than its " + us(interval) +
                                        " interval: raise <link interval_ms> or give the robots separate senders"});
    }
  }
  // Each grSim address with its status port has a socket of its own (open_grsim_status), bound with
  // SO_REUSEADDR. Linux gives every unicast datagram to the one bound last, which drops what comes
  // from the other grSim as foreign.
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::uint16_t port = grsim_status_port(robots[i]);
    if (port == 0) continue;
    for (std::size_t k = 0; k < i; ++k) {
      if (grsim_status_port(robots[k]) != port || robots[k].link.address == robots[i].link.address) continue;
      out.push_back({robots[i].loc,
                     "robot '" + robots[i].name + "': grSim's robot status comes to UDP port " + std::to_string(port) +
                         " from " + robots[i].link.address + ", as it does for robot '" + robots[k].name +
                         "' from another grSim at " + robots[k].link.address +
                         ": only one socket gets the port's datagrams (the one opened last), so one grSim's status is "
                         "not read; give each grSim its own status port (<link status_port>)",
                     ConfigurationProblem::Warning::status_port_shared});
      break;
    }
  }
  return out;
}

ControlPc::ControlPc(const config::SystemConfig& cfg, const behaviours::Table& table, const ControlPcOptions& options)
    : cfg_(cfg),
      table_(&table),
      options_(options),
      standstill_(static_cast<std::int64_t>(cfg.control.standstill_warning_us) * 1000) {
  if (const auto problems = configuration_problems(cfg, table); !problems.empty()) {
    throw std::runtime_error(problems.front().message);
  }
  const bool simulated = cfg.vision.source == config::VisionSource::sim;
  // The recording before anything starts: a file that cannot be written stops the start-up here.
  if (!options.record_path.empty()) {
    std::vector<std::string> names;
    for (const auto& r : cfg.robots) names.push_back(r.name);
    RecordingOrigin origin = RecordingOrigin::of(cfg, table, "archangel run");
    origin.stamp_wall_clock();
    recorder_ = std::make_unique<RecordingWriter>(options.record_path, names, origin);
  }
  // A start-up that fails after this point leaves no empty recording behind (systemd may retry it
  // every few seconds into a directory).
  struct DiscardOnFailure {
    RecordingWriter* writer;
    bool started = false;
    ~DiscardOnFailure() {
      if (!started && writer != nullptr) writer->discard_if_empty();
    }
  } discard{recorder_.get()};

  shm::MiddlewareConfig mc;
  mc.roudi = cfg.shm.roudi == config::RouDiMode::external ? shm::RouDi::external : shm::RouDi::in_process;
  mc.app_name = cfg.shm.app_name;
  // A RouDi that does not answer ends the process from another thread: no empty recording stays.
  if (recorder_) mc.before_giving_up = [r = recorder_.get()] { r->discard_if_empty(); };
  middleware_ = std::make_unique<shm::Middleware>(mc);
  if (std::string conflict = shared_memory_conflict(*middleware_, true, cfg.vision.source != config::VisionSource::shm);
      !conflict.empty()) {
    throw std::runtime_error(conflict);
  }

  // Links first: their devices are opened (and their errors known) before anything runs.
  if (simulated) {
    sim_ = std::make_unique<Sim>(cfg);
  } else {
    for (const auto& r : cfg.robots) {
      auto t = make_link_transport(r, *cfg.kind(r.kind));
      if (const std::string e = t->error(); !e.empty()) {
        link_errors_.push_back("robot '" + r.name + "': " + e + " (not driven until it opens; retried every second)");
      }
      transports_.push_back(std::move(t));
    }
    open_grsim_status(cfg);
  }
  for (const auto& w : configuration_warnings(cfg)) link_errors_.push_back(w.message);
  if (cfg.vision.source == config::VisionSource::udp) {
    vision_ = std::make_unique<Vision>(vision_receiver_config(cfg));
  }
  source_ = std::make_unique<ShmVisionSource>();

  controller_ = make_controller(cfg, table, generators_);
  std::vector<rt::RobotLink> links;
  for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
    rt::Transport& t = simulated ? sim_->world->transport(i) : *transports_[i];
    links.push_back(detail::robot_link(cfg.robots[i], t));
  }
  rt::RuntimeConfig rc = detail::runtime_config(cfg, options.fifo_allowed, cfg.control.sender_priority);
  rc.on_rt_thread_start = options.on_rt_thread_start;
  rc.on_rt_thread_stop = options.on_rt_thread_stop;
  if (recorder_) {
    report_frame_ = std::make_unique<shm::WorldFrame>();
    rc.attach_frames = true;
  }
  runtime_ = std::make_unique<rt::Runtime>(*controller_, *source_, links, rc);
  report_pub_ = std::make_unique<shm::Publisher<rt::CycleReport>>(shm::kCycleReportTopic);
  status_pub_ = std::make_unique<shm::Publisher<StatusReport>>(kStatusTopic);
  daemon_pub_ = std::make_unique<shm::Publisher<DaemonInfo>>(kDaemonTopic);
  if (cfg.vision.source == config::VisionSource::shm) {
    vision_process_sub_ = std::make_unique<shm::Subscriber<VisionProcessStatus>>(kVisionStatusTopic);
  }
  {
    auto info = std::make_unique<DaemonInfo>();
    info->pid = static_cast<std::int32_t>(::getpid());
    info->pid_namespace = pid_namespace();
    copy_text(info->archangel, ARCHANGEL_VERSION);
    if (!cfg.files.empty()) {
      const std::string file = origin_path(cfg.files.front());
      info->configuration_hash = cfg.source_hash;
      if (file.size() < info->configuration.size()) {
        copy_text(info->configuration, file);
      } else {
        info->configuration_cut = 1;
      }
    }
    (void)daemon_pub_->publish(*info);
  }
  report_ = std::make_unique<rt::CycleReport>();
  status_.pid = static_cast<std::int32_t>(::getpid());
  status_.vision_source = static_cast<std::uint8_t>(cfg.vision.source);
  status_.robot_count = static_cast<std::uint8_t>(cfg.robots.size());
  for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
    copy_text(status_.robots[i].name, cfg.robots[i].name);
    copy_text(status_.robots[i].link, links[i].transport->describe());
  }
  answer_watches_.assign(transports_.size(), AnswerWatch(static_cast<std::int64_t>(cfg.control.standstill_warning_us) * 1000));
  said_news_.resize(transports_.size());
  said_discards_.assign(transports_.size(), SaidDiscards{});
  discard.started = true;
  // Only a start-up that succeeded makes room for its recording (systemd may retry a failing one).
  if (recorder_ && options.record_max_bytes != 0) {
    recorder_->limit_space(options.record_max_bytes, options.record_directory.empty()
                                                         ? std::vector<RecordingFile>{}
                                                         : recordings_in(options.record_directory, options.record_path));
  }
}

ControlPc::~ControlPc() { stop(); }

std::vector<std::string> ControlPc::start() {
  std::vector<std::string> warnings = link_errors_;
  const std::int64_t now = rt::monotonic_ns();
  status_.started_ns = now;
  if (sim_) {
    const auto w = sim_->world->start({"archangel-sim", std::max(cfg_.control.sender_priority - 10, 1), -1},
                                      options_.fifo_allowed);
    warnings.insert(warnings.end(), w.begin(), w.end());
    const double seconds = options_.sim_seconds > 0 ? options_.sim_seconds : cfg_.challenge->seconds;
    end_ns_ = now + static_cast<std::int64_t>(seconds * 1e9);
  }
  if (vision_) vision_->thread = std::thread([v = vision_.get()] { v->run(); });
  const std::vector<std::string> thread_warnings = runtime_->start();
  control_fifo_ = runtime_->control_fifo();
  warnings.insert(warnings.end(), thread_warnings.begin(), thread_warnings.end());
  started_ = true;
  next_status_ns_ = now;
  return warnings;
}

bool ControlPc::service() {
  if (!started_) return false;
  rt::CycleReport& r = *report_;
  bool any = false;
  while (runtime_->pop_report(r, report_frame_.get())) {
    any = true;
    ++reported_cycles_;
    if (r.header.stale != 0) ++reported_stale_;
    if (next_table_ != nullptr && r.header.behaviours_generation == next_generation_) {
      // The first report of the reloaded set: none of the set it replaced is left to name, so
      // that set (its table, the robots' old engine states) is freed here, off the RT threads.
      table_ = next_table_;
      next_table_ = nullptr;
      ++reloads_;
      (void)controller_->retired();
      next_status_ns_ = 0;  // `archangel status` says so at once
    }
    (void)report_pub_->publish(r, r.bytes());
    if (recorder_ && recorder_->error().empty()) {
      (void)recorder_->write(r, r.header.frame_attached != 0 ? report_frame_.get() : nullptr);
    }
    if (sim_) {
      for (std::uint8_t k = 0; k < r.header.robot_count; ++k) {
        const auto& d = r.robots[k].decision;
        for (std::uint8_t m = 0; m < d.marked_count; ++m) sim_->world->marked(d.marked[m]);
      }
    }
  }
  if (any) status_.frame_age_ns = r.header.frame_age_ns;
  for (auto& status : grsim_status_) status->poll();  // grSim's robot status (never waits)
  const std::int64_t now = rt::monotonic_ns();
  if (now >= next_status_ns_) {
    next_status_ns_ = now + 1'000'000'000;
    make_status(true);
    (void)status_pub_->publish(status_);
  }
  return !(sim_ && now >= end_ns_);
}

std::uint64_t ControlPc::cycles() const noexcept {
  return controller_ ? controller_->cycles() : 0;
}

bool ControlPc::runs(const behaviours::Table& table) const {
  const behaviours::Table& running = next_table_ != nullptr ? *next_table_ : *table_;
  return &running == &table || behaviours::serialize(running) == behaviours::serialize(table);
}

bool ControlPc::reload(std::unique_ptr<const behaviours::Table> table, std::string& why) {
  if (!started_) {
    why = "the daemon is not running";
    return false;
  }
  if (next_table_ != nullptr) {
    why = "the last reload is not in effect yet";
    return false;
  }
  const behaviours::Table* incoming = table.get();
  std::unique_ptr<rt::BehaviourSwap> swap;
  try {
    swap = behaviour_swap(cfg_, std::move(table));
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  const std::uint32_t generation = controller_->generation();  // before the control thread can swap
  if (!controller_->offer(swap)) {
    why = "the control thread has not taken the last reload yet";
    return false;
  }
  next_table_ = incoming;
  next_generation_ = static_cast<std::uint8_t>(generation + 1);
  return true;
}

void ControlPc::make_status(bool running) {
  StatusReport& s = status_;
  s.sequence++;
  if (recorder_) {
    s.recorder = recorder_->error().empty() ? StatusReport::kRecording : StatusReport::kRecorderStopped;
    s.recorded_cycles = recorder_->cycles();
    s.recorded_frames = recorder_->frames();
    s.recording_missing = recorder_->missing_cycles();
    copy_text(s.recording_path, options_.record_path);
    // The path is said beside it: the reason gets the room (the field holds 95 characters).
    std::string why = recorder_->error();
    if (const auto at = why.find(" " + options_.record_path); at != std::string::npos && !options_.record_path.empty()) {
      why.erase(at, options_.record_path.size() + 1);
    }
    copy_text(s.recorder_stopped, why);
  }
  s.time_ns = rt::monotonic_ns();
  s.running = running ? 1 : 0;
  s.control_fifo = control_fifo_ ? 1 : 0;
  const rt::LoopStats& ls = runtime_->control_stats();
  s.cycles = ls.cycles.load(std::memory_order_relaxed);
  s.stale_cycles = controller_->stale_cycles();
  s.standing_ms = static_cast<std::uint32_t>(
      std::min<std::int64_t>(standstill_.standing_ns(s.time_ns) / 1'000'000, std::numeric_limits<std::uint32_t>::max()));
  s.future_frames = controller_->future_frames();
  s.implausible_objects = controller_->implausible_objects();
  s.deadline_misses = ls.deadline_misses.load(std::memory_order_relaxed);
  s.overruns = ls.overruns.load(std::memory_order_relaxed);
  const auto w = ls.wakeup.summary();
  const auto t = ls.runtime.summary();
  s.wakeup_p50_ns = w.p50_ns;
  s.wakeup_p99_ns = w.p99_ns;
  s.wakeup_max_ns = w.max_ns;
  s.run_p50_ns = t.p50_ns;
  s.run_p99_ns = t.p99_ns;
  s.run_max_ns = t.max_ns;
  if (vision_) {
    s.vision_frames = vision_->publisher.bytes().published();
    s.vision_packets = vision_->packets.load(std::memory_order_relaxed);
    s.vision_malformed = vision_->malformed.load(std::memory_order_relaxed);
    s.vision_oversized = vision_->oversized.load(std::memory_order_relaxed);
    const VisionNow now = vision_now();
    s.vision_foreign = now.foreign;
    s.vision_sender = vision_->sender.load(std::memory_order_relaxed);
    s.vision_other_sender = now.other_sender;
    s.vision_sender_configured = vision_->sender_configured ? 1 : 0;
    s.vision_cameras = now.cameras;
    s.vision_cameras_silent = now.cameras_silent;
    const FarCameras far = far_cameras(now.camera_offsets);
    s.vision_cameras_far = far.mask;
    s.vision_camera_far_mm = far.worst_mm;
    s.vision_camera_silent_ms = static_cast<std::uint16_t>(cfg_.vision.camera_silent_us / 1000);
    s.vision_unpublished = vision_->publisher.bytes().failed();
  } else if (sim_) {
    s.vision_frames = sim_->publisher.bytes().published();
    s.vision_unpublished = sim_->publisher.bytes().failed();
  } else if (vision_process_sub_) {  // what the vision process says it hears, or nothing
    take_vision_process(s.time_ns);
    const VisionProcessStatus* v = live_vision_process();
    const VisionProcessStatus none{};
    const VisionProcessStatus& p = v != nullptr ? *v : none;
    s.vision_process_pid = v != nullptr ? v->pid : 0;
    s.vision_frames = p.frames;
    s.vision_packets = p.packets;
    s.vision_malformed = p.malformed;
    s.vision_oversized = p.oversized;
    s.vision_foreign = p.foreign;
    s.vision_sender = p.sender;
    s.vision_other_sender = p.other_sender;
    s.vision_sender_configured = p.sender_configured;
    s.vision_cameras = p.cameras;
    s.vision_cameras_silent = p.cameras_silent;
    s.vision_cameras_far = p.cameras_far;
    s.vision_camera_far_mm = p.camera_far_mm;
    s.vision_camera_silent_ms = p.camera_silent_ms;  // the vision process's, which said which are silent
    s.vision_unpublished = p.unpublished;
  }
  s.vision_wrong_size = source_->wrong_size();
  s.reports_published = report_pub_->bytes().published();
  s.reports_dropped = runtime_->reports_dropped();
  s.behaviours_hash = table_->source_hash;
  s.behaviours = static_cast<std::uint32_t>(table_->behaviours.size());
  s.reloads = reloads_;
  // Per robot: what the newest cycle report says it does, and its sender's counters.
  const rt::CycleReport& r = *report_;
  for (std::size_t i = 0; i < cfg_.robots.size(); ++i) {
    auto& out = s.robots[i];
    if (i < r.header.robot_count) {
      const auto& d = r.robots[i].decision;
      std::string path;
      for (std::uint8_t k = 0; k < d.path_length && k < d.path.size(); ++k) {
        if (!path.empty()) path += "/";
        path += table_->behaviour_name(d.path[k]);
        if (d.state[k] != behaviours::kNoIndex) path += ":" + std::string(table_->state_name(d.state[k]));
      }
      if (r.robots[i].stopped != 0) path = "(safe stop: no fresh frame)";
      copy_text(out.behaviour, path);
      out.vx = r.robots[i].command.vx;
      out.vy = r.robots[i].command.vy;
      out.omega = r.robots[i].command.omega;
      out.kind = static_cast<std::uint8_t>(r.robots[i].command.kind);
    }
    if (i < controller_->robot_count()) out.replans = controller_->robot(i).replans.load(std::memory_order_relaxed);
    if (const rt::SenderStats* st = sender_stats(i); st != nullptr) {
      out.writes = st->writes.load(std::memory_order_relaxed);
      out.failed = st->failed.load(std::memory_order_relaxed);
      out.would_block = at_most_u32(st->would_block.load(std::memory_order_relaxed));
      out.keep_alives = at_most_u32(st->keep_alives.load(std::memory_order_relaxed));
      out.starvation_stops = at_most_u32(st->starvation_stops.load(std::memory_order_relaxed));
    }
    out.link_ok = 1;
    if (!transports_.empty()) {
      out.link_ok = transports_[i]->error().empty() ? 1 : 0;
      out.stale_discards = at_most_u32(transports_[i]->stale_discards());
      const LinkAnswers a = transports_[i]->answers();
      out.link_answers = a.answers_back ? 1 : 0;
      out.ball_contact = static_cast<std::uint8_t>(a.ball_contact);
      out.answers = at_most_u32(a.answers);
      out.answer_errors = at_most_u32(a.errors);
    }
    if (const GrSimStatusReceiver::Robot* g = grsim_status_of(i); g != nullptr) {
      out.link_answers = 1;
      out.answers = at_most_u32(g->messages);
      out.answer_errors = 0;
      out.ball_contact = static_cast<std::uint8_t>(!g->said ? BallContact::unknown
                                                   : g->infrared ? BallContact::yes
                                                                 : BallContact::no);
    }
  }
}

void ControlPc::open_grsim_status(const config::SystemConfig& cfg) {
  robot_status_.assign(cfg.robots.size(), -1);
  for (std::size_t i = 0; i < cfg.robots.size(); ++i) {
    const std::uint16_t port = grsim_status_port(cfg.robots[i]);
    if (port == 0) continue;
    for (std::size_t k = 0; k < i && robot_status_[i] < 0; ++k) {  // a team's robots share one
      if (robot_status_[k] >= 0 && grsim_status_port(cfg.robots[k]) == port &&
          cfg.robots[k].link.address == cfg.robots[i].link.address) {
        robot_status_[i] = robot_status_[k];
      }
    }
    if (robot_status_[i] >= 0) continue;
    try {
      grsim_status_.push_back(std::make_unique<GrSimStatusReceiver>(port, cfg.robots[i].link.address));
      robot_status_[i] = static_cast<int>(grsim_status_.size() - 1);
    } catch (const std::exception& e) {
      link_errors_.push_back("robot '" + cfg.robots[i].name + "': grSim's robot status is not read (" + e.what() +
                             "): its ball contact and kicks are not shown (<link status_port>)");
    }
  }
}

const rt::SenderStats* ControlPc::sender_stats(std::size_t robot) const noexcept {
  for (const auto& sender : runtime_->senders()) {
    for (std::size_t k = 0; k < sender->robot_count(); ++k) {
      if (sender->robot(k) == robot) return &sender->stats(k);
    }
  }
  return nullptr;
}

std::vector<std::string> ControlPc::link_news() {
  std::vector<std::string> out;
  if (!started_) return out;
  const std::int64_t now = rt::monotonic_ns();
  for (auto& status : grsim_status_) {
    if (const std::string news = status->take_news(); !news.empty()) {
      out.push_back("warning: grSim's robot status on UDP port " + std::to_string(status->port()) + ": " + news);
    }
  }
  for (std::size_t i = 0; i < transports_.size(); ++i) {
    LinkTransport& link = *transports_[i];
    const auto robot = [&] { return "robot '" + cfg_.robots[i].name + "' (" + link.describe() + ")"; };
    if (std::string news = link.take_news(); !news.empty()) {
      auto& said = said_news_[i];
      if (said.size() < kSaidPerLink && std::find(said.begin(), said.end(), news) == said.end()) {
        out.push_back("warning: " + robot() + ": the simulator answers: " + news);
        said.push_back(std::move(news));
      }
    }
    SaidDiscards& discards = said_discards_[i];
    if (const std::uint64_t n = link.stale_discards(); n != discards.count && now >= discards.next_ns) {
      const std::string times = n == 1 ? std::string("the first time") : std::to_string(n) + " times so far";
      out.push_back("warning: " + robot() +
                    ": the far end does not read what is sent (a bridge whose firmware hangs, a USB device that does "
                    "not drain): the tty's buffer filled, and the commands waiting in it were discarded so that it "
                    "gets the newest when it reads again (" + times + ")");
      discards = {n, now + 10'000'000'000LL};
    }
    const LinkAnswers a = link.answers();
    const rt::SenderStats* st = sender_stats(i);
    if (!a.answers_back || st == nullptr) continue;
    AnswerWatch& watch = answer_watches_[i];
    switch (watch.update(st->writes.load(std::memory_order_relaxed), a.answers, now)) {
      case AnswerWatch::Change::silent:
        out.push_back("warning: " + robot() + ": no answer from the simulator to " + std::to_string(watch.unanswered()) +
                      " commands in " + rt::format_ns(watch.quiet_ns()) +
                      " (grSim and the ER-Force simulator answer every one): is it running, at that address and port?" +
                      (a.foreign > 0 ? " " + std::to_string(a.foreign) +
                                           " datagrams came from another address or port, and were dropped"
                                     : ""));
        break;
      case AnswerWatch::Change::answers:
        out.push_back(robot() + ": the simulator answers again, after " + rt::format_ns(watch.quiet_ns()));
        break;
      case AnswerWatch::Change::none:
        break;
    }
  }
  return out;
}

AnswerWatch::Change AnswerWatch::update(std::uint64_t writes, std::uint64_t answers, std::int64_t now_ns) noexcept {
  if (!started_) {
    started_ = true;
    answers_ = answers;
    writes_at_answer_ = writes;
    return Change::none;
  }
  if (answers != answers_) {
    answers_ = answers;
    writes_at_answer_ = writes;
    const bool was_said = said_;
    said_ = false;
    if (was_said) quiet_ns_ = now_ns - unanswered_ns_;
    waiting_ = false;
    return was_said ? Change::answers : Change::none;
  }
  if (writes == writes_at_answer_) return Change::none;
  if (!waiting_) {  // the first write not answered
    waiting_ = true;
    unanswered_ns_ = now_ns;
  }
  if (!said_ && now_ns - unanswered_ns_ >= say_after_ns_) {
    said_ = true;
    unanswered_ = writes - writes_at_answer_;
    quiet_ns_ = now_ns - unanswered_ns_;
    return Change::silent;
  }
  return Change::none;
}

const GrSimStatusReceiver::Robot* ControlPc::grsim_status_of(std::size_t robot) const noexcept {
  if (robot >= robot_status_.size() || robot_status_[robot] < 0) return nullptr;
  const auto& receiver = *grsim_status_[static_cast<std::size_t>(robot_status_[robot])];
  return &receiver.robot(cfg_.robots[robot].id);
}

void ControlPc::stop() {
  if (!started_) return;
  runtime_->stop_and_join();  // control thread, then the senders write every robot's stop
  if (vision_) {
    vision_->stop.store(true, std::memory_order_release);
    if (vision_->thread.joinable()) vision_->thread.join();
  }
  if (sim_) {
    sim_->world->stop();
    sim_->score.seconds = sim_->world->seconds();
    sim_->score.cycles = controller_->cycles();
    sim_->score.stale_cycles = controller_->stale_cycles();
  }
  (void)service();  // the last reports
  if (recorder_) (void)recorder_->close();
  make_status(false);
  (void)status_pub_->publish(status_);
  started_ = false;
}

std::string ControlPc::summary() const {
  std::string out;
  out += "configuration: " + options_.config_name + " (" + std::to_string(cfg_.files.size()) + " files), " +
         std::to_string(table_->behaviours.size()) + " behaviours\n";
  out += std::string("shared memory: iceoryx, ") +
         (cfg_.shm.roudi == config::RouDiMode::external ? "the running RouDi (iox-roudi)" : "RouDi in this process") +
         ", app '" + cfg_.shm.app_name + "'\n";
  switch (cfg_.vision.source) {
    case config::VisionSource::udp:
      out += "vision: thread receiving SSL-Vision on " + vision_->receiver.describe() + ", scale " +
             (cfg_.vision.scale == 0 ? std::string("fitted") : number(cfg_.vision.scale)) +
             (cfg_.vision.flip ? ", flipped" : "") + ", from " +
             (cfg_.vision.sender.empty() ? std::string("the first sender heard") : cfg_.vision.sender + " only") +
             " -> shared memory\n";
      break;
    case config::VisionSource::shm:
      out += "vision: from shared memory (another process publishes, e.g. `archangel vision`)\n";
      break;
    case config::VisionSource::sim:
      out += "vision: field simulator (" + cfg_.challenge->name + ", seed " + std::to_string(cfg_.simulation.seed) +
             ", " + std::to_string(cfg_.simulation.vision_hz) + " Hz) -> shared memory\n";
      break;
  }
  const auto fifo = [&](int prio) {
    return options_.fifo_allowed ? "SCHED_FIFO " + std::to_string(prio) : std::string("SCHED_OTHER (best effort)");
  };
  std::string cpu = cfg_.control.cpu < 0 ? std::string("any") : std::to_string(cfg_.control.cpu);
  if (const auto problem = cfg_.control.cpu < 0 ? std::nullopt : rt::cpu_unusable(cfg_.control.cpu)) {
    cpu += " (" + problem->label + ": any)";
  }
  out += "machine: " + rt::describe_machine(rt::read_machine(cfg_.control.cpu), cfg_.control.cpu) + "\n";
  out += "control thread: " + fifo(cfg_.control.priority) + ", cpu " + cpu + ", period " +
         us(static_cast<std::int64_t>(cfg_.control.period_us) * 1000) + ", vision timeout " +
         us(static_cast<std::int64_t>(cfg_.control.vision_timeout_us) * 1000) + "\n";
  const int sender_prio = std::min(cfg_.control.sender_priority, std::max(cfg_.control.priority - 1, 1));
  for (const auto& s : runtime_->senders()) {
    out += "sender " + s->name() + ": " + fifo(sender_prio) + ", every " + us(s->interval_ns()) + ":";
    for (std::size_t k = 0; k < s->robot_count(); ++k) {
      const std::size_t i = s->robot(k);
      out += std::string(k == 0 ? " " : ", ") + cfg_.robots[i].name + " (" +
             (cfg_.robots[i].team == shm::Team::blue ? "blue " : "yellow ") + std::to_string(cfg_.robots[i].id) + ", " +
             cfg_.robots[i].kind + ", root " + cfg_.robots[i].root + ") -> " + status_.robots[i].link.data();
    }
    out += "\n";
  }
  for (std::size_t r = 0; r < grsim_status_.size(); ++r) {
    out += "grSim robot status: UDP port " + std::to_string(grsim_status_[r]->port()) + " for";
    for (std::size_t i = 0; i < robot_status_.size(); ++i) {
      if (robot_status_[i] == static_cast<int>(r)) out += " " + cfg_.robots[i].name;
    }
    out += "\n";
  }
  if (recorder_) {
    out += "recording: every control cycle into " + options_.record_path + " (`archangel replay` checks it)";
    if (options_.record_max_bytes != 0) {
      out += ", " + std::string(options_.record_directory.empty() ? "at most " : "the recordings in " +
                                                                                  options_.record_directory + " within ") +
             std::to_string(options_.record_max_bytes / 1'000'000) + " MB (the oldest deleted first)";
    }
    out += "\n";
  }
  out += "status: `archangel status` (topic " + std::string(kStatusTopic.service) + "/" + kStatusTopic.instance + "/" +
         kStatusTopic.event + ")\n";
  return out;
}

std::string ControlPc::vision_warning() const {
  if (!vision_) return {};
  const std::uint64_t foreign = vision_->foreign.load(std::memory_order_acquire);
  return describe_foreign(foreign, vision_->other_sender.load(std::memory_order_relaxed),
                          vision_->sender.load(std::memory_order_relaxed), vision_->sender_configured);
}

ControlPc::VisionNow ControlPc::vision_now() const noexcept {
  if (!vision_) return {};
  VisionNow v;
  v.foreign = vision_->foreign.load(std::memory_order_acquire);
  v.other_sender = vision_->other_sender.load(std::memory_order_relaxed);
  v.cameras = vision_->cameras.load(std::memory_order_relaxed);
  v.cameras_silent = vision_->cameras_silent.load(std::memory_order_relaxed);
  v.doubled_seen = vision_->doubled_seen.load(std::memory_order_acquire);
  for (unsigned b = 0; b < DoubledViews::kObjects; ++b) {
    if (((v.doubled_seen >> b) & 1U) != 0) v.doubled_apart_mm[b] = vision_->doubled_apart_mm[b].load(std::memory_order_relaxed);
  }
  v.camera_offsets = vision_->camera_offsets();
  v.geometry.updates = vision_->geometry_updates.load(std::memory_order_acquire);
  v.geometry.valid = v.geometry.updates != 0;
  v.geometry.field_length = vision_->field_length.load(std::memory_order_relaxed);
  v.geometry.field_width = vision_->field_width.load(std::memory_order_relaxed);
  return v;
}

void ControlPc::take_vision_process(std::int64_t now_ns) noexcept {
  if (!vision_process_sub_) return;
  VisionProcessStatus v;
  if (const auto n = vision_process_sub_->bytes().take_latest(&v, sizeof v); n != 0 && check_vision_status(v, n).empty()) {
    vision_process_ = v;
    vision_process_taken_ = true;
  }
  const bool live = vision_process_taken_ && vision_process_.running != 0 &&
                    now_ns - vision_process_.time_ns < VisionProcessStatus::kLiveNs;
  // A vision process that starts, stops or is another is in `archangel status` at once, not at
  // the next second's status.
  if (live != vision_process_live_ || (live && vision_process_.pid != vision_process_pid_)) next_status_ns_ = 0;
  vision_process_live_ = live;
  vision_process_pid_ = live ? vision_process_.pid : 0;
}

ControlPc::VisionCounts ControlPc::vision_counts() const noexcept {
  if (const VisionProcessStatus* v = live_vision_process(); v != nullptr) {
    return counts_of(*v);
  }
  if (!vision_) return {};
  VisionCounts c;
  c.packets = vision_->packets.load(std::memory_order_relaxed);
  c.bad = vision_->malformed.load(std::memory_order_relaxed) + vision_->oversized.load(std::memory_order_relaxed);
  c.foreign = vision_->foreign.load(std::memory_order_relaxed);
  c.unpublished = vision_->publisher.bytes().failed();
  c.unfitted = vision_->unfitted.load(std::memory_order_relaxed);
  return c;
}

std::string ControlPc::standstill_news(const std::function<RouDiNow()>& roudi) {
  if (!started_) return {};
  const std::int64_t now = rt::monotonic_ns();
  take_vision_process(now);
  const auto change = standstill_.update(reported_cycles_, reported_stale_, now);
  if (standstill_.fresh()) at_fresh_ = vision_counts();
  switch (change) {
    case StandstillWatch::Change::stopped:
      return "warning: every robot stands: no fresh world frame " +
             (standstill_.ever_fresh() ? "for " + rt::format_ns(standstill_.stood_ns())
                                       : "in the " + rt::format_ns(standstill_.stood_ns()) + " since the start") +
             ": " + why_no_fresh_frame(roudi ? roudi() : RouDiNow::answers);
    case StandstillWatch::Change::driving:
      return "vision: fresh world frames again after " + rt::format_ns(standstill_.stood_ns()) + ": the robots drive";
    case StandstillWatch::Change::none:
      break;
  }
  return {};
}

std::string ControlPc::why_no_fresh_frame(RouDiNow roudi) const {
  const std::string timeout = rt::format_ns(static_cast<std::int64_t>(cfg_.control.vision_timeout_us) * 1000);
  const std::int64_t age = status_.frame_age_ns;  // of the newest cycle report
  const std::string newest = age < 0 ? std::string("no frame has reached the control thread")
                                     : "the newest frame is " + rt::format_ns(age) + " old (the vision timeout is " +
                                           timeout + ")";
  if (vision_) {
    const VisionNow cams = vision_now();
    const std::string why =
        why_from_heard({vision_->receiver.describe(), vision_counts(), at_fresh_, cams.cameras, cams.cameras_silent,
                        cfg_.vision.camera_silent_us / 1000, vision_warning(), describe_nothing_heard(cfg_.vision)},
                       standstill_.ever_fresh());
    return why.empty() ? newest : why;
  }
  if (sim_) return "the field simulator published no frame in time: " + newest;
  // From another process: through RouDi, which a vision process (re)started since cannot get past.
  if (roudi == RouDiNow::gone) {
    return newest + ", and RouDi stopped answering (/tmp/roudi): a vision process that stopped cannot start "
                    "again until RouDi runs; start RouDi (the iox-roudi service), then the vision process; this "
                    "daemon then ends by itself (exit 1) to be started again on the new RouDi";
  }
  if (roudi == RouDiNow::replaced) {
    return newest + ", and a new RouDi runs, which this daemon cannot join (iceoryx cannot reconnect): a vision "
                    "process started on it publishes there";
  }
  if (const std::uint64_t wrong = source_->wrong_size(); wrong > 0) {
    return "the world frames in shared memory are not of this build's size (" + std::to_string(wrong) +
           " refused): the vision process is of another version; run this build's `archangel vision`";
  }
  if (const std::uint64_t future = controller_->future_frames(); future > 0 && age < 0) {
    return "the world frames in shared memory are dated ahead of this machine's clock (" + std::to_string(future) +
           " refused)";
  }
  // What the vision process says it hears (since the last fresh frame, if it ran then).
  if (const VisionProcessStatus* v = live_vision_process(); v != nullptr) {
    const std::string why = why_from_heard(heard_from(*v, at_fresh_), standstill_.ever_fresh() && at_fresh_.pid == v->pid);
    const std::string process = "the vision process (pid " + std::to_string(v->pid) + ")";
    if (!why.empty()) return process + " runs: " + why;
    return newest + ", though " + process + " hears SSL-Vision with detections and publishes (" +
           std::to_string(v->frames) + " frames so far)";
  }
  if (age < 0) {
    return "no world frame has been published in shared memory: start the vision process (`archangel vision "
           "--config FILE`, or the service that runs it) on this RouDi";
  }
  return newest + ": the process that published world frames (`archangel vision`) has stopped, or its camera has";
}

std::string ControlPc::statistics() const {
  std::string out = runtime_->summary();
  if (vision_) {
    out += "vision: " + std::to_string(vision_->publisher.bytes().published()) + " frames from " +
           std::to_string(vision_->packets.load()) + " packets, " + std::to_string(vision_->malformed.load()) +
           " malformed, " + std::to_string(vision_->oversized.load()) + " oversized; sender " +
           describe_sender(vision_->sender.load(), vision_->sender_configured) + "\n";
    if (const std::string foreign = vision_warning(); !foreign.empty()) out += "vision: " + foreign + "\n";
    out += "vision: cameras " + camera_list(vision_->cameras.load()) + "\n";
    if (const std::string offsets = describe_camera_offsets(vision_->camera_offsets()); !offsets.empty()) {
      out += "vision: cameras' offsets " + offsets + "\n";
    }
  }
  if (vision_process_taken_) {  // <vision source="shm">: what the vision process said last
    out += "vision: as last said, " + describe_vision_process(vision_process_) + "\n";
  }
  const std::uint64_t unpublished = vision_ ? vision_->publisher.bytes().failed()
                                    : sim_    ? sim_->publisher.bytes().failed()
                                              : 0;
  if (unpublished > 0) {
    out += "vision: " + std::to_string(unpublished) + " frames not published (no shared-memory chunk)\n";
  }
  if (source_->wrong_size() > 0) {
    out += "vision: " + std::to_string(source_->wrong_size()) + " frames refused: not of this build's size (" +
           std::to_string(sizeof(shm::WorldFrame)) + " bytes; a vision process of another version)\n";
  }
  if (sim_) out += "simulation: " + sim_->score.summary() + "\n";
  if (reloads_ > 0) {
    out += "behaviours: reloaded " + std::to_string(reloads_) + (reloads_ == 1 ? " time" : " times") +
           ", running source hash " + behaviours::hex64(table_->source_hash) + " (" + std::to_string(table_->behaviours.size()) + " behaviours)\n";
  }
  if (recorder_) {
    out += "recording: " + recorder_->kept();
    if (recorder_->missing_cycles() > 0) {
      out += ", " + std::to_string(recorder_->missing_cycles()) +
             " cycles missing (the telemetry ring was full: replay stops at the first gap)";
    }
    out += recorder_->error().empty() ? "\n" : "; stopped: " + recorder_->error() + "\n";
  }
  for (const auto& status : grsim_status_) {
    if (status->malformed() > 0 || status->foreign() > 0) {
      out += "grSim robot status on UDP port " + std::to_string(status->port()) + ": " +
             std::to_string(status->datagrams()) + " datagrams from grSim, " + std::to_string(status->malformed()) +
             " of them malformed; " + std::to_string(status->foreign()) + " from another sender dropped\n";
    }
  }
  for (std::size_t i = 0; i < transports_.size(); ++i) {
    const LinkTransport* link = transports_[i].get();
    if (link->failures() > 0) {
      out += "robot '" + cfg_.robots[i].name + "': " + std::to_string(link->failures()) + " failed writes on " +
             link->describe() + (link->error().empty() ? "" : " (" + link->error() + ")") + "\n";
    }
    if (const std::uint64_t n = link->stale_discards(); n > 0) {
      out += "robot '" + cfg_.robots[i].name + "': " + count(n, "time", "times") + " the far end of " +
             link->describe() +
             " did not read until the tty's buffer was full: the commands waiting there were discarded\n";
    }
    if (const GrSimStatusReceiver::Robot* g = grsim_status_of(i); g != nullptr) {
      out += "robot '" + cfg_.robots[i].name + "': grSim said its status " + std::to_string(g->messages) +
             " times on UDP port " + std::to_string(grsim_status_[static_cast<std::size_t>(robot_status_[i])]->port()) +
             " (flat kicks " + std::to_string(g->flat_kicks) + ", chips " + std::to_string(g->chip_kicks) +
             (g->said ? std::string("; ball contact ") + (g->infrared ? "yes" : "no") + " last" : "") + ")\n";
    }
    if (const LinkAnswers a = link->answers(); a.answers_back) {
      out += "robot '" + cfg_.robots[i].name + "': " + std::to_string(a.answers) + " answers from the simulator on " +
             link->describe() + ", " + std::to_string(a.errors) + " errors, " + std::to_string(a.malformed) +
             " malformed" + (a.foreign > 0 ? ", " + std::to_string(a.foreign) + " datagrams from elsewhere dropped" : "") +
             "\n";
    }
  }
  return out;
}

StandstillWatch::Change StandstillWatch::update(std::uint64_t cycles, std::uint64_t stale_cycles,
                                                std::int64_t now_ns) noexcept {
  if (!started_) {
    started_ = true;
    cycles_ = cycles;
    stale_ = stale_cycles;
    fresh_ns_ = now_ns;
    return Change::none;
  }
  const bool fresh = cycles - cycles_ > stale_cycles - stale_;  // a cycle since the last update had a frame
  const bool ran = cycles != cycles_;
  cycles_ = cycles;
  stale_ = stale_cycles;
  fresh_ = fresh;
  if (ran) stale_seen_ = !fresh;
  if (fresh) {
    ever_fresh_ = true;
    const bool was_said = said_;
    said_ = false;
    if (was_said) stood_ns_ = now_ns - fresh_ns_;
    fresh_ns_ = now_ns;
    return was_said ? Change::driving : Change::none;
  }
  if (ran && !said_ && now_ns - fresh_ns_ >= say_after_ns_) {
    said_ = true;
    stood_ns_ = now_ns - fresh_ns_;
    return Change::stopped;
  }
  return Change::none;
}

}  // namespace archangel::drivers
