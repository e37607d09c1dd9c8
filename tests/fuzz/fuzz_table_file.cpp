// libFuzzer target: the table file loader on arbitrary bytes. A table it accepts must be valid,
// dump without trouble, serialize back to the same bytes and run in the engine.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/table_io.hpp>

#include "run_engine.hpp"
#include "tables.hpp"

namespace {

void load(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::behaviours;
  std::string why;
  const auto table = deserialize({data, size}, why);
  if (!table) {
    if (why.empty()) std::abort();  // every rejection says why
    return;
  }
  if (validate(*table)) std::abort();
  std::ostringstream text;
  dump_text(text, *table);
  (void)dump_json(*table);
  const auto again = serialize(*table);
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  archangel::fuzz::run_engine(*table, size);
}

}  // namespace

// The bytes as they are (the CRC almost always refuses a mutation), then with the header's payload
// size and CRC made right: a table file that is corrupt where a CRC cannot see it (a bad writer,
// a hostile file) reaches the section reader and validate().
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::behaviours;
  load(data, size);
  if (size < kTableHeaderBytes || !looks_like_table({data, size})) return 0;
  const std::vector<std::uint8_t> fixed = archangel::test::resealed({data, data + size});
  if (!std::equal(fixed.begin(), fixed.end(), data)) load(fixed.data(), fixed.size());
  return 0;
}
