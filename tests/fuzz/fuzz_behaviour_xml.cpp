// libFuzzer target: the whole XML front end (reader, parser, checker, flattening) on arbitrary
// bytes, and the table round trip on whatever compiles. Must never crash, hang or grow without
// bound; a table it compiles must survive serialize -> deserialize unchanged and run in the engine.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "run_engine.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::behaviours;
  archangel::config::Diagnostics diags;
  const std::vector<SourceText> sources{{"fuzz.xml", std::string(reinterpret_cast<const char*>(data), size)}};
  const auto set = parse_behaviour_set(sources, diags);
  const auto table = compile(set, diags);
  if (table) archangel::fuzz::round_trip_and_run(*table, size);
  return 0;
}
