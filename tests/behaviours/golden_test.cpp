// The bad-file corpus: every file in tests/behaviours/bad/ has a golden .expected file with the
// exact diagnostics (kind, line, column, message, code) the checker must print for it.
// Regenerate after an intended change with ARCHANGEL_UPDATE_GOLDEN=1 and review the diff.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <archangel/behaviours/check.hpp>
#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "test_paths.hpp"
#include "text_files.hpp"

namespace archangel::behaviours {
namespace {

namespace fs = std::filesystem;

std::string bad_dir() { return test::source_dir() + "/tests/behaviours/bad"; }

using test::read_text;

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(bad_dir())) {
    if (e.path().extension() == ".xml") names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string diagnose(const std::string& name) {
  config::Diagnostics diags;
  const std::vector<SourceText> sources{{name, read_text(fs::path(bad_dir()) / name)}};
  const auto set = parse_behaviour_set(sources, diags);
  (void)compile(set, diags);  // as archangel check: the rules, then whether it fits a table
  std::string out;
  for (const auto& d : diags.sorted()) out += config::format_gcc(d) + "\n";
  return out;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, DiagnosticsMatchTheGoldenFile) {
  const std::string name = GetParam();
  const std::string got = diagnose(name);
  const fs::path expected = fs::path(bad_dir()) / (fs::path(name).stem().string() + ".expected");
  if (std::getenv("ARCHANGEL_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(expected, std::ios::binary) << got;
  }
  ASSERT_TRUE(fs::exists(expected)) << "no golden file " << expected;
  EXPECT_EQ(got, read_text(expected));
  // Every bad file must yield at least one located error or warning.
  EXPECT_NE(got.find(name + ":"), std::string::npos);
  EXPECT_TRUE(got.find(": error: ") != std::string::npos || got.find(": warning: ") != std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(BadFiles, Golden, ::testing::ValuesIn(corpus()), [](const auto& param_info) {
  std::string n = fs::path(param_info.param).stem().string();
  std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return n;
});

TEST(GoldenCorpus, IsLargeEnoughAndHasNoOrphans) {
  const auto names = corpus();
  EXPECT_GE(names.size(), 30u);
  for (const auto& e : fs::directory_iterator(bad_dir())) {
    if (e.path().extension() != ".expected") continue;
    const auto xml = e.path().stem().string() + ".xml";
    EXPECT_TRUE(std::find(names.begin(), names.end(), xml) != names.end()) << "orphan golden " << e.path();
  }
}

}  // namespace
}  // namespace archangel::behaviours
