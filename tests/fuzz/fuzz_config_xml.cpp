// libFuzzer target: the system configuration loader (XML reader, every element and attribute,
// overrides, cross-checks) on arbitrary bytes. Must never crash, hang or grow without bound, and
// a configuration it accepts must have what load_config promises: known kinds for every robot,
// unique ids per team, at most kRobotClients robots.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include <archangel/config/system.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel;
  config::Diagnostics diags;
  // Includes resolve against a directory that does not exist, so relative ones fail cleanly.
  const auto cfg = config::parse_config("fuzz.xml", std::string(reinterpret_cast<const char*>(data), size),
                                        "/nonexistent-archangel-fuzz", diags);
  if (cfg) {
    if (diags.errors() != 0) std::abort();
    if (cfg->robots.size() > capacity::kRobotClients) std::abort();
    std::set<std::pair<int, std::uint32_t>> ids;
    for (const auto& r : cfg->robots) {
      if (cfg->kind(r.kind) == nullptr) std::abort();
      if (r.id >= capacity::kRobotsPerTeam) std::abort();
      if (!ids.insert({static_cast<int>(r.team), r.id}).second) std::abort();
    }
  } else if (diags.errors() == 0) {
    std::abort();  // refused without saying why
  }
  return 0;
}
