#include "paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace archangel::cli {

namespace fs = std::filesystem;

std::string config_dir(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  // The build tree lives inside the source tree (build/<preset>/archangel): walk up from the binary.
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path p = exe.parent_path(); !ec && !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (fs::exists(p / "config" / "defaults.xml")) return (p / "config").string();
  }
  return ARCHANGEL_SOURCE_DIR "/config";
}

std::string find_challenge(const std::string& name, const std::string& explicit_dir) {
  std::error_code ec;
  if (fs::is_regular_file(name, ec)) return name;
  const fs::path p = fs::path(config_dir(explicit_dir)) / "challenges" / (name + ".xml");
  return fs::is_regular_file(p, ec) ? p.string() : std::string();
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

}  // namespace archangel::cli
