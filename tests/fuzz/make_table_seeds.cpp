// Writes one table file per shipped behaviour set, as the seed corpus of fuzz_table_file.
#include <cstdio>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_table_seeds LIBRARY_DIR OUT_DIR\n");
    return 2;
  }
  const std::string lib = argv[1];
  const std::string out = argv[2];
  for (const char* set : {"", "racetrack", "treasure_hunt", "obstacle_run", "goal_scoring", "passing"}) {
    archangel::config::Diagnostics diags;
    const std::vector<std::string> paths{std::string(set).empty() ? lib : lib + "/" + set};
    const auto table = archangel::behaviours::compile(archangel::behaviours::load_behaviour_set(paths, diags), diags);
    if (!table) {
      std::fprintf(stderr, "make_table_seeds: %s does not compile\n", paths[0].c_str());
      return 1;
    }
    std::string why;
    const std::string name = out + "/" + (std::string(set).empty() ? "library" : set) + ".atbl";
    if (!archangel::behaviours::write_table_file(name, *table, why)) {
      std::fprintf(stderr, "make_table_seeds: %s\n", why.c_str());
      return 1;
    }
  }
  return 0;
}
