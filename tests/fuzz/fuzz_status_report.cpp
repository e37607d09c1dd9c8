// Fuzz target: what `archangel status` reads from shared memory. The input's bytes overwrite a
// status of this version behind its magic and version (or, when the first byte is 0xff, the whole
// status, to reach the refusals), and the bytes left over are the newest cycle report. A status the
// check lets through must show, as text and as JSON, without reading outside the messages, and its
// JSON must parse with at most the capacity of robots. When the first byte is 0xfe (0xfd: whole)
// the rest is, in the same way, what a daemon says it runs (DaemonInfo): what the check lets
// through must show beside its daemon's status, its JSON naming a file exactly when one came whole.
// When it is 0xfc (0xfb: whole), what a vision process says it hears (VisionProcessStatus).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <nlohmann/json.hpp>

#include <archangel/drivers/status.hpp>

using namespace archangel;

namespace {

// The input as a message: `whole`, the bytes are all of it (to reach the refusals); else they
// overwrite a default one from `head` on, behind its magic and version, as this version publishes
// it. Returns the size the message came in; `used`: the input bytes it took.
template <typename T>
std::uint32_t take(T& out, const std::uint8_t* data, std::size_t size, bool whole, std::size_t head,
                   std::size_t& used) {
  out = T{};
  if (whole) {
    used = std::min(size, sizeof out);
    std::memcpy(&out, data, used);
    return static_cast<std::uint32_t>(used);
  }
  used = std::min(size, sizeof out - head);
  std::memcpy(reinterpret_cast<unsigned char*>(&out) + head, data, used);
  return sizeof out;
}

int daemon_info(const std::uint8_t* data, std::size_t size, bool whole) {
  static auto d = std::make_unique<drivers::DaemonInfo>();
  static auto s = std::make_unique<drivers::StatusReport>();
  std::size_t used = 0;
  const std::uint32_t bytes = take(*d, data, size, whole, offsetof(drivers::DaemonInfo, pid), used);
  if (!drivers::check_daemon_info(*d, bytes).empty()) return 0;
  *s = drivers::StatusReport{};
  s->pid = d->pid;
  const std::string text = drivers::status_text(*s, nullptr, d.get());
  if (text.find("\nconfiguration: ") == std::string::npos) std::abort();
  const auto j = nlohmann::json::parse(drivers::status_json(*s, nullptr, d.get()), nullptr, false);
  if (j.is_discarded() || !j["configuration"].is_object()) std::abort();
  // A file is named exactly when one was published whole (its bytes need not be UTF-8: not compared).
  if (j["configuration"]["file"].is_string() != (d->configuration[0] != '\0')) std::abort();
  return 0;
}

// What a vision process says it hears, as a daemon on its frames reads it: what the check lets
// through must give a why of a standstill, since its start and since a fresh frame, from its texts
// and counters, reading nothing outside it.
int vision_status(const std::uint8_t* data, std::size_t size, bool whole) {
  static auto v = std::make_unique<drivers::VisionProcessStatus>();
  std::size_t used = 0;
  const std::uint32_t bytes = take(*v, data, size, whole, offsetof(drivers::VisionProcessStatus, pid), used);
  if (!drivers::check_vision_status(*v, bytes).empty()) return 0;
  const drivers::VisionHeard since_start = drivers::heard_from(*v, {});
  const drivers::VisionCounts half{v->pid, v->packets / 2, v->malformed / 2, v->foreign / 2, v->unpublished / 2};
  const drivers::VisionHeard since_fresh = drivers::heard_from(*v, half);
  const std::string a = drivers::why_from_heard(since_start, false);
  (void)drivers::why_from_heard(since_fresh, true);  // only reads inside it
  if (since_start.at.size() >= v->endpoint.size() || since_start.nothing_heard.size() >= v->nothing_heard.size()) {
    std::abort();
  }
  // Nothing heard since the start is said with where it listens.
  if (v->packets == 0 && v->foreign == 0 && a.find("nothing has come on " + since_start.at) != 0) std::abort();
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 0 && (data[0] == 0xfe || data[0] == 0xfd)) return daemon_info(data + 1, size - 1, data[0] == 0xfd);
  if (size > 0 && (data[0] == 0xfc || data[0] == 0xfb)) return vision_status(data + 1, size - 1, data[0] == 0xfb);
  static auto s = std::make_unique<drivers::StatusReport>();
  static auto c = std::make_unique<rt::CycleReport>();
  *c = rt::CycleReport{};
  constexpr std::size_t kHead = offsetof(drivers::StatusReport, sequence);
  std::size_t used = 0;
  const bool whole = size > 0 && data[0] == 0xff;
  const std::uint32_t status_bytes = take(*s, data + (whole ? 1 : 0), size - (whole ? 1 : 0), whole, kHead, used);
  if (whole) ++used;
  const std::size_t rest = std::min(size - used, sizeof *c);
  std::memcpy(c.get(), data + used, rest);
  if (!drivers::check_status(*s, status_bytes).empty()) return 0;
  const rt::CycleReport* cycle =
      rest > 0 && drivers::check_cycle_report(*c, static_cast<std::uint32_t>(rest)) ? c.get() : nullptr;
  const std::string text = drivers::status_text(*s, cycle);
  if (text.find("archangel run (pid ") != 0) std::abort();
  const auto j = nlohmann::json::parse(drivers::status_json(*s, cycle), nullptr, false);
  if (j.is_discarded() || j["robots"].size() != s->robot_count || s->robot_count > s->robots.size()) std::abort();
  return 0;
}
