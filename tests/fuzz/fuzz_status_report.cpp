// Fuzz target: what `archangel status` reads from shared memory. The input's bytes overwrite a
// status of this version behind its magic and version (or, when the first byte is 0xff, the whole
// status, to reach the refusals), and the bytes left over are the newest cycle report. A status the
// check lets through must show, as text and as JSON, without reading outside the messages, and its
// JSON must parse with at most the capacity of robots.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <nlohmann/json.hpp>

#include <archangel/drivers/status.hpp>

using namespace archangel;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto s = std::make_unique<drivers::StatusReport>();
  static auto c = std::make_unique<rt::CycleReport>();
  *s = drivers::StatusReport{};
  *c = rt::CycleReport{};
  constexpr std::size_t kHead = offsetof(drivers::StatusReport, sequence);
  std::uint32_t status_bytes = sizeof *s;
  std::size_t used = 0;
  if (size > 0 && data[0] == 0xff) {
    used = std::min(size - 1, sizeof *s);
    std::memcpy(s.get(), data + 1, used);
    status_bytes = static_cast<std::uint32_t>(used);
    ++used;
  } else {
    used = std::min(size, sizeof *s - kHead);
    std::memcpy(reinterpret_cast<unsigned char*>(s.get()) + kHead, data, used);
  }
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
