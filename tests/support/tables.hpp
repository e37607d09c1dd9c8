#pragma once
// A behaviour table from XML text, for tests (throws with the diagnostics when it does not compile).
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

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

}  // namespace archangel::test
