#pragma once
// Text files for tests: read one whole, edit text, and copy a behaviour set with edits (the
// changed sets that replay, reload and thesis-change tests run against the shipped one).
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace archangel::test {

// The whole file, byte for byte ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with every `from` replaced by `to`.
inline std::string replace_all(std::string text, std::string_view from, std::string_view to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Copies every file directly in `from` into `to` (made if missing), each one's text passed
// through `edit(file name, text)` on the way.
inline void copy_edited(const std::filesystem::path& from, const std::filesystem::path& to,
                        const std::function<void(const std::string& name, std::string& text)>& edit) {
  std::filesystem::create_directories(to);
  for (const auto& e : std::filesystem::directory_iterator(from)) {
    std::string text = read_text(e.path());
    edit(e.path().filename().string(), text);
    std::ofstream(to / e.path().filename(), std::ios::binary) << text;
  }
}

}  // namespace archangel::test
