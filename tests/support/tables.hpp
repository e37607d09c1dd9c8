#pragma once
// A behaviour table from XML text, for tests (throws with the diagnostics when it does not compile),
// and table files made corrupt where their CRC cannot see it.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>

namespace archangel::test {

// One file per element of `files` (t0.xml, t1.xml, ...): a behaviour set of several behaviours.
inline behaviours::Table table_of(const std::vector<std::string>& files) {
  config::Diagnostics d;
  std::vector<behaviours::SourceText> src;
  for (std::size_t i = 0; i < files.size(); ++i) src.push_back({"t" + std::to_string(i) + ".xml", files[i]});
  auto t = behaviours::compile(behaviours::parse_behaviour_set(src, d), d);
  if (!t) {
    std::string why = "does not compile:";
    for (const auto& x : d.sorted()) why += "\n" + config::format_gcc(x);
    throw std::runtime_error(why);
  }
  return *t;
}

inline behaviours::Table table_of(const std::string& xml) { return table_of(std::vector<std::string>{xml}); }

// The bytes of a table file (at least its header) with the header's payload size and CRC made
// right for them: a file edited after it was written (a bad writer, a hostile file) reaches the
// section reader and validate().
inline std::vector<std::uint8_t> resealed(std::vector<std::uint8_t> bytes) {
  const std::uint64_t payload = bytes.size() - behaviours::kTableHeaderBytes;
  for (std::size_t i = 0; i < 8; ++i) bytes[24 + i] = static_cast<std::uint8_t>(payload >> (8 * i));
  for (std::size_t i = 32; i < 36; ++i) bytes[i] = 0;
  const std::uint32_t crc = behaviours::crc32(bytes);
  for (std::size_t i = 0; i < 4; ++i) bytes[32 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return bytes;
}

}  // namespace archangel::test
