#include "archangel/config/diagnostics.hpp"

#include <algorithm>
#include <cctype>
#include <numeric>
#include <ostream>

#include <archangel/shm/capacities.hpp>
#include <nlohmann/json.hpp>

namespace archangel::config {

std::size_t edit_distance(std::string_view a_text, std::string_view b_text) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps of two neighbours
  // ("sede" for "seed"), each one edit; three rows of the table.
  const auto lower = [](std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string a = lower(a_text);
  const std::string b = lower(b_text);
  std::vector<std::size_t> before(b.size() + 1);
  std::vector<std::size_t> last(b.size() + 1);
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) last[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    const char here = a[i - 1];
    const char previous = i > 1 ? a[i - 2] : '\0';
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t v = std::min(last[j], row[j - 1]) + 1;
      v = std::min(v, last[j - 1] + (here == b[j - 1] ? 0 : 1));
      if (i > 1 && j > 1 && here == b[j - 2] && previous == b[j - 1]) v = std::min(v, before[j - 2] + 1);
      row[j] = v;
    }
    std::swap(before, last);
    std::swap(last, row);
  }
  return last[b.size()];
}

std::string did_you_mean_text(std::string_view name, Spelling spelling) {
  if (name.empty()) return {};
  return spelling == Spelling::element ? "; did you mean <" + std::string(name) + ">?"
                                       : "; did you mean '" + std::string(name) + "'?";
}

std::string_view to_string(Severity s) noexcept {
  switch (s) {
    case Severity::note: return "note";
    case Severity::warning: return "warning";
    case Severity::error: return "error";
  }
  return "error";
}

Diagnostics::Diagnostics() {
  // File id 0 is "no file" (command-line problems, whole-run notes).
  files_.emplace_back("<command line>");
  per_file_.push_back({});
}

std::uint32_t Diagnostics::add_file(std::string name) {
  files_.push_back(std::move(name));
  per_file_.push_back({});
  return static_cast<std::uint32_t>(files_.size() - 1);
}

const std::string& Diagnostics::file_name(std::uint32_t id) const {
  return files_.at(id);
}

bool Diagnostics::shown(Severity severity, Location where) const noexcept {
  const std::uint32_t file = where.file < files_.size() ? where.file : 0;
  switch (severity) {
    case Severity::error: return per_file_[file].errors < capacity::kDiagnosticsPerFile;
    case Severity::warning: return per_file_[file].warnings < capacity::kDiagnosticsPerFile;
    case Severity::note: return !last_dropped_;
  }
  return true;
}

void Diagnostics::report(Severity severity, Location where, std::string_view code, std::string message) {
  const std::uint32_t file = where.file < files_.size() ? where.file : 0;
  if (severity == Severity::note) {
    if (last_dropped_) return;  // it would explain a diagnostic that is not shown
  } else {
    // A binary or hostile file must not flood the terminal or the memory: cap errors and warnings
    // per file (they are still counted), say so once for each.
    const bool error = severity == Severity::error;
    auto& n = error ? per_file_[file].errors : per_file_[file].warnings;
    error ? ++errors_ : ++warnings_;
    ++n;
    last_dropped_ = n > capacity::kDiagnosticsPerFile;
    if (last_dropped_) {
      if (n == capacity::kDiagnosticsPerFile + 1) {
        items_.push_back({Severity::note, files_[file], where.line, where.column,
                          error ? "too-many-errors" : "too-many-warnings",
                          error ? "too many errors in this file; the rest are not shown"
                                : "too many warnings in this file; the rest are not shown"});
        keys_.push_back({file, where.line, where.column, static_cast<std::uint32_t>(keys_.size())});
      }
      return;
    }
  }
  items_.push_back({severity, files_[file], where.line, where.column, std::string(code), std::move(message)});
  // A note sorts with the diagnostic it explains.
  Entry key{file, where.line, where.column, static_cast<std::uint32_t>(keys_.size())};
  if (severity == Severity::note && !keys_.empty()) {
    key.file = keys_.back().file;
    key.line = keys_.back().line;
    key.column = keys_.back().column;
  }
  keys_.push_back(key);
}

std::vector<Diagnostic> Diagnostics::sorted() const {
  std::vector<std::size_t> order(items_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Entry& ka = keys_[a];
    const Entry& kb = keys_[b];
    if (ka.file != kb.file) return ka.file < kb.file;
    if (ka.line != kb.line) return ka.line < kb.line;
    if (ka.column != kb.column) return ka.column < kb.column;
    return ka.seq < kb.seq;
  });
  std::vector<Diagnostic> out;
  out.reserve(items_.size());
  for (auto i : order) out.push_back(items_[i]);
  return out;
}

std::string format_gcc(const Diagnostic& d) {
  std::string s = d.file;
  if (d.line != 0) {
    s += ':' + std::to_string(d.line);
    if (d.column != 0) s += ':' + std::to_string(d.column);
  }
  s += ": ";
  s += to_string(d.severity);
  s += ": ";
  s += d.message;
  if (!d.code.empty()) s += " [" + d.code + "]";
  return s;
}

void write_diagnostics(std::ostream& out, const Diagnostics& diags, DiagnosticFormat format) {
  const auto items = diags.sorted();
  if (format == DiagnosticFormat::gcc) {
    for (const auto& d : items) out << format_gcc(d) << '\n';
    return;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : items) {
    list.push_back({{"file", d.file},
                    {"line", d.line},
                    {"column", d.column},
                    {"severity", std::string(to_string(d.severity))},
                    {"code", d.code},
                    {"message", d.message}});
  }
  nlohmann::json doc = {{"errors", diags.errors()}, {"warnings", diags.warnings()}, {"diagnostics", list}};
  out << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

}  // namespace archangel::config
