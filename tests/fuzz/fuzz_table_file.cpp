// libFuzzer target: the table file loader on arbitrary bytes. A table it accepts must be valid,
// dump without trouble, serialize back to the same bytes and run in the engine.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/table_io.hpp>

#include "run_engine.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::behaviours;
  std::string why;
  const auto table = deserialize({data, size}, why);
  if (!table) {
    if (why.empty()) std::abort();  // every rejection says why
    return 0;
  }
  if (validate(*table)) std::abort();
  std::ostringstream text;
  dump_text(text, *table);
  (void)dump_json(*table);
  const auto again = serialize(*table);
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  archangel::fuzz::run_engine(*table, size);
  return 0;
}
