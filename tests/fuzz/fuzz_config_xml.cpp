// libFuzzer target: the system configuration loader (XML reader, every element and attribute,
// overrides, cross-checks) on arbitrary bytes. Must never crash, hang or grow without bound, and
// a configuration it accepts must have what load_config promises: known kinds for every robot,
// unique ids per team, at most kRobotClients robots. A configuration it accepts then goes through
// what `archangel check --config` and the daemon's start-up judge it by (configuration_problems
// against a small behaviour set, configuration_warnings): each finding says something, at a file
// the diagnostics know.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/control_pc.hpp>

namespace {

// Two behaviours, so a robot's root is sometimes in the set (`shooting`, as the shipped
// configurations name it) and mostly not.
const archangel::behaviours::Table& small_table() {
  static const archangel::behaviours::Table table = [] {
    archangel::config::Diagnostics d;
    const std::vector<archangel::behaviours::SourceText> src{
        {"fuzz-set.xml", "<behaviours><behaviour name=\"shooting\"><applicability value=\"1\"/><execute><kick "
                         "type=\"forward\"/></execute></behaviour><behaviour name=\"raceTrack\"><applicability "
                         "value=\"1\"/><execute><kick type=\"reverse\"/></execute></behaviour></behaviours>"}};
    auto t = archangel::behaviours::compile(archangel::behaviours::parse_behaviour_set(src, d), d);
    if (!t) std::abort();
    return *t;
  }();
  return table;
}

void judge(const archangel::config::SystemConfig& cfg, const archangel::config::Diagnostics& diags) {
  using namespace archangel;
  const auto check = [&](const drivers::ConfigurationProblem& p) {
    if (p.message.empty()) std::abort();
    if (p.where) (void)diags.file_name(p.where->file);  // throws (and the fuzzer reports it) when unknown
  };
  for (const auto& p : drivers::configuration_problems(cfg, small_table())) check(p);
  for (const auto& p : drivers::configuration_warnings(cfg)) check(p);
}

}  // namespace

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
    judge(*cfg, diags);
  } else if (diags.errors() == 0) {
    std::abort();  // refused without saying why
  }
  return 0;
}
