#pragma once
// One diagnostics format for every input the project reads (behaviour XML, configuration XML,
// table files): `file:line:col: error|warning|note: message [code]`, or JSON on request.
//
// Two kinds of failure are kept apart (STYLE 3): a Diagnostic says "your file is wrong" and
// always carries where and what was expected; a bug in our own code is an exception or an assert.
#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace archangel::config {

// A place in a source file. `file` indexes Diagnostics::file_name(); line and column are 1-based,
// column counts Unicode code points (0 means "the whole file" / "the whole line").
struct Location {
  std::uint32_t file = 0;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  friend bool operator==(const Location&, const Location&) = default;
};

enum class Severity : std::uint8_t { note, warning, error };
[[nodiscard]] std::string_view to_string(Severity s) noexcept;

struct Diagnostic {
  Severity severity = Severity::error;
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string code;     // stable short identifier, e.g. "unknown-element"
  std::string message;  // says what is wrong and what was expected
};

// Edit distance between two names (a swap of two neighbouring letters is one edit), letters
// compared without regard to case.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

// The closest of `names` to `wanted`, a name nobody knows: at most a third of its length away (and
// 1 edit for a name of up to 5 letters), never all of it changed; "" when none is that close. Each name compared costs the
// letter pairs it compares out of `budget`; when the budget cannot pay for one, "" (a hostile input
// of thousands of long names must not take minutes).
template <typename Names>
[[nodiscard]] std::string nearest_name(std::string_view wanted, const Names& names, std::size_t& budget) {
  std::string_view best;
  std::size_t best_d = std::max<std::size_t>(1, wanted.size() / 3) + 1;
  for (const auto& n : names) {
    const std::string_view name(n);
    const std::size_t longer = std::max(name.size(), wanted.size());
    if (longer - std::min(name.size(), wanted.size()) >= best_d) continue;  // the distance is at least that
    const std::size_t cells = (wanted.size() + 1) * (name.size() + 1);
    if (cells > budget) {
      budget = 0;
      return {};
    }
    budget -= cells;
    const std::size_t d = edit_distance(wanted, name);
    if (d < best_d && d < wanted.size() && name != wanted) {
      best_d = d;
      best = name;
    }
  }
  return std::string(best);
}

// How a suggested name is written: 'name', or <name> for an element.
enum class Spelling : std::uint8_t { name, element };

// "; did you mean 'NAME'?" (or <NAME>), to end a message with; "" for no name.
[[nodiscard]] std::string did_you_mean_text(std::string_view name, Spelling spelling = Spelling::name);

// Collects diagnostics for a run. Not thread-safe; used by the offline tools and at start-up only.
class Diagnostics {
 public:
  Diagnostics();

  // Registers a source file name and returns its id for Location::file.
  std::uint32_t add_file(std::string name);
  [[nodiscard]] const std::string& file_name(std::uint32_t id) const;
  [[nodiscard]] std::size_t file_count() const noexcept { return files_.size(); }

  // Errors and warnings are counted, but at most capacity::kDiagnosticsPerFile of each are kept per
  // file (then a note says the rest are not shown); a note after one that is not kept is dropped.
  void report(Severity severity, Location where, std::string_view code, std::string message);
  // Whether a report of this severity here would be kept: a caller with many to make skips
  // building the messages nobody will see (it still reports them, for the counts).
  [[nodiscard]] bool shown(Severity severity, Location where) const noexcept;
  void error(Location where, std::string_view code, std::string message) {
    report(Severity::error, where, code, std::move(message));
  }
  void warning(Location where, std::string_view code, std::string message) {
    report(Severity::warning, where, code, std::move(message));
  }
  // A note explains the diagnostic reported just before it and is listed right after it.
  void note(Location where, std::string_view code, std::string message) {
    report(Severity::note, where, code, std::move(message));
  }

  // For a name nobody knows, in an error at `where`: nearest_name() said by did_you_mean_text(), to
  // end the message with. "" when no name is near, when the error will not be shown, or when the run
  // has spent what it allows for these searches (kSuggestionCells letter pairs compared).
  template <typename Names>
  [[nodiscard]] std::string did_you_mean(Location where, std::string_view wanted, const Names& names,
                                         Spelling spelling = Spelling::name) {
    if (!shown(Severity::error, where)) return {};
    return did_you_mean_text(nearest_name(wanted, names, suggestion_cells_left_), spelling);
  }
  static constexpr std::size_t kSuggestionCells = 20'000'000;

  [[nodiscard]] std::size_t errors() const noexcept { return errors_; }
  [[nodiscard]] std::size_t warnings() const noexcept { return warnings_; }
  [[nodiscard]] bool has_errors() const noexcept { return errors_ != 0; }

  // Diagnostics in a stable order: by file (registration order), line, column, then emission.
  [[nodiscard]] std::vector<Diagnostic> sorted() const;
  [[nodiscard]] const std::vector<Diagnostic>& unsorted() const noexcept { return items_; }

 private:
  struct Entry {
    std::uint32_t file;
    std::uint32_t line;
    std::uint32_t column;
    std::uint32_t seq;
  };
  std::vector<std::string> files_;
  struct PerFile {
    std::size_t errors = 0;
    std::size_t warnings = 0;
  };
  std::vector<PerFile> per_file_;
  bool last_dropped_ = false;  // the last error or warning was over its file's cap
  std::vector<Diagnostic> items_;
  std::vector<Entry> keys_;
  std::size_t errors_ = 0;
  std::size_t warnings_ = 0;
  std::size_t suggestion_cells_left_ = kSuggestionCells;
};

enum class DiagnosticFormat : std::uint8_t { gcc, json };

[[nodiscard]] std::string format_gcc(const Diagnostic& d);
void write_diagnostics(std::ostream& out, const Diagnostics& diags, DiagnosticFormat format);

}  // namespace archangel::config
