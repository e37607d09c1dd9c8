#pragma once
// Finding the shipped configuration from the command line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <archangel/behaviours/check.hpp>
#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>

namespace archangel::cli {

// The config/ directory: `explicit_dir` if given; else an installed binary's (PREFIX/share/archangel/
// config beside PREFIX/bin), a build tree's (the source tree it is in), or the source tree it was
// built from.
[[nodiscard]] std::string config_dir(const std::string& explicit_dir);
// A challenge file: a file as given, or config/challenges/NAME.xml, or a NAME that looks like a path
// (a '/' or ".xml": loading it says why it cannot be read). Empty when there is none.
[[nodiscard]] std::string find_challenge(const std::string& name, const std::string& explicit_dir);
[[nodiscard]] std::string list_challenges(const std::string& explicit_dir);

// How the checker is to judge a set for this configuration: its robots' roots, and its task
// manager's weights and hysteresis for the oscillation warning.
[[nodiscard]] behaviours::CheckOptions check_options(const config::SystemConfig& cfg);

// The configuration's behaviours from `paths` (files and directories, every *.xml below), checked
// and flattened for its robots (their roots must be in the set). Prints every diagnostic on stderr,
// warnings too; nullopt when the set has errors.
[[nodiscard]] std::optional<behaviours::Table> compile_behaviours(const config::SystemConfig& cfg,
                                                                  const std::vector<std::string>& paths);

struct LoadedChallenge {
  std::string file;
  config::SystemConfig cfg;
  behaviours::Table table;
};

// Finds, loads and compiles a challenge (its behaviours, or `behaviours` instead), with `seed` if
// given. Prints what is wrong, prefixed by `who`, and returns the exit code (0: loaded).
[[nodiscard]] int load_challenge(const std::string& who, const std::string& name, const std::string& explicit_dir,
                                 const std::vector<std::string>& behaviours, std::optional<std::uint64_t> seed,
                                 LoadedChallenge& out);

}  // namespace archangel::cli
