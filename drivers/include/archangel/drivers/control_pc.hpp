#pragma once
// The control-PC daemon (`archangel run`), assembled from the configuration (DESIGN.md data flow):
//
//   world frames --iceoryx WorldFrame topic--> ShmVisionSource --> control thread (SCHED_FIFO)
//        ^                                                             |  CommandQueue per robot
//        |  <vision source="udp">: a vision thread of the daemon      v
//        |  <vision source="shm">: another process (archangel vision)  sender threads --> links
//        |  <vision source="sim">: the field simulator as the world    (grSim, serial, LIRC, RCX, sim)
//   cycle reports --RecordRing--> service thread --iceoryx CycleReport + Status topics--> archangel status
//                                                \--> recording of every cycle (--record)
//   what it runs (DaemonInfo, at start-up) --iceoryx Daemon topic, kept for late subscribers--> status, record
//
// The control thread always takes its frames from shared memory, whichever process made them, so
// the same daemon runs against a camera, grSim or the simulator. A link whose device is missing
// is reported at start and retried; its robot is not driven, the others are.
//
// Threading: construct, start(), service() and stop() on one non-RT thread (the daemon's main
// thread); service() publishes what the RT threads produced.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/links.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <archangel/rt/ports.hpp>
#include <archangel/rt/runtime.hpp>
#include <archangel/rt/telemetry.hpp>
#include <archangel/shm/middleware.hpp>

namespace archangel::drivers {

class LinkTransport;

inline constexpr shm::Topic kStatusTopic{"archangel", "control", "status"};

// The daemon's statistics, published once a second (and at stop) on kStatusTopic; a subscriber
// that connects late gets the newest one at once. Fixed size, no pointers. Another process reads
// it (drivers/status.hpp checks it first): a change of its layout raises kVersion.
struct StatusReport {
  static constexpr std::size_t kName = 32;
  static constexpr std::size_t kText = 64;
  static constexpr std::uint32_t kMagic = 0x54534141;  // "AAST" in memory
  // 2: the behaviours running and their reloads; 3: the recorder; 4: the vision sender; 5: standing_ms;
  // 6: vision_process_pid; 7: vision_camera_silent_ms; 8: what the robots' links answer;
  // 9: vision_cameras_far; 10: a robot's stale_discards (its would_block at most UINT32_MAX)
  static constexpr std::uint32_t kVersion = 10;
  std::uint32_t magic = kMagic;
  std::uint32_t version = kVersion;
  std::uint64_t sequence = 0;
  std::int64_t time_ns = 0;        // CLOCK_MONOTONIC when made
  std::int64_t started_ns = 0;
  std::int32_t pid = 0;
  std::uint8_t running = 1;        // 0: the last report, the daemon is stopping
  std::uint8_t control_fifo = 0;   // the control thread runs SCHED_FIFO
  std::uint8_t robot_count = 0;
  std::uint8_t vision_source = 0;  // config::VisionSource
  std::uint64_t cycles = 0;
  std::uint64_t stale_cycles = 0;  // safe stops for want of a fresh frame
  std::uint64_t deadline_misses = 0;
  std::uint64_t overruns = 0;
  std::int64_t wakeup_p50_ns = 0, wakeup_p99_ns = 0, wakeup_max_ns = 0;
  std::int64_t run_p50_ns = 0, run_p99_ns = 0, run_max_ns = 0;
  std::int64_t frame_age_ns = -1;  // of the newest cycle report
  std::uint64_t vision_frames = 0, vision_packets = 0, vision_malformed = 0, vision_oversized = 0;
  std::uint64_t future_frames = 0;        // frames refused for a capture time ahead of the cycle
  std::uint64_t implausible_objects = 0;  // found objects taken as not seen (non-finite or absurd numbers)
  std::uint64_t vision_unpublished = 0;   // frames that found no shared-memory chunk (RouDi's pools used up)
  std::uint64_t vision_wrong_size = 0;    // frames of another size than this build's (another version), dropped
  std::uint64_t vision_foreign = 0;       // datagrams from another vision sender than the one used, dropped
  std::uint32_t vision_sender = 0;        // IPv4 (host order) the frames come from, 0: none yet
  std::uint32_t vision_other_sender = 0;  // the latest other sender, with vision_foreign
  std::uint8_t vision_sender_configured = 0;  // vision_sender is <vision sender=> (else the first heard)
  std::uint8_t reserved_vision = 0;
  std::uint16_t vision_camera_silent_ms = 0;  // what makes a camera silent (<vision camera_silent_ms>)
  std::uint32_t vision_cameras = 0;         // bit per camera id (< 32) that has sent a detection
  std::uint32_t vision_cameras_silent = 0;  // of them, those that sent none for vision_camera_silent_ms
  // How long every robot has stood for want of a fresh frame, as the main thread last saw it (since
  // the last fresh one, or the start; ms, at most UINT32_MAX); 0: the robots drive.
  std::uint32_t standing_ms = 0;
  std::uint64_t reports_published = 0, reports_dropped = 0;
  std::uint64_t behaviours_hash = 0;  // source hash of the behaviour set the newest reports ran
  std::uint32_t behaviours = 0;       // its behaviours
  std::uint32_t reloads = 0;          // SIGHUP reloads in effect so far
  // The flight recorder (`run --record`): where it writes and what it has written.
  enum Recorder : std::uint8_t { kNotRecording = 0, kRecording = 1, kRecorderStopped = 2 };
  std::uint8_t recorder = kNotRecording;
  std::uint8_t reserved[3] = {};
  // <vision source="shm">: the pid of the `archangel vision` whose status the vision_* counters,
  // sender and cameras are (its own, published on kVisionStatusTopic); 0: none runs that says.
  std::int32_t vision_process_pid = 0;
  std::uint64_t recorded_cycles = 0, recorded_frames = 0, recording_missing = 0;  // missing: the ring was full
  std::array<char, 120> recording_path{};   // cut to fit
  std::array<char, 88> recorder_stopped{};  // kRecorderStopped: why (cut to fit)
  // The cameras whose calibration is over kFarCameraOffsetMm off the cameras' mean, as the filter
  // has learnt it (far_cameras(); a bit per camera id), and the largest of their offsets, mm.
  std::uint32_t vision_cameras_far = 0;
  float vision_camera_far_mm = 0;
  struct Robot {
    std::array<char, kName> name{};
    std::array<char, kText> link{};
    std::array<char, kText> behaviour{};  // active path, root first ("a/b/c:state")
    float vx = 0, vy = 0, omega = 0;      // last command
    std::uint8_t kind = 0;                // shm::CommandKind of the last command
    std::uint8_t link_ok = 1;             // 0: its device failed or is missing
    std::uint8_t link_answers = 0;        // 1: its link reads what the far end answers (LinkAnswers)
    std::uint8_t ball_contact = 0;        // BallContact: the newest feedback of the far end
    std::uint64_t writes = 0, failed = 0;
    std::uint32_t would_block = 0;  // at most UINT32_MAX
    // Serial bridge: the times a write found the tty's buffer full (the far end does not read) and
    // discarded the commands it held (LinkTransport::stale_discards), at most UINT32_MAX.
    std::uint32_t stale_discards = 0;
    std::uint32_t keep_alives = 0, starvation_stops = 0;  // at most UINT32_MAX
    std::uint32_t answers = 0, answer_errors = 0;  // LinkAnswers' answers and errors, at most UINT32_MAX
    std::uint64_t replans = 0;  // its path planner's grid searches so far
  };
  std::array<Robot, capacity::kRobotClients> robots{};
};
static_assert(sizeof(StatusReport) + shm::kLoanPadding <= shm::kSmallChunkBytes,
              "the status travels in RouDi's small chunks");
static_assert(sizeof(StatusReport) == 4088, "the status's layout changed: raise StatusReport::kVersion and this size");

inline constexpr shm::Topic kDaemonTopic{"archangel", "control", "daemon"};

// What the daemon runs, published once at start-up on kDaemonTopic and kept for subscribers that
// connect later: `archangel record` names the daemon's configuration in its recording (which replay
// then runs), `archangel status` shows it. Fixed size, no pointers; checked by check_daemon_info.
struct DaemonInfo {
  static constexpr std::uint32_t kMagic = 0x44414141;  // "AAAD" in memory
  static constexpr std::uint32_t kVersion = 2;  // 2: the pid namespace
  std::uint32_t magic = kMagic;
  std::uint32_t version = kVersion;
  std::int32_t pid = 0;
  std::uint8_t configuration_cut = 0;  // its path did not fit: configuration is empty
  std::uint8_t reserved[3] = {};
  std::uint64_t configuration_hash = 0;    // config::SystemConfig::source_hash; 0 with no file
  std::uint64_t pid_namespace = 0;         // the namespace `pid` is in (pid_namespace()), 0: unknown
  std::array<char, 32> archangel{};        // the daemon's version (ARCHANGEL_VERSION)
  std::array<char, 2048> configuration{};  // its configuration file (origin_path), "" when none
};
static_assert(sizeof(DaemonInfo) + shm::kLoanPadding <= shm::kSmallChunkBytes,
              "the daemon's information travels in RouDi's small chunks");
static_assert(sizeof(DaemonInfo) == 2112, "the layout changed: raise DaemonInfo::kVersion and this size");

// This process's pid namespace (the inode of /proc/self/ns/pid), 0 when it cannot be told. A pid
// means the same process to two processes only when they are in one namespace.
[[nodiscard]] std::uint64_t pid_namespace() noexcept;
// Whether the daemon `d` describes is known to be gone (killed, crashed: its pid is not there, or
// a zombie), as seen from this process: only asked in the daemon's own pid namespace; false else.
// RouDi removes a dead process's topics only once it misses its keep-alives, so what the daemon
// published (its information, its last status) can still arrive for a second or two after.
[[nodiscard]] bool daemon_gone(const DaemonInfo& d);

// What on this RouDi would mix with a process about to publish there: another daemon (its status,
// cycle reports and, with its own vision, world frames; found by its kDaemonTopic) and, when this
// process publishes world frames itself (a daemon with <vision source="udp|sim">, `archangel
// vision`), another publisher of world frames: a controller takes the newest frame of any of them.
// "" when there is none, else what is there and what to do. A daemon whose process has gone, or a
// publisher of frames that goes from the registry within 2.5 s (one that died: RouDi had not
// cleaned up after it yet), does not count. Start-up only: it waits for RouDi's registry, and
// takes up to 2.5 s more to refuse a publisher of frames. With a RouDi in this process (new:
// nothing else is there yet) always "".
[[nodiscard]] std::string shared_memory_conflict(const shm::Middleware& middleware, bool check_daemon,
                                                 bool publishes_frames);

// The control thread's vision port: the newest WorldFrame from shared memory, never blocking.
class ShmVisionSource final : public rt::VisionSource {
 public:
  ShmVisionSource() : sub_(shm::kWorldFrameTopic) {}
  bool latest(shm::WorldFrame& out) noexcept override {
    if (sub_.take_latest_whole(frame_)) have_ = true;
    if (have_) out = frame_;
    return have_;
  }
  [[nodiscard]] bool connected() const noexcept { return sub_.bytes().subscribed(); }
  // Frames of another size than this build's WorldFrame (a vision process of another version),
  // dropped; readable from any thread.
  [[nodiscard]] std::uint64_t wrong_size() const noexcept { return sub_.bytes().wrong_size(); }

 private:
  shm::Subscriber<shm::WorldFrame> sub_;
  shm::WorldFrame frame_{};
  bool have_ = false;
};

// What keeps a configuration from running as the daemon with these behaviours, each at the
// element it is about when there is one (a robot's <robot>, <vision>): no robot or too many,
// vision and links that do not fit together, a robot without a link, a robot kind or root that is
// not there, a link its robot cannot use (link_problem). Empty: `archangel run` can start it
// (devices, shared memory and the network are only tried then). `archangel check --config` lists
// them; ControlPc's constructor refuses the first.
struct ConfigurationProblem {
  std::optional<config::Location> where;
  std::string message;
  // Of a warning (configuration_warnings): which of docs/configuration.md's codes it is said with.
  enum class Warning : std::uint8_t { link_time, status_port_shared };
  Warning warning = Warning::link_time;
};
[[nodiscard]] std::vector<ConfigurationProblem> configuration_problems(const config::SystemConfig& cfg,
                                                                       const behaviours::Table& table);
// What the daemon would warn about at start-up from the configuration alone: a sender whose
// robots' links need more time for one round of writes than its interval (link-time); robots of
// two grSims whose status comes to one port (status-port-shared).
[[nodiscard]] std::vector<ConfigurationProblem> configuration_warnings(const config::SystemConfig& cfg);

struct ControlPcOptions {
  bool fifo_allowed = false;           // rt::RealtimeReport::fifo_allowed
  std::string config_name;             // shown in the summary
  double sim_seconds = 0;              // <vision source="sim">: the scenario ends after this (0: its own)
  // When not empty: every control cycle (its time, the frame it used, each robot's command and
  // decision) is written into this recording (version 3) by the service thread.
  std::string record_path;
  // When not 0: the recordings take at most this much space, this one and, when `record_directory`
  // is given (`--record DIR`), the others in it, the oldest deleted first (RecordingWriter::limit_space).
  std::uint64_t record_max_bytes = 0;
  std::string record_directory;
  // rt::RuntimeConfig's hooks on the control and sender threads (tests count allocations there).
  std::function<void()> on_rt_thread_start;
  std::function<void()> on_rt_thread_stop;
};

// Every robot stopped for want of a fresh frame, and for how long: the daemon's main thread feeds it
// counts of cycles, and of them those without a fresh frame (from the cycle reports it takes), at
// its own pace, and
// says `stopped` once no cycle has had a fresh frame for `say_after_ns` (since the start, or since
// the last fresh one), then `driving` at the first fresh one after that. A safe stop shorter than
// that (a camera's hiccup) is counted in the statistics but not said.
class StandstillWatch {
 public:
  static constexpr std::int64_t kSayAfterNs = 2'000'000'000;
  enum class Change : std::uint8_t { none, stopped, driving };
  explicit StandstillWatch(std::int64_t say_after_ns = kSayAfterNs) noexcept : say_after_ns_(say_after_ns) {}
  Change update(std::uint64_t cycles, std::uint64_t stale_cycles, std::int64_t now_ns) noexcept;
  // How long the robots had stood, since the last fresh frame (or the first update, when none had
  // come), at the last `stopped` or `driving`.
  [[nodiscard]] std::int64_t stood_ns() const noexcept { return stood_ns_; }
  // A cycle has had a fresh frame since the first update.
  [[nodiscard]] bool ever_fresh() const noexcept { return ever_fresh_; }
  // The last update saw a cycle with a fresh frame.
  [[nodiscard]] bool fresh() const noexcept { return fresh_; }
  // Between a `stopped` and the next `driving`.
  [[nodiscard]] bool standing() const noexcept { return said_; }
  // How long every robot has stood at `now_ns`, said or not yet: since the last fresh frame (or the
  // first update) when the last cycles seen had none; else 0.
  [[nodiscard]] std::int64_t standing_ns(std::int64_t now_ns) const noexcept {
    return started_ && stale_seen_ ? now_ns - fresh_ns_ : 0;
  }

 private:
  std::int64_t say_after_ns_;
  bool started_ = false;
  bool said_ = false;
  bool ever_fresh_ = false;
  bool fresh_ = false;
  bool stale_seen_ = false;  // the last update that saw cycles saw none with a fresh frame
  std::uint64_t cycles_ = 0, stale_ = 0;
  std::int64_t fresh_ns_ = 0;  // the last update that saw a fresh cycle (or the first update)
  std::int64_t stood_ns_ = 0;
};

// Whether a link whose far end answers every command (LinkAnswers::answers_back) has stopped
// answering: the daemon's main thread feeds it the link's writes and answers so far, at its own
// pace; it says `silent` once commands have gone out for `say_after_ns` with no answer (from the
// first update that saw a write after the last answer, or after the start), then `answers` at the
// next answer.
class AnswerWatch {
 public:
  enum class Change : std::uint8_t { none, silent, answers };
  explicit AnswerWatch(std::int64_t say_after_ns) noexcept : say_after_ns_(say_after_ns) {}
  Change update(std::uint64_t writes, std::uint64_t answers, std::int64_t now_ns) noexcept;
  // At a `silent`: the writes since the last answer (or the start); at an `answers`: the same as
  // at the `silent` before it.
  [[nodiscard]] std::uint64_t unanswered() const noexcept { return unanswered_; }
  // At a `silent` or `answers`: how long the far end had not answered the writes since the last
  // answer (from the first of them).
  [[nodiscard]] std::int64_t quiet_ns() const noexcept { return quiet_ns_; }
  [[nodiscard]] bool silent() const noexcept { return said_; }

 private:
  std::int64_t say_after_ns_;
  bool started_ = false;
  bool said_ = false;
  std::uint64_t answers_ = 0;
  std::uint64_t writes_at_answer_ = 0;
  bool waiting_ = false;           // writes have gone out since the last answer (or the start)
  std::int64_t unanswered_ns_ = 0;  // the update that saw the first of them
  std::uint64_t unanswered_ = 0;
  std::int64_t quiet_ns_ = 0;
};

// An external RouDi as the process's main thread last saw it: the one it connected to answers, none
// answers (killed, crashed), or another one answers that does not know this process (iceoryx 2.0
// cannot reconnect). An in-process RouDi always answers.
enum class RouDiNow : std::uint8_t { answers, gone, replaced };

class ControlPc {
 public:
  // Start-up: shared memory (in-process RouDi or the running iox-roudi), transports, controller,
  // runtime, vision. Throws std::runtime_error saying what is wrong and what to do.
  ControlPc(const config::SystemConfig& cfg, const behaviours::Table& table, const ControlPcOptions& options);
  ControlPc(const ControlPc&) = delete;
  ControlPc& operator=(const ControlPc&) = delete;
  ~ControlPc();

  // Starts vision, the senders and the control thread; returns what could not be applied of the
  // thread policies and the links' errors (one line each).
  std::vector<std::string> start();
  // The main thread, every few milliseconds: publishes the cycle reports, takes grSim's robot
  // status and, once a second, publishes the status. Returns false once a simulated scenario has run its time.
  bool service();
  // Stops the control thread, then the senders (each robot's stop written), then vision.
  void stop();
  // The main thread, while running: switches every robot to `table` (compiled from the same
  // configuration's behaviours) at the next cycle boundary; each starts it afresh, as at start-up.
  // False, with `why`, when a robot's root is not in it or the last reload is not in effect yet.
  // A recording ends at the cycle before the switch (its replay needs one table).
  bool reload(std::unique_ptr<const behaviours::Table> table, std::string& why);
  // Whether `table` is the set the robots run (or are about to: a reload not in effect yet), byte
  // for byte as a table file: a reload of it would change nothing but start every robot afresh.
  [[nodiscard]] bool runs(const behaviours::Table& table) const;
  // Reloads in effect so far.
  [[nodiscard]] std::uint32_t reloads() const noexcept { return reloads_; }
  // Control cycles begun so far (the number of the newest; 0 before the first): a reload offered
  // now takes effect at a later one.
  [[nodiscard]] std::uint64_t cycles() const noexcept;

  // What runs where, several lines (the start-up summary).
  [[nodiscard]] std::string summary() const;
  // Statistics for the end of the run, several lines.
  [[nodiscard]] std::string statistics() const;
  // With <vision source="udp">: what was dropped from another vision sender, and how to choose
  // (empty while nothing was).
  [[nodiscard]] std::string vision_warning() const;
  // With <vision source="udp">: what its thread sees now (status() has it as of its last snapshot,
  // up to a second old): the cameras heard, those silent for <vision camera_silent_ms>, and
  // datagrams from another sender. All zero without that thread.
  struct VisionNow {
    std::uint32_t cameras = 0;
    std::uint32_t cameras_silent = 0;
    std::uint64_t foreign = 0;
    std::uint32_t other_sender = 0;
    // Objects seen in two places at once (DoubledViews: seen, apart_mm).
    std::uint64_t doubled_seen = 0;
    std::array<float, DoubledViews::kObjects> doubled_apart_mm{};
    CameraOffsets camera_offsets{};  // each camera's offset from the others, as the filter has learnt it
    SslGeometry geometry{};          // the vision field's, as its geometry packets last said (length, width)
  };
  [[nodiscard]] VisionNow vision_now() const noexcept;
  // The main thread, after service(): when every robot has stood for want of a fresh frame for
  // <control standstill_warning_ms> (2 s), a warning that says so and why, as far as this process can tell
  // ("warning: every robot stands: no fresh world frame for 2.00 s: nothing has come on UDP ...");
  // when fresh frames come again, a line that says so; else empty. The why, from what came since
  // the last fresh frame: with its own vision thread nothing on its address and port, only another
  // sender's datagrams, none an SSL-Vision packet, no shared-memory chunk, no detections, the
  // cameras silent; from shared memory the same of what the vision process says it hears (while
  // one runs that says), else no frame yet, frames of another build or dated ahead, or the newest
  // one's age; and, from shared memory, an external RouDi that stopped answering or was
  // replaced, which no vision process can get past (`roudi`, asked only when a why is said: the
  // caller's watch of it, looked at then; none: it answers).
  [[nodiscard]] std::string standstill_news(const std::function<RouDiNow()>& roudi = {});
  // The main thread, after service(): what the robots' links have heard from their far ends since
  // the last call, one line each: an error the simulator answers (each text once a run), an answer
  // that is not one, and, for links whose far end answers every command, that it stopped answering
  // (for <control standstill_warning_ms>) or answers again; the first datagram on a grSim status
  // port that is not a Robots_Status.
  [[nodiscard]] std::vector<std::string> link_news();
  // Every robot has stood for want of vision since the last `stopped` of standstill_news().
  [[nodiscard]] bool robots_standing() const noexcept { return standstill_.standing(); }
  [[nodiscard]] const StatusReport& status() const noexcept { return status_; }
  [[nodiscard]] rt::Runtime& runtime() noexcept { return *runtime_; }
  // The recording (record_path), null without one. Its error() is set once a write failed; the
  // recording then stops and the robots run on.
  [[nodiscard]] const RecordingWriter* recording() const noexcept { return recorder_.get(); }

 private:
  struct Vision;
  struct Sim;
  using VisionCounts = drivers::VisionCounts;
  void make_status(bool running);
  // <vision source="shm">: takes the vision process's newest status (a whole one of this version).
  void take_vision_process(std::int64_t now_ns) noexcept;
  // Its status as last taken, when it is of a process that runs: null when none has said, it
  // stopped, or it has said nothing for VisionProcessStatus::kLiveNs (killed).
  [[nodiscard]] const VisionProcessStatus* live_vision_process() const noexcept {
    return vision_process_live_ ? &vision_process_ : nullptr;
  }
  [[nodiscard]] VisionCounts vision_counts() const noexcept;
  [[nodiscard]] std::string why_no_fresh_frame(RouDiNow roudi) const;
  // grSim's robot status, one receiver per status port (a team's robots share it); per robot the
  // receiver's index, -1 when its link is not grsim, status_port is 0 or the port cannot be bound.
  void open_grsim_status(const config::SystemConfig& cfg);
  [[nodiscard]] const GrSimStatusReceiver::Robot* grsim_status_of(std::size_t robot) const noexcept;
  // The counters of the sender that serves `robot`; null when none does.
  [[nodiscard]] const rt::SenderStats* sender_stats(std::size_t robot) const noexcept;

  const config::SystemConfig& cfg_;
  const behaviours::Table* table_;  // the behaviours the newest reports name
  // A reload offered to the controller: its table, its generation, until a report of it arrives;
  // then the set it replaced (taken back from the controller) is freed.
  const behaviours::Table* next_table_ = nullptr;
  std::uint8_t next_generation_ = 0;
  std::uint32_t reloads_ = 0;
  ControlPcOptions options_;
  std::unique_ptr<shm::Middleware> middleware_;
  std::vector<std::unique_ptr<LinkTransport>> transports_;
  std::vector<std::string> link_errors_;
  // link_news(): per robot, its far end's silence, and the texts said (at most kSaidPerLink).
  static constexpr std::size_t kSaidPerLink = 32;
  std::vector<AnswerWatch> answer_watches_;
  std::vector<std::vector<std::string>> said_news_;
  // Per robot: its link's stale discards as last said, and when it may say more (every 10 s).
  struct SaidDiscards {
    std::uint64_t count = 0;
    std::int64_t next_ns = 0;
  };
  std::vector<SaidDiscards> said_discards_;
  std::vector<std::unique_ptr<GrSimStatusReceiver>> grsim_status_;
  std::vector<int> robot_status_;
  std::unique_ptr<Sim> sim_;
  std::unique_ptr<Vision> vision_;
  std::unique_ptr<ShmVisionSource> source_;
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators_;
  std::unique_ptr<rt::Controller> controller_;
  std::unique_ptr<rt::Runtime> runtime_;
  std::unique_ptr<shm::Publisher<rt::CycleReport>> report_pub_;
  std::unique_ptr<shm::Publisher<StatusReport>> status_pub_;
  std::unique_ptr<shm::Publisher<DaemonInfo>> daemon_pub_;
  std::unique_ptr<shm::Subscriber<VisionProcessStatus>> vision_process_sub_;  // <vision source="shm">
  VisionProcessStatus vision_process_;  // the newest taken
  bool vision_process_taken_ = false;
  bool vision_process_live_ = false;
  std::int32_t vision_process_pid_ = 0;  // of the live one, 0: none
  std::unique_ptr<rt::CycleReport> report_;
  std::unique_ptr<shm::WorldFrame> report_frame_;  // the frame a report carries (record_path)
  std::unique_ptr<RecordingWriter> recorder_;
  StatusReport status_;
  // The cycle reports service() has taken, and of them the safe stops: one thread's consistent
  // pair (the controller's own two counters, read one after the other, need not be).
  std::uint64_t reported_cycles_ = 0, reported_stale_ = 0;
  StandstillWatch standstill_;
  VisionCounts at_fresh_;  // as they were at the last fresh frame (or the start)
  std::int64_t next_status_ns_ = 0;
  std::int64_t end_ns_ = 0;
  bool started_ = false;
  bool control_fifo_ = false;
};

}  // namespace archangel::drivers
