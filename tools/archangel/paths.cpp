#include "paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "commands.hpp"

namespace archangel::cli {

namespace fs = std::filesystem;

std::string config_dir(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // Installed (cmake --install): PREFIX/bin/archangel and PREFIX/share/archangel/config.
    const fs::path installed = (exe.parent_path() / ARCHANGEL_INSTALLED_CONFIG_DIR).lexically_normal();
    if (fs::exists(installed / "defaults.xml", ec)) return installed.string();
    // A build tree lives inside the source tree (build/<preset>/archangel): walk up from the binary.
    for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
      if (fs::exists(p / "config" / "defaults.xml", ec)) return (p / "config").string();
    }
  }
  return ARCHANGEL_SOURCE_DIR "/config";
}

std::string find_challenge(const std::string& name, const std::string& explicit_dir) {
  std::error_code ec;
  if (fs::is_regular_file(name, ec)) return name;
  const fs::path p = fs::path(config_dir(explicit_dir)) / "challenges" / (name + ".xml");
  if (fs::is_regular_file(p, ec)) return p.string();
  // Not a shipped name, but a path: loading it says what is wrong with it (missing, a directory, ...).
  const bool path_like = name.find('/') != std::string::npos || fs::path(name).extension() == ".xml";
  return path_like ? name : std::string();
}

std::string list_challenges(const std::string& explicit_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(config_dir(explicit_dir)) / "challenges", ec)) {
    if (e.path().extension() == ".xml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

behaviours::CheckOptions check_options(const config::SystemConfig& cfg) {
  behaviours::CheckOptions options;
  for (const auto& r : cfg.robots) {
    if (!r.root.empty()) options.roots.push_back(r.root);
  }
  options.weight_applicability = static_cast<double>(cfg.task_manager.weight_applicability);
  options.weight_reward = static_cast<double>(cfg.task_manager.weight_reward);
  options.hysteresis = static_cast<double>(cfg.task_manager.hysteresis);
  return options;
}

std::optional<behaviours::Table> compile_behaviours(const config::SystemConfig& cfg,
                                                   const std::vector<std::string>& paths) {
  config::Diagnostics diags;
  const auto set = behaviours::load_behaviour_set(paths, diags);
  auto table = behaviours::compile(set, diags, check_options(cfg));
  config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);  // the errors, or the warnings
  return table;
}

int load_challenge(const std::string& who, const std::string& name, const std::string& explicit_dir,
                   const std::vector<std::string>& behaviours, std::optional<std::uint64_t> seed, LoadedChallenge& out) {
  out.file = find_challenge(name, explicit_dir);
  if (out.file.empty()) {
    const std::string shipped = list_challenges(explicit_dir);
    if (shipped.empty()) {
      std::cerr << who << ": no challenge '" << name << "': " << (fs::path(config_dir(explicit_dir)) / "challenges").string()
                << " holds no challenge files (*.xml); give a path to a challenge file, or --config-dir the "
                   "config/ folder that has them\n";
    } else {
      std::cerr << who << ": no challenge '" << name << "'; expected one of: " << shipped
                << " (or a path to a challenge file)\n";
    }
    return kExitUsage;
  }
  config::Diagnostics diags;
  auto cfg = config::load_config(out.file, diags, {.behaviours = behaviours.empty()});
  config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);  // the errors, or the warnings
  if (!cfg) return kExitInput;
  if (!cfg->challenge) {
    std::cerr << out.file << ": error: not a challenge: expected a <challenge> element\n";
    return kExitInput;
  }
  if (seed) cfg->simulation.seed = *seed;
  if (!behaviours.empty()) cfg->behaviour_paths = behaviours;
  auto table = compile_behaviours(*cfg, cfg->behaviour_paths);
  if (!table) return kExitInput;
  out.cfg = std::move(*cfg);
  out.table = std::move(*table);
  return kExitOk;
}

}  // namespace archangel::cli
