#pragma once
// Text files for tests: read one whole, edit text, and copy a behaviour set with edits (the
// changed sets that replay, reload and thesis-change tests run against the shipped one).
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace archangel::test {

// The whole file, byte for byte ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Whether reference text documents attribute `a` of element <e>: as `a` (a table's row), `a="..."`
// or @a (a grammar), or in the element's tag shown as code, `<e a="..."/>` or `<e x y width height/>`.
inline bool documents_attribute(std::string_view text, std::string_view e, std::string_view a) {
  const std::string name(a);
  if (text.find("`" + name + "`") != std::string_view::npos || text.find("`" + name + "=\"") != std::string_view::npos ||
      text.find("@" + name) != std::string_view::npos) {
    return true;
  }
  const std::string open = "<" + std::string(e);
  for (auto at = text.find(open); at != std::string_view::npos; at = text.find(open, at + 1)) {
    const auto from = at + open.size();
    if (from >= text.size() || (text[from] != ' ' && text[from] != '\n')) continue;
    std::string tag(text.substr(from, text.find_first_of(">`", from) - from));
    for (char& c : tag) {
      if (c == '=' || c == '/' || c == '"') c = ' ';
    }
    std::istringstream words(tag);
    for (std::string w; words >> w;) {
      if (w == name) return true;
    }
  }
  return false;
}

// The names a diagnostic lists after `after` ("... are a, b, c", "expected <a>, <b> or <c>"), in
// order; none when it does not say `after`.
inline std::vector<std::string> listed_names(const std::string& message, const std::string& after) {
  std::vector<std::string> out;
  const auto at = message.find(after);
  if (at == std::string::npos) return out;
  std::string rest = message.substr(at + after.size());
  for (char& c : rest) {
    if (c == ',' || c == '<' || c == '>') c = ' ';
  }
  std::istringstream words(rest);
  for (std::string w; words >> w;) {
    if (w != "or") out.push_back(w);
  }
  return out;
}

// The attributes an unknown-attribute message says <element> takes ("the attributes of <e> are a, b"
// or "the only attribute of <e> is a"), without the "did you mean" that may end it.
inline std::vector<std::string> listed_attributes(std::string message, const std::string& element) {
  message = message.substr(0, message.find("; did you mean"));
  auto out = listed_names(message, "the attributes of <" + element + "> are ");
  for (auto& a : listed_names(message, "the only attribute of <" + element + "> is ")) out.push_back(std::move(a));
  return out;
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
