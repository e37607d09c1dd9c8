#pragma once
// A behaviour table from XML text, for tests (throws when it does not compile).
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

namespace archangel::test {

inline behaviours::Table table_of(const std::string& xml) {
  config::Diagnostics d;
  const std::vector<behaviours::SourceText> src{{"t.xml", xml}};
  auto t = behaviours::compile(behaviours::parse_behaviour_set(src, d), d);
  if (!t) throw std::runtime_error("does not compile");
  return *t;
}

}  // namespace archangel::test
