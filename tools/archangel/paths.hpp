#pragma once
// Finding the shipped configuration from the command line.
#include <string>

namespace archangel::cli {

// The config/ directory: `explicit_dir` if given, else next to the binary's source tree.
[[nodiscard]] std::string config_dir(const std::string& explicit_dir);
// A challenge file: a path as given, or config/challenges/NAME.xml. Empty when there is none.
[[nodiscard]] std::string find_challenge(const std::string& name, const std::string& explicit_dir);
[[nodiscard]] std::string list_challenges(const std::string& explicit_dir);

}  // namespace archangel::cli
