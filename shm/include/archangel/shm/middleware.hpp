#pragma once
// Shared memory between processes: iceoryx 2.0 (Debian) underneath, byte-level publishers and
// subscribers here, typed ones on top (DESIGN.md data flow: the vision process publishes
// WorldFrames, the control daemon publishes CycleReports). iceoryx stays an implementation detail
// of this library (linked privately).
//
// One Middleware per process, made before any publisher or subscriber:
//   RouDi::external   - connect to the running RouDi daemon (`iox-roudi`, deployment). When none
//                       answers, the constructor throws and says how to start it (iceoryx itself
//                       would wait a minute and abort).
//   RouDi::in_process - start a RouDi inside this process (single-process runs, tests: the
//                       embedded default). Refused while another RouDi runs on this machine.
//
// Threading: publish() and take_latest() are lock-free and allocate nothing (iceoryx's chunk
// pools are in shared memory): a publisher or subscriber is used by one thread at a time; the
// control thread may own a subscriber.
#include <cstddef>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>

namespace archangel::shm {

enum class RouDi : std::uint8_t { external, in_process };

// Payload bytes of RouDi's small chunks, the in-process default and config/roudi.toml's first pool:
// world frames and the daemon's status must fit.
inline constexpr std::uint32_t kSmallChunkBytes = 4096;
// A message is loaned aligned to alignof(std::max_align_t) behind iceoryx's 8-aligned chunk header,
// so a message of n bytes needs a pool whose chunks hold n + kLoanPadding (measured: 4088 bytes
// fit a 4096-byte pool, 4089 do not).
inline constexpr std::uint32_t kLoanPadding = alignof(std::max_align_t) - 8;

struct MiddlewareConfig {
  RouDi roudi = RouDi::in_process;
  std::string app_name = "archangel";  // unique per process on one RouDi
  // In-process RouDi: chunk pools (payload bytes x count). Frames (~2 KiB) and cycle reports
  // (up to ~32 KiB) fit; an external RouDi's pools come from its own configuration.
  std::uint32_t small_chunk_bytes = kSmallChunkBytes;
  std::uint32_t small_chunks = 256;
  std::uint32_t large_chunk_bytes = 65536;
  std::uint32_t large_chunks = 64;
  // Called (on another thread) just before the process ends because a running RouDi does not
  // answer its registration: what must not be left behind (an empty recording) is removed here.
  std::function<void()> before_giving_up = nullptr;
};

struct Topic;

class Middleware {
 public:
  // Start-up. Throws std::runtime_error saying what is wrong and what to do.
  explicit Middleware(const MiddlewareConfig& cfg);
  Middleware(const Middleware&) = delete;
  Middleware& operator=(const Middleware&) = delete;
  ~Middleware();

  [[nodiscard]] RouDi roudi() const noexcept { return roudi_; }
  // Whether a publisher of `topic` is there on this RouDi (another process's, or this one's),
  // as RouDi's service registry says. A process that has just connected has not got the registry
  // yet (RouDi sends it within its discovery period, about 0.1 s): this waits for it, at most
  // `wait_ns`, and then says false. Start-up only (it allocates).
  [[nodiscard]] bool offered(const Topic& topic, std::int64_t wait_ns = 2'000'000'000) const;
  // Whether a RouDi runs on this machine: its socket accepts a connection (answers), or refuses
  // this user (not_permitted: RouDi runs as another user, e.g. root as the shipped services do, and
  // creates its socket and shared memory for its own user and group only), or there is none.
  enum class Probe : std::uint8_t { none, answers, not_permitted };
  [[nodiscard]] static Probe probe_roudi() noexcept;
  // A RouDi runs (whether or not this user may talk to it).
  [[nodiscard]] static bool roudi_running() noexcept { return probe_roudi() != Probe::none; }
  // What to say when probe_roudi() is not_permitted: what refuses, and what to do.
  [[nodiscard]] static std::string not_permitted_advice();

  // The shared memory an in-process RouDi of `cfg` creates, files in /dev/shm: its management
  // segment (`iceoryx_mgmt`: the port pool, introspection, the pools' bookkeeping) and the pools'
  // segment (named for this process's group), in bytes, as iceoryx 2.0.3 sizes them.
  struct SharedMemoryNeeds {
    std::uint64_t management = 0;
    std::uint64_t pools = 0;
  };
  [[nodiscard]] static SharedMemoryNeeds in_process_needs(const MiddlewareConfig& cfg);
  // Why an in-process RouDi of `cfg` cannot have that memory in `dir` ("" when it can): a file
  // size limit below a segment (ulimit -f, LimitFSIZE=: iceoryx's ftruncate fails, and iceoryx
  // 2.0.3 then crashes), or less room in `dir` than both segments (a container's /dev/shm is
  // 64 MB unless given more: iceoryx ends the process with SIGBUS when it zeroes the memory). The
  // segments of an earlier RouDi, which a new one replaces, count as room. The constructor refuses
  // to start such a RouDi, saying this.
  [[nodiscard]] static std::string in_process_room(const MiddlewareConfig& cfg, const std::string& dir = "/dev/shm");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RouDi roudi_;
};

// A topic: iceoryx's service / instance / event strings (at most 100 characters each).
struct Topic {
  const char* service;
  const char* instance;
  const char* event;
};
inline constexpr Topic kWorldFrameTopic{"archangel", "vision", "world_frame"};
inline constexpr Topic kCycleReportTopic{"archangel", "control", "cycle_report"};

class BytePublisher {
 public:
  // Start-up (needs the Middleware). `history`: samples a late subscriber gets on connecting.
  BytePublisher(const Topic& topic, std::uint32_t max_bytes, std::uint32_t history = 1);
  BytePublisher(const BytePublisher&) = delete;
  BytePublisher& operator=(const BytePublisher&) = delete;
  ~BytePublisher();
  // Its one thread. Copies `size` bytes into a shared-memory chunk and publishes it; false when no
  // chunk could be loaned (counted) or size > max_bytes. A full-size message (max_bytes) then
  // loans the chunk for the next one (prepare()), so the next publish hands its frame over
  // without a loan (in iceoryx 2.0 about half the cost of the send itself, docs/benchmarks.md).
  [[nodiscard]] bool publish(const void* data, std::uint32_t size) noexcept;
  // publish() in its two parts: send() publishes (into the prepared chunk when it is full-size
  // and one is held, else into one loaned now); prepare() loans a full-size chunk and holds it
  // until the next full-size send (false when none could be loaned: that send loans its own).
  // At most one chunk is held; the destructor gives it back.
  [[nodiscard]] bool send(const void* data, std::uint32_t size) noexcept;
  bool prepare() noexcept;
  [[nodiscard]] bool has_subscribers() const noexcept;
  // Counts of messages sent and not sent; readable from any thread (written by the publisher's).
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t failed() const noexcept { return failed_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint32_t max_bytes_;
  std::atomic<std::uint64_t> published_{0};  // one writer: the publisher's thread
  std::atomic<std::uint64_t> failed_{0};
};

class ByteSubscriber {
 public:
  // Start-up. Keeps only the newest sample (queue of one; older ones are discarded).
  ByteSubscriber(const Topic& topic, std::uint32_t max_bytes);
  ByteSubscriber(const ByteSubscriber&) = delete;
  ByteSubscriber& operator=(const ByteSubscriber&) = delete;
  ~ByteSubscriber();
  // Its one thread. Copies the newest sample that arrived since the last call into `out` (at most
  // `capacity` bytes) and returns its size; 0 when nothing new came. Never blocks or allocates.
  [[nodiscard]] std::uint32_t take_latest(void* out, std::uint32_t capacity) noexcept;
  // The same for a message of one size: only a sample of exactly `size` bytes is copied into `out`
  // (true). One of another size (a publisher built from another version of a message) is dropped
  // and counted, and `out` is left as it was, not half overwritten.
  [[nodiscard]] bool take_latest_whole(void* out, std::uint32_t size) noexcept;
  // Connected to at least one publisher.
  [[nodiscard]] bool subscribed() const noexcept;
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  // Samples take_latest_whole() dropped for their size; readable from any thread.
  [[nodiscard]] std::uint64_t wrong_size() const noexcept { return wrong_size_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t received_ = 0;
  std::atomic<std::uint64_t> wrong_size_{0};  // one writer: the subscriber's thread
};

// Typed views for trivially copyable messages (WorldFrame, CycleReport). A message may be sent
// shorter than sizeof(T) (a cycle report's unused robot slots); the receiver's copy is then
// complete up to what was sent. A message always sent whole (a world frame) is taken with
// take_latest_whole(), which refuses any other size.
template <typename T>
class Publisher {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  explicit Publisher(const Topic& topic, std::uint32_t history = 1)
      : bytes_(topic, static_cast<std::uint32_t>(sizeof(T)), history) {}
  [[nodiscard]] bool publish(const T& m, std::uint32_t size = sizeof(T)) noexcept { return bytes_.publish(&m, size); }
  [[nodiscard]] bool send(const T& m, std::uint32_t size = sizeof(T)) noexcept { return bytes_.send(&m, size); }
  bool prepare() noexcept { return bytes_.prepare(); }
  [[nodiscard]] const BytePublisher& bytes() const noexcept { return bytes_; }

 private:
  BytePublisher bytes_;
};

template <typename T>
class Subscriber {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  explicit Subscriber(const Topic& topic) : bytes_(topic, static_cast<std::uint32_t>(sizeof(T))) {}
  // The newest message since the last call: true and `out` filled, or false (nothing new).
  [[nodiscard]] bool take_latest(T& out) noexcept {
    return bytes_.take_latest(&out, static_cast<std::uint32_t>(sizeof(T))) != 0;
  }
  // The newest message of exactly sizeof(T) bytes since the last call (ByteSubscriber::take_latest_whole).
  [[nodiscard]] bool take_latest_whole(T& out) noexcept {
    return bytes_.take_latest_whole(&out, static_cast<std::uint32_t>(sizeof(T)));
  }
  [[nodiscard]] const ByteSubscriber& bytes() const noexcept { return bytes_; }
  [[nodiscard]] ByteSubscriber& bytes() noexcept { return bytes_; }

 private:
  ByteSubscriber bytes_;
};

}  // namespace archangel::shm
