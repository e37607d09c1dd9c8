// The shipped behaviour library: every challenge set, and the library as one set, checks with no
// error and no warning and flattens.
#include <gtest/gtest.h>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "test_paths.hpp"

namespace archangel::behaviours {
namespace {

class LibrarySet : public ::testing::TestWithParam<std::string> {};

TEST_P(LibrarySet, ChecksCleanAndFlattens) {
  config::Diagnostics d;
  const std::string path = GetParam().empty() ? test::library_dir() : test::library_dir() + "/" + GetParam();
  const std::vector<std::string> paths{path};
  const auto set = load_behaviour_set(paths, d);
  CheckResult r;
  const auto t = compile(set, d, {}, &r);
  std::string text;
  for (const auto& x : d.sorted()) text += config::format_gcc(x) + "\n";
  EXPECT_EQ(text, "");
  ASSERT_TRUE(t);
  EXPECT_FALSE(t->roots.empty());
  EXPECT_GT(r.stats.behaviours, 0u);
}

INSTANTIATE_TEST_SUITE_P(Challenges, LibrarySet,
                         ::testing::Values("", "racetrack", "treasure_hunt", "obstacle_run", "goal_scoring", "passing"),
                         [](const auto& param_info) { return param_info.param.empty() ? std::string("whole_library") : param_info.param; });

TEST(Library, RootsAreTheChallengeEntryPoints) {
  config::Diagnostics d;
  const std::vector<std::string> paths{test::library_dir()};
  const auto t = compile(load_behaviour_set(paths, d), d);
  ASSERT_TRUE(t);
  std::vector<std::string> roots;
  for (auto r : t->roots) roots.emplace_back(t->behaviour_name(r));
  std::sort(roots.begin(), roots.end());
  EXPECT_EQ(roots, (std::vector<std::string>{"obstacleRun", "raceTrack", "robot1Passing", "robot2Passing", "shooting", "shootingPastKeeper",
                                             "treasureHunt", "treasureHuntTank"}));
}

}  // namespace
}  // namespace archangel::behaviours
