#include "archangel/shm/middleware.hpp"
#include "archangel/shm/stderr_filter.hpp"

#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <iceoryx_hoofs/cxx/helplets.hpp>
#include <iceoryx_hoofs/error_handling/error_handling.hpp>
#include <iceoryx_hoofs/log/logmanager.hpp>
#include <iceoryx_hoofs/posix_wrapper/posix_access_rights.hpp>
#include <iceoryx_posh/iceoryx_posh_config.hpp>
#include <iceoryx_posh/internal/mepoo/memory_manager.hpp>
#include <iceoryx_posh/internal/roudi/memory/port_pool_memory_block.hpp>
#include <iceoryx_posh/internal/roudi/roudi.hpp>
#include <iceoryx_posh/roudi/memory/default_roudi_memory.hpp>
#include <iceoryx_posh/mepoo/chunk_header.hpp>
#include <iceoryx_posh/popo/untyped_publisher.hpp>
#include <iceoryx_posh/popo/untyped_subscriber.hpp>
#include <iceoryx_posh/roudi/iceoryx_roudi_components.hpp>
#include <iceoryx_posh/runtime/posh_runtime.hpp>
#include <iceoryx_posh/runtime/posh_runtime_single_process.hpp>
#include <iceoryx_posh/runtime/service_discovery.hpp>

#if defined(__SANITIZE_THREAD__)
#define ARCHANGEL_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define ARCHANGEL_TSAN 1
#endif
#endif
#ifdef ARCHANGEL_TSAN
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace archangel::shm {

namespace {

// A chunk passes from the publisher to a subscriber (publish, take) and back (release, loan) through
// iceoryx's queues, whose atomics ThreadSanitizer does not see (Debian's iceoryx is not built with
// it): without these it takes the subscriber's copy of a chunk and the publisher's write of its
// next use for a race. Each hand-over is said as a release of the chunk's address by the side that
// lets go of it and an acquire by the side that gets it. Nothing in a build without TSan.
#ifdef ARCHANGEL_TSAN
inline void let_go(const void* chunk) noexcept { __tsan_release(const_cast<void*>(chunk)); }
inline void got(const void* chunk) noexcept { __tsan_acquire(const_cast<void*>(chunk)); }
#else
inline void let_go(const void*) noexcept {}
inline void got(const void*) noexcept {}
#endif

// iceoryx 2.0: RouDi listens on the UNIX datagram socket /tmp/roudi (IOX_UDS_SOCKET_PATH_PREFIX +
// IPC_CHANNEL_ROUDI_NAME).
constexpr const char* kRouDiSocket = "/tmp/roudi";
// How long a registration with a running RouDi may take (milliseconds, when it works).
constexpr int kRegistrationSeconds = 10;

std::mutex made_mutex;
bool made = false;  // one Middleware per process (iceoryx's runtime is a process singleton)

// iceoryx 2.0 takes each application name once per RouDi, and a process that registers a name
// another process has is ended by iceoryx (a FATAL error: abort) before it can say anything. So
// each name is claimed first, as a listening UNIX socket in the abstract namespace: the kernel
// gives each such address to one socket, lets go of it when the process ends however it ends, and
// leaves no file behind; the claim is kept until the process exits, as iceoryx keeps the name
// registered. Returns "" when claimed (or when no socket can be made: then iceoryx decides), else
// what to say, with the process that has it (its pid from the socket's credentials).
std::string claim_name(const std::string& name) {
  static std::vector<std::string> claimed;  // by this process (one Middleware at a time: `made`)
  if (std::find(claimed.begin(), claimed.end(), name) != claimed.end()) return {};
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::string key = "archangel-iceoryx-" + name;
  if (key.size() > sizeof addr.sun_path - 2) {  // a long name: its start and a hash of all of it
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    key = key.substr(0, sizeof addr.sun_path - 2 - 17) + "-" + hex;
  }
  std::memcpy(addr.sun_path + 1, key.data(), key.size());  // sun_path[0] == 0: abstract
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + key.size());
  const auto* at = reinterpret_cast<const sockaddr*>(&addr);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return {};
  if (::bind(fd, at, len) == 0 && ::listen(fd, SOMAXCONN) == 0) {
    claimed.push_back(name);  // fd stays open: the address is this process's until it exits
    return {};
  }
  const int why = errno;
  ::close(fd);
  if (why != EADDRINUSE) return {};
  std::string who = "another process";
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (probe >= 0) {
    ucred cred{};
    socklen_t size = sizeof cred;
    if (::connect(probe, at, len) == 0 && ::getsockopt(probe, SOL_SOCKET, SO_PEERCRED, &cred, &size) == 0 &&
        cred.pid > 0) {
      const std::string pid = std::to_string(cred.pid);
      std::string cmd;
      if (std::FILE* f = std::fopen(("/proc/" + pid + "/cmdline").c_str(), "rb"); f != nullptr) {
        char buf[256];
        const std::size_t got = std::fread(buf, 1, sizeof buf - 1, f);
        std::fclose(f);
        for (std::size_t i = 0; i < got; ++i) cmd += buf[i] == '\0' ? ' ' : buf[i];
        while (!cmd.empty() && cmd.back() == ' ') cmd.pop_back();
      }
      who += " (pid " + pid + (cmd.empty() ? "" : ", `" + cmd + "`") + ")";
    }
    ::close(probe);
  }
  return who + " is connected to RouDi as '" + name +
         "': iceoryx takes each application name once; stop it first";
}

// Ends the process, saying why, when it is not destroyed within kRegistrationSeconds.
class RegistrationWatchdog {
 public:
  RegistrationWatchdog(std::string name, std::function<void()> before_giving_up)
      : name_(std::move(name)), before_giving_up_(std::move(before_giving_up)), thread_([this] { watch(); }) {}
  RegistrationWatchdog(const RegistrationWatchdog&) = delete;
  RegistrationWatchdog& operator=(const RegistrationWatchdog&) = delete;
  ~RegistrationWatchdog() {
    {
      std::lock_guard<std::mutex> lock(m_);
      done_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }

 private:
  void watch() {
    std::unique_lock<std::mutex> lock(m_);
    if (cv_.wait_for(lock, std::chrono::seconds(kRegistrationSeconds), [this] { return done_; })) return;
    std::fprintf(stderr,
                 "%s: shm: iceoryx's RouDi (%s) takes messages but has not answered this process's registration as "
                 "'%s' in %d s: it is stopped, hung or overloaded; restart it (systemctl restart iox-roudi) and then "
                 "this process\n",
                 program_invocation_short_name, kRouDiSocket, name_.c_str(), kRegistrationSeconds);
    std::fflush(stderr);
    if (before_giving_up_) before_giving_up_();
    std::_Exit(1);
  }

  std::string name_;
  std::function<void()> before_giving_up_;
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;  // last: started once the rest is made
};

// RouDi prints its start-up lines to stdout; a tool's stdout is its result (JSON, a score), so
// they go to stderr for the while.
class StdoutToStderr {
 public:
  StdoutToStderr() : saved_(::dup(STDOUT_FILENO)) {
    std::fflush(stdout);
    if (saved_ >= 0) ::dup2(STDERR_FILENO, STDOUT_FILENO);
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;
  ~StdoutToStderr() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }

 private:
  int saved_;
};

iox::capro::IdString_t id(const char* s) { return iox::capro::IdString_t(iox::cxx::TruncateToCapacity, s); }

}  // namespace

Middleware::Probe Middleware::probe_roudi() noexcept {
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Probe::none;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, kRouDiSocket, sizeof addr.sun_path - 1);
  const bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  const int why = errno;
  ::close(fd);
  if (ok) return Probe::answers;
  // A socket that is there but may not be written to: a RouDi of another user. (No RouDi leaves
  // no socket, ENOENT, or a stale one, ECONNREFUSED.)
  return why == EACCES || why == EPERM ? Probe::not_permitted : Probe::none;
}

std::string Middleware::not_permitted_advice() {
  return std::string("iceoryx's RouDi socket ") + kRouDiSocket +
         " refuses this user (permission denied): a RouDi of another user runs (or ran, and left it), and "
         "RouDi lets only its own user connect; run this as that user (the shipped services run as root: sudo)";
}

struct Middleware::Impl {
  std::unique_ptr<iox::roudi::IceOryxRouDiComponents> components;
  std::unique_ptr<iox::roudi::RouDi> roudi;
  std::unique_ptr<iox::runtime::PoshRuntimeSingleProcess> single;
};

namespace {
// The in-process RouDi's configuration: one segment of the two pools, for this process's group.
iox::RouDiConfig_t roudi_config(const MiddlewareConfig& cfg) {
  iox::RouDiConfig_t config;
  iox::mepoo::MePooConfig pools;
  pools.addMemPool({cfg.small_chunk_bytes, cfg.small_chunks});
  pools.addMemPool({cfg.large_chunk_bytes, cfg.large_chunks});
  const auto group = iox::posix::PosixGroup::getGroupOfCurrentProcess();
  config.m_sharedMemorySegments.push_back({group.getName(), group.getName(), pools});
  return config;
}

std::string megabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return text;
}
}  // namespace

Middleware::SharedMemoryNeeds Middleware::in_process_needs(const MiddlewareConfig& cfg) {
  const iox::RouDiConfig_t config = roudi_config(cfg);
  // The management segment holds these blocks, each aligned, in this order (iceoryx 2.0.3's
  // DefaultRouDiMemory and IceOryxRouDiMemoryManager; MemoryProvider::create sums them so).
  const iox::roudi::DefaultRouDiMemory memory(config);
  const iox::roudi::PortPoolMemoryBlock ports;
  const iox::roudi::MemoryBlock* blocks[] = {&memory.m_introspectionMemPoolBlock, &memory.m_segmentManagerBlock, &ports};
  SharedMemoryNeeds needs;
  for (const auto* block : blocks) {
    const std::uint64_t alignment = block->alignment();
    needs.management = iox::cxx::align(needs.management, alignment) + iox::cxx::align(block->size(), alignment);
  }
  for (const auto& segment : config.m_sharedMemorySegments) {
    needs.pools += iox::mepoo::MemoryManager::requiredChunkMemorySize(segment.m_mempoolConfig);
  }
  return needs;
}

std::string Middleware::in_process_room(const MiddlewareConfig& cfg, const std::string& dir) {
  const SharedMemoryNeeds needs = in_process_needs(cfg);
  const std::uint64_t largest = std::max(needs.management, needs.pools);
  const std::string what = "iceoryx's RouDi in this process needs " + megabytes(needs.management + needs.pools) +
                           " of shared memory in " + dir + " (a segment of " + megabytes(needs.management) +
                           " and one of " + megabytes(needs.pools) + ")";
  rlimit fsize{};
  if (::getrlimit(RLIMIT_FSIZE, &fsize) == 0 && fsize.rlim_cur != RLIM_INFINITY && fsize.rlim_cur < largest) {
    return what + ", but this process may not make a file larger than " +
           megabytes(static_cast<std::uint64_t>(fsize.rlim_cur)) +
           " (its file size limit: ulimit -f, a service's LimitFSIZE=): raise the limit, or connect to an external "
           "RouDi (<shm roudi=\"external\">, the iox-roudi service: docs/deployment.md)";
  }
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) != 0) return "";  // no such directory: iceoryx says what it finds
  std::uint64_t room = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
  // An earlier RouDi's segments (one that crashed leaves them) are replaced: their space is room.
  const auto group = iox::posix::PosixGroup::getGroupOfCurrentProcess();
  for (const std::string& name : {std::string("iceoryx_mgmt"), std::string(group.getName().c_str())}) {
    struct stat st {};
    if (::stat((dir + "/" + name).c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
      room += static_cast<std::uint64_t>(st.st_blocks) * 512U;
    }
  }
  // Files take whole pages.
  const auto page = static_cast<std::uint64_t>(std::max(::sysconf(_SC_PAGESIZE), 1L));
  if (room >= iox::cxx::align(needs.management, page) + iox::cxx::align(needs.pools, page)) return "";
  return what + ", which has " + megabytes(room) +
         " free (a container's /dev/shm is 64 MB unless it is given more: docker run --shm-size=256m, or "
         "shm_size in compose): make room, or connect to an external RouDi (<shm roudi=\"external\">) that has it";
}

Middleware::Middleware(const MiddlewareConfig& cfg) : impl_(std::make_unique<Impl>()), roudi_(cfg.roudi) {
  {
    std::lock_guard<std::mutex> lock(made_mutex);
    if (made) throw std::logic_error("shm: a second Middleware in one process");
    made = true;
  }
  try {
    (void)filter_iceoryx_output();
    iox::log::LogManager::GetLogManager().SetDefaultLogLevel(iox::log::LogLevel::kError, iox::log::LogLevelOutput::kHideLogLevel);
    const iox::RuntimeName_t name(iox::cxx::TruncateToCapacity, cfg.app_name.c_str());
    const Probe probe = probe_roudi();
    if (probe == Probe::not_permitted) throw std::runtime_error(not_permitted_advice());
    if (cfg.roudi == RouDi::external) {
      if (probe == Probe::none) {
        throw std::runtime_error(
            "no iceoryx RouDi is running (nothing answers on /tmp/roudi): start it with `iox-roudi` (Debian package "
            "iceoryx), or as the service `systemctl start iox-roudi` (docs/deployment.md), or run with the in-process "
            "RouDi instead");
      }
      if (const std::string taken = claim_name(name.c_str()); !taken.empty()) throw std::runtime_error(taken);
      // A RouDi that takes the message but does not answer (stopped, hung) keeps iceoryx waiting a
      // minute and then ends the process (FATAL). Said sooner, and plainly: the process ends
      // here, as it cannot take back a registration under way (nothing has started yet).
      const RegistrationWatchdog watchdog(name.c_str(), cfg.before_giving_up);
      iox::runtime::PoshRuntime::initRuntime(name);
    } else {
      if (probe == Probe::answers) {
        throw std::runtime_error(
            "an iceoryx RouDi is already running on this machine (/tmp/roudi answers): connect to it (external RouDi) "
            "or stop it before starting one in this process");
      }
      if (const std::string no_room = in_process_room(cfg); !no_room.empty()) throw std::runtime_error(no_room);
      // Its RouDi is this process's, but other processes connect to it, by their own names.
      if (const std::string taken = claim_name(name.c_str()); !taken.empty()) throw std::runtime_error(taken);
      const iox::RouDiConfig_t config = roudi_config(cfg);
      StdoutToStderr quiet;
      impl_->components = std::make_unique<iox::roudi::IceOryxRouDiComponents>(config);
      // Monitoring on: other processes (`archangel vision`, `archangel status`) connect to this
      // RouDi too, and one that dies without saying goodbye must have its ports cleaned up.
      impl_->roudi = std::make_unique<iox::roudi::RouDi>(
          impl_->components->rouDiMemoryManager, impl_->components->portManager,
          iox::roudi::RouDi::RoudiStartupParameters{iox::roudi::MonitoringMode::ON, false});
      impl_->single = std::make_unique<iox::runtime::PoshRuntimeSingleProcess>(name);
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(made_mutex);
    made = false;
    throw;
  }
}

Middleware::~Middleware() {
  impl_->single.reset();
  impl_->roudi.reset();
  impl_->components.reset();
  filter_iceoryx_output().summarise();
  std::lock_guard<std::mutex> lock(made_mutex);
  made = false;
}

bool Middleware::offered(const Topic& topic, std::int64_t wait_ns) const {
  iox::runtime::ServiceDiscovery discovery;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(wait_ns);
  for (;;) {
    // RouDi's registry always holds RouDi's own services (its introspection): empty means it has
    // not come yet.
    bool registry = false;
    bool found = false;
    discovery.findService(iox::cxx::nullopt, iox::cxx::nullopt, iox::cxx::nullopt,
                          [&](const iox::capro::ServiceDescription&) { registry = true; },
                          iox::popo::MessagingPattern::PUB_SUB);
    if (registry) {
      discovery.findService(id(topic.service), id(topic.instance), id(topic.event),
                            [&](const iox::capro::ServiceDescription&) { found = true; },
                            iox::popo::MessagingPattern::PUB_SUB);
      return found;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

struct BytePublisher::Impl {
  iox::popo::UntypedPublisher publisher;
  void* prepared = nullptr;  // a loaned full-size chunk for the next full-size send
  Impl(const Topic& t, const iox::popo::PublisherOptions& o)
      : publisher({id(t.service), id(t.instance), id(t.event)}, o) {}
  ~Impl() {
    if (prepared != nullptr) publisher.release(prepared);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

BytePublisher::BytePublisher(const Topic& topic, std::uint32_t max_bytes, std::uint32_t history)
    : max_bytes_(max_bytes) {
  iox::popo::PublisherOptions o;
  o.historyCapacity = history;
  impl_ = std::make_unique<Impl>(topic, o);
  // Whether RouDi's pools hold this topic's largest message, tried now: asked for a chunk larger
  // than every pool, iceoryx 2.0 calls its error handler at SEVERE level, which aborts the process
  // (Debian's build keeps assertions) at the first publish. An external RouDi's pools are its own
  // configuration, so this is where a deployment with too small pools is told so. The handler is
  // the process's for these few microseconds: an error of another thread meanwhile is printed, and
  // a fatal one still ends the process.
  bool too_large = false;
  {
    const auto restore = iox::ErrorHandler::setTemporaryErrorHandler(
        [&too_large](const iox::Error error, const std::function<void()>&, const iox::ErrorLevel level) {
          if (error == iox::Error::kMEPOO__MEMPOOL_GETCHUNK_CHUNK_IS_TOO_LARGE) {
            too_large = true;
            return;
          }
          std::fprintf(stderr, "iceoryx error %s\n", iox::ErrorHandler::toString(error));
          if (level == iox::ErrorLevel::FATAL) std::terminate();
        });
    impl_->publisher.loan(max_bytes_, alignof(std::max_align_t))
        .and_then([&](void* chunk) { impl_->publisher.release(chunk); })
        .or_else([](auto&) {});  // out of chunks for now: counted when it happens at a publish
  }
  if (too_large) {
    throw std::runtime_error("shm: RouDi has no memory pool whose chunks hold " + std::to_string(max_bytes_) +
                             " bytes (aligned to " + std::to_string(alignof(std::max_align_t)) +
                             "), the largest message of topic " + topic.service + "/" + topic.instance + "/" +
                             topic.event +
                             " (iceoryx lists the pools it has above); start iox-roudi with Archangel's pools: "
                             "`iox-roudi -c config/roudi.toml` (docs/deployment.md)");
  }
}

BytePublisher::~BytePublisher() = default;

bool BytePublisher::prepare() noexcept {
  if (impl_->prepared != nullptr) return true;
  impl_->publisher.loan(max_bytes_, alignof(std::max_align_t))
      .and_then([&](void* chunk) {
        got(chunk);
        impl_->prepared = chunk;
      })
      .or_else([](auto&) {});
  return impl_->prepared != nullptr;
}

bool BytePublisher::send(const void* data, std::uint32_t size) noexcept {
  if (size > max_bytes_) {
    failed_.store(failed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  // The chunk's payload size is fixed when it is loaned (the subscriber copies that many bytes),
  // so only a full-size message goes into the prepared chunk.
  void* chunk = nullptr;
  if (size == max_bytes_ && impl_->prepared != nullptr) {
    chunk = impl_->prepared;
    impl_->prepared = nullptr;
  } else {
    impl_->publisher.loan(size, alignof(std::max_align_t))
        .and_then([&](void* c) {
          got(c);
          chunk = c;
        })
        .or_else([](auto&) {});
  }
  if (chunk == nullptr) {
    failed_.store(failed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  std::memcpy(chunk, data, size);
  let_go(chunk);
  impl_->publisher.publish(chunk);
  published_.store(published_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return true;
}

bool BytePublisher::publish(const void* data, std::uint32_t size) noexcept {
  if (!send(data, size)) return false;
  if (size == max_bytes_) (void)prepare();
  return true;
}

bool BytePublisher::has_subscribers() const noexcept { return impl_->publisher.hasSubscribers(); }

struct ByteSubscriber::Impl {
  iox::popo::UntypedSubscriber subscriber;
  Impl(const Topic& t, const iox::popo::SubscriberOptions& o)
      : subscriber({id(t.service), id(t.instance), id(t.event)}, o) {}
};

ByteSubscriber::ByteSubscriber(const Topic& topic, std::uint32_t) {
  iox::popo::SubscriberOptions o;
  o.queueCapacity = 1;  // only the newest matters; older samples are discarded as new ones come
  o.historyRequest = 1;
  o.queueFullPolicy = iox::popo::QueueFullPolicy::DISCARD_OLDEST_DATA;
  impl_ = std::make_unique<Impl>(topic, o);
}

ByteSubscriber::~ByteSubscriber() = default;

namespace {

// Takes the samples that arrived, oldest first (with a queue of one this is at most one, but a
// history delivery may add one), handing each payload and its size to `use`, then releasing it.
// At most kMaxTakes a call: a publisher that publishes as fast as this takes cannot hold the
// caller (the control thread) in the loop; what is left is taken at the next call.
constexpr std::uint64_t kMaxTakes = 4;
template <typename Use>
std::uint64_t drain(iox::popo::UntypedSubscriber& subscriber, Use&& use) noexcept {
  std::uint64_t taken = 0;
  while (taken < kMaxTakes) {
    bool took = false;
    subscriber.take()
        .and_then([&](const void* payload) {
          got(payload);
          use(payload, iox::mepoo::ChunkHeader::fromUserPayload(payload)->userPayloadSize());
          let_go(payload);
          subscriber.release(payload);
          took = true;
        })
        .or_else([](auto&) {});
    if (!took) return taken;
    ++taken;
  }
  return taken;
}

}  // namespace

std::uint32_t ByteSubscriber::take_latest(void* out, std::uint32_t capacity) noexcept {
  std::uint32_t got = 0;
  received_ += drain(impl_->subscriber, [&](const void* payload, std::uint32_t size) {
    got = std::min(size, capacity);
    std::memcpy(out, payload, got);
  });
  return got;
}

bool ByteSubscriber::take_latest_whole(void* out, std::uint32_t size) noexcept {
  bool got = false;
  received_ += drain(impl_->subscriber, [&](const void* payload, std::uint32_t sent) {
    if (sent == size) {
      std::memcpy(out, payload, size);
      got = true;
    } else {
      wrong_size_.store(wrong_size_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
  });
  return got;
}

bool ByteSubscriber::subscribed() const noexcept {
  return impl_->subscriber.getSubscriptionState() == iox::SubscribeState::SUBSCRIBED;
}

}  // namespace archangel::shm
