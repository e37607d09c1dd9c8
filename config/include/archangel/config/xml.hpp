#pragma once
// The XML reading layer: an expat-based reader that yields a small DOM in which every element and
// every attribute knows its file:line:col, plus helpers that read attributes strictly.
//
// The reader treats every file as untrusted input (STYLE 8):
//  - size, nesting depth, element and attribute counts are bounded (capacities.hpp);
//  - the input must be UTF-8 without control characters; invalid bytes are reported where they are;
//  - no DTD is ever loaded from the document, an internal DTD subset is refused, every entity
//    declaration is refused (no external entities, no entity amplification), and references to
//    entities other than the five predefined ones are errors;
//  - a well-formedness error stops that file (expat cannot recover); semantic checks on the DOM
//    report as many errors as they find.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "archangel/config/diagnostics.hpp"

namespace archangel::config {

struct XmlAttribute {
  std::string name;
  std::string value;
  Location loc;        // where the attribute name starts
  Location value_loc;  // where the value starts (after the quote)
};

struct XmlElement {
  std::string name;
  Location loc;  // where '<' is
  std::vector<XmlAttribute> attributes;
  std::vector<std::uint32_t> children;  // indices into XmlDocument::elements, document order
  std::string text;                     // non-whitespace character data directly inside, joined
  Location text_loc;                    // first non-whitespace character of `text`
  std::uint32_t parent = kNoParent;

  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;
  [[nodiscard]] const XmlAttribute* attribute(std::string_view attr_name) const noexcept;
};

struct XmlDocument {
  std::uint32_t file = 0;
  std::vector<XmlElement> elements;  // elements[0] is the root
  [[nodiscard]] const XmlElement& root() const { return elements.front(); }
  [[nodiscard]] const XmlElement& child(const XmlElement& e, std::size_t i) const {
    return elements[e.children[i]];
  }
};

struct XmlLimits {
  std::size_t max_bytes;
  std::uint32_t max_depth;
  std::uint32_t max_elements;
  std::uint32_t max_attributes;
  static XmlLimits defaults() noexcept;
};

// Parses `text` (the content of the file registered as `file` in `diags`). Returns no document if
// the input is not well-formed or breaks a limit; the reason is in `diags`.
[[nodiscard]] std::optional<XmlDocument> parse_xml(std::string_view text, std::uint32_t file, Diagnostics& diags,
                                                   const XmlLimits& limits = XmlLimits::defaults());

// Reads a whole file (bounded by limits.max_bytes). Registers the file in `diags`; an I/O error is
// reported against the file with line 0. `content` receives the bytes read (for hashing).
[[nodiscard]] std::optional<XmlDocument> read_xml_file(const std::string& path, Diagnostics& diags,
                                                       std::string* content = nullptr,
                                                       const XmlLimits& limits = XmlLimits::defaults());

// Reads at most the first `bytes` bytes of a file (to sniff its format).
[[nodiscard]] std::optional<std::string> read_file_head(const std::string& path, std::size_t bytes, std::string& why);
// For a path that is not there: "; did you mean 'PATH'?", PATH being `path` with its first missing
// part replaced by the nearest name in that directory (of the first kPathHintEntries it lists), when
// the whole of PATH is there; "" otherwise. Said by the readers here when a file is not there.
[[nodiscard]] std::string missing_path_hint(const std::string& path);
inline constexpr std::size_t kPathHintEntries = 4096;

// Reads a file into memory with a size bound; on failure returns nullopt and sets `why`.
[[nodiscard]] std::optional<std::string> read_file_bounded(const std::string& path, std::size_t max_bytes,
                                                           std::string& why);

// ---- strict value parsing -------------------------------------------------------------------

// A finite decimal number that parses whole ("1.5", "-3", "2e3"); no blanks, no NaN, no infinity,
// no overflow. On failure `why` says what was wrong.
[[nodiscard]] std::optional<double> parse_number(std::string_view s, std::string& why);
// A whole non-negative number that fits 64 bits.
[[nodiscard]] std::optional<std::uint64_t> parse_unsigned(std::string_view s, std::string& why);
// The thesis's boolean spellings: true|false|on|off|1|0.
[[nodiscard]] std::optional<bool> parse_bool(std::string_view s);
inline constexpr std::string_view kBoolSpellings = "true, false, on, off, 1 or 0";

// Quotes a value for a message, shortening it and escaping control bytes.
[[nodiscard]] std::string quote(std::string_view s);

template <typename E>
struct EnumName {
  std::string_view name;
  E value;
};

// Reads the attributes of one element strictly: every attribute the caller asks for is marked as
// known, finish() reports the others as unknown (listing what is allowed). Each getter reports its
// own errors (missing, malformed, out of range) at the attribute's location and returns nullopt.
class AttributeReader {
 public:
  AttributeReader(const XmlElement& element, Diagnostics& diags) : element_(element), diags_(diags) {}
  AttributeReader(const AttributeReader&) = delete;
  AttributeReader& operator=(const AttributeReader&) = delete;

  // Raw access (marks the attribute known). required() reports a missing attribute.
  const XmlAttribute* optional(std::string_view name);
  const XmlAttribute* required(std::string_view name);

  struct Range {
    double min;
    double max;
    std::string_view what;  // e.g. "a distance in mm", used in "expected ..." messages
  };
  std::optional<double> number(std::string_view name, bool is_required, const Range& range);
  std::optional<std::uint64_t> unsigned_number(std::string_view name, bool is_required, std::uint64_t max,
                                               std::string_view what);
  std::optional<bool> boolean(std::string_view name, bool is_required);
  // A name: [A-Za-z_][A-Za-z0-9_.:-]*, at most 128 bytes.
  std::optional<std::string> identifier(std::string_view name, bool is_required);

  template <typename E>
  std::optional<E> enumeration(std::string_view name, bool is_required, std::span<const EnumName<E>> names) {
    const XmlAttribute* a = is_required ? required(name) : optional(name);
    if (a == nullptr) return std::nullopt;
    for (const auto& n : names) {
      if (n.name == a->value) return n.value;
    }
    std::string allowed;
    std::vector<std::string_view> spellings;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i != 0) allowed += i + 1 == names.size() ? " or " : ", ";
      allowed += names[i].name;
      spellings.emplace_back(names[i].name);
    }
    diags_.error(a->value_loc, "bad-enum",
                 "invalid value " + quote(a->value) + " for attribute '" + std::string(name) + "' of <" +
                     element_.name + ">: expected " + allowed + diags_.did_you_mean(a->value_loc, a->value, spellings));
    return std::nullopt;
  }

  // Reports every attribute nobody asked for.
  void finish();

  [[nodiscard]] const XmlElement& element() const noexcept { return element_; }
  [[nodiscard]] Diagnostics& diagnostics() const noexcept { return diags_; }

 private:
  const XmlElement& element_;
  Diagnostics& diags_;
  std::vector<std::string_view> known_;
};

}  // namespace archangel::config
