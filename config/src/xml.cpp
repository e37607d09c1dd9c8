#include "archangel/config/xml.hpp"

#include <expat.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>

#include <archangel/shm/capacities.hpp>

namespace archangel::config {

namespace {

constexpr bool is_xml_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Maps byte offsets to 1-based line and code-point column.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) : text_(text) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(i + 1);
    }
  }
  // Columns count code points from the line's start. The parser asks in increasing order, so the
  // count goes on from the last answer on the same line: a document on one long line (a
  // generated or minified file) costs its length once, not once per element.
  [[nodiscard]] Location locate(std::uint32_t file, std::size_t offset) const {
    offset = std::min(offset, text_.size());
    auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
    const std::size_t line = static_cast<std::size_t>(it - starts_.begin());
    const std::size_t start = starts_[line - 1];
    std::size_t from = start;
    std::uint32_t col = 1;
    if (last_line_ == line && last_offset_ <= offset) {
      from = last_offset_;
      col = last_col_;
    }
    for (std::size_t i = from; i < offset; ++i) {
      // UTF-8 continuation bytes do not start a new code point.
      if ((static_cast<unsigned char>(text_[i]) & 0xC0u) != 0x80u) ++col;
    }
    last_line_ = line;
    last_offset_ = offset;
    last_col_ = col;
    return {file, static_cast<std::uint32_t>(line), col};
  }

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
  mutable std::size_t last_line_ = 0;  // the last answer (no line is 0)
  mutable std::size_t last_offset_ = 0;
  mutable std::uint32_t last_col_ = 1;
};

std::string hex_byte(unsigned char b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", b);
  return buf;
}

// Checks the input is UTF-8 without bytes XML 1.0 forbids. Returns the offset of the first bad
// byte and a message, or npos.
std::size_t find_bad_byte(std::string_view s, std::string& why) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
        why = "binary data: control byte " + hex_byte(c) +
              " is not allowed in an XML file (expected UTF-8 text)";
        return i;
      }
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xE0u) == 0xC0u) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0u) == 0xE0u) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8u) == 0xF0u) {
      len = 4;
      cp = c & 0x07u;
    } else {
      why = "invalid UTF-8: byte " + hex_byte(c) + " cannot start a character (expected UTF-8 text)";
      return i;
    }
    if (i + len > n) {
      why = "invalid UTF-8: the file ends inside a " + std::to_string(len) + "-byte character";
      return i;
    }
    for (std::size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0u) != 0x80u) {
        why = "invalid UTF-8: byte " + hex_byte(p[i + k]) + " after " + hex_byte(c) +
              " is not a continuation byte (expected UTF-8 text)";
        return i;
      }
      cp = (cp << 6) | (p[i + k] & 0x3Fu);
    }
    const bool overlong = (len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000);
    if (overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF) {
      why = "invalid UTF-8: bytes at this position encode no valid character (expected UTF-8 text)";
      return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

struct ParseContext {
  std::string_view text;
  const LineIndex* lines = nullptr;
  std::uint32_t file = 0;
  Diagnostics* diags = nullptr;
  XmlLimits limits{};
  XML_Parser parser = nullptr;
  XmlDocument doc;
  std::vector<std::uint32_t> stack;
  bool aborted = false;  // we stopped the parser and reported why

  Location here(std::size_t offset) const { return lines->locate(file, offset); }
  std::size_t current_offset() const {
    const auto idx = XML_GetCurrentByteIndex(parser);
    return idx < 0 ? text.size() : static_cast<std::size_t>(idx);
  }
  void abort(std::size_t offset, std::string_view code, std::string message) {
    if (aborted) return;
    aborted = true;
    diags->error(here(offset), code, std::move(message));
    XML_StopParser(parser, XML_FALSE);
  }
};

// Finds where each attribute name and value starts inside the start tag at `tag` (offset of '<').
// expat has already checked the tag is well-formed, so a simple scan is enough.
void locate_attributes(ParseContext& ctx, std::size_t tag, XmlElement& e) {
  const std::string_view t = ctx.text;
  std::size_t pos = tag + 1;
  while (pos < t.size() && !is_xml_space(t[pos]) && t[pos] != '/' && t[pos] != '>') ++pos;
  while (pos < t.size()) {
    while (pos < t.size() && is_xml_space(t[pos])) ++pos;
    if (pos >= t.size() || t[pos] == '/' || t[pos] == '>') break;
    const std::size_t name_start = pos;
    while (pos < t.size() && !is_xml_space(t[pos]) && t[pos] != '=') ++pos;
    const std::string_view name = t.substr(name_start, pos - name_start);
    while (pos < t.size() && (is_xml_space(t[pos]) || t[pos] == '=')) ++pos;
    if (pos >= t.size()) break;
    const char q = t[pos];
    const std::size_t value_start = pos + 1;
    const std::size_t end = t.find(q, value_start);
    if (end == std::string_view::npos) break;
    pos = end + 1;
    for (auto& a : e.attributes) {
      if (a.name == name) {
        a.loc = ctx.here(name_start);
        a.value_loc = ctx.here(value_start);
        break;
      }
    }
  }
}

void XMLCALL on_start(void* user, const XML_Char* name, const XML_Char** atts) {
  auto& ctx = *static_cast<ParseContext*>(user);
  if (ctx.aborted) return;
  const std::size_t offset = ctx.current_offset();
  if (ctx.stack.size() >= ctx.limits.max_depth) {
    ctx.abort(offset, "xml-too-deep",
              "elements nested deeper than " + std::to_string(ctx.limits.max_depth) +
                  " levels: expected a shallower document");
    return;
  }
  if (ctx.doc.elements.size() >= ctx.limits.max_elements) {
    ctx.abort(offset, "xml-too-large",
              "more than " + std::to_string(ctx.limits.max_elements) + " elements: expected a smaller document");
    return;
  }
  XmlElement e;
  e.name = name;
  e.loc = ctx.here(offset);
  std::size_t count = 0;
  for (const XML_Char** a = atts; *a != nullptr; a += 2) {
    if (++count > ctx.limits.max_attributes) {
      ctx.abort(offset, "xml-too-large",
                "<" + e.name + "> has more than " + std::to_string(ctx.limits.max_attributes) + " attributes");
      return;
    }
    e.attributes.push_back({a[0], a[1], e.loc, e.loc});
  }
  locate_attributes(ctx, offset, e);
  const auto index = static_cast<std::uint32_t>(ctx.doc.elements.size());
  if (!ctx.stack.empty()) {
    e.parent = ctx.stack.back();
    ctx.doc.elements[e.parent].children.push_back(index);
  }
  ctx.doc.elements.push_back(std::move(e));
  ctx.stack.push_back(index);
}

void XMLCALL on_end(void* user, const XML_Char*) {
  auto& ctx = *static_cast<ParseContext*>(user);
  if (!ctx.stack.empty()) ctx.stack.pop_back();
}

void XMLCALL on_text(void* user, const XML_Char* s, int len) {
  auto& ctx = *static_cast<ParseContext*>(user);
  if (ctx.aborted || ctx.stack.empty() || len <= 0) return;
  const std::string_view chunk(s, static_cast<std::size_t>(len));
  const auto first = std::find_if_not(chunk.begin(), chunk.end(), is_xml_space);
  if (first == chunk.end()) return;
  auto& e = ctx.doc.elements[ctx.stack.back()];
  if (e.text.empty()) {
    // Locate the first non-blank byte of the raw text from where this event starts.
    std::size_t raw = ctx.current_offset();
    while (raw < ctx.text.size() && is_xml_space(ctx.text[raw])) ++raw;
    e.text_loc = ctx.here(raw);
  } else {
    e.text += ' ';
  }
  if (e.text.size() < 256) {
    auto last = chunk.end();
    while (last != first && is_xml_space(*(last - 1))) --last;
    e.text.append(first, last);
  }
}

void XMLCALL on_doctype(void* user, const XML_Char*, const XML_Char*, const XML_Char*, int has_internal_subset) {
  auto& ctx = *static_cast<ParseContext*>(user);
  if (has_internal_subset != 0) {
    ctx.abort(ctx.current_offset(), "xml-dtd-refused",
              "an internal DTD subset (<!DOCTYPE ... [ ... ]>) is not allowed: the reader never uses a "
              "DTD from the document; expected <!DOCTYPE name SYSTEM \"file.dtd\"> or none");
  }
}

void XMLCALL on_entity_decl(void* user, const XML_Char* name, int, const XML_Char*, int, const XML_Char*,
                            const XML_Char*, const XML_Char*, const XML_Char*) {
  auto& ctx = *static_cast<ParseContext*>(user);
  ctx.abort(ctx.current_offset(), "xml-entity-refused",
            std::string("entity declaration '") + name +
                "' is not allowed: the reader refuses entity expansion (external entities, entity bombs)");
}

void XMLCALL on_skipped_entity(void* user, const XML_Char* name, int) {
  auto& ctx = *static_cast<ParseContext*>(user);
  ctx.abort(ctx.current_offset(), "xml-entity-refused",
            std::string("reference to undeclared entity '&") + name +
                ";': expected one of &lt; &gt; &amp; &quot; &apos; or a character reference");
}

int XMLCALL on_external_entity(XML_Parser parser, const XML_Char*, const XML_Char*, const XML_Char* system_id,
                               const XML_Char*) {
  auto& ctx = *static_cast<ParseContext*>(XML_GetUserData(parser));
  ctx.abort(ctx.current_offset(), "xml-entity-refused",
            std::string("external entity '") + (system_id != nullptr ? system_id : "?") +
                "' is not loaded: the reader never reads other files or URLs");
  return XML_STATUS_ERROR;
}

std::string expat_message(const ParseContext& ctx, XML_Error code, std::size_t offset) {
  const auto open_element = [&]() -> std::string {
    if (ctx.stack.empty()) return {};
    const auto& e = ctx.doc.elements[ctx.stack.back()];
    return "</" + e.name + "> to close <" + e.name + "> from line " + std::to_string(e.loc.line);
  };
  switch (code) {
    case XML_ERROR_NO_ELEMENTS:
      if (!ctx.stack.empty()) return "unexpected end of file: expected " + open_element();
      return "no root element: expected an XML element";
    case XML_ERROR_TAG_MISMATCH:
      return "mismatched closing tag: expected " + open_element();
    case XML_ERROR_INVALID_TOKEN: {
      std::string m = "not well-formed XML";
      // The text just before the place expat stopped at is `what`.
      const auto before = [&](std::string_view what) {
        return offset >= what.size() && offset <= ctx.text.size() &&
               ctx.text.compare(offset - what.size(), what.size(), what) == 0;
      };
      if (before("--")) {
        // "--" ends a comment only as "-->": inside one (a command line's option, often) it is an error.
        const std::size_t open = ctx.text.rfind("<!--", offset - 2);
        if (open != std::string::npos && ctx.text.find("-->", open + 4) >= offset - 2) {
          const auto line = 1 + std::count(ctx.text.begin(), ctx.text.begin() + static_cast<std::ptrdiff_t>(open), '\n');
          return m + ": '--' inside a comment (from line " + std::to_string(line) +
                 "): a comment may not hold two hyphens in a row before its end '-->'";
        }
      }
      if (before("<!")) {
        return m + ": '<!' must start a comment <!-- ... --> or a CDATA section <![CDATA[ ... ]]> here (a "
                   "<!DOCTYPE ...> comes before the root element only)";
      }
      if (before("]]")) return m + ": ']]>' may not appear in text: write ]]&gt;";
      if (offset < ctx.text.size()) {
        const char c = ctx.text[offset];
        if (c == '<' || before("<")) {
          return m + ": '<' must start a tag name, a comment or </closing-tag> (&lt; writes one in text)";
        }
        if (c == '&' || before("&")) {
          return m + ": '&' must start &amp;, &lt;, &gt;, &quot;, &apos; or &#...; (&amp; writes one in text)";
        }
        std::size_t back = offset;
        while (back > 0 && is_xml_space(ctx.text[back - 1])) --back;
        if (back > 0 && ctx.text[back - 1] == '=') return m + ": expected a quoted attribute value (\"...\" or '...')";
        m += ": unexpected character " + quote(std::string_view(&ctx.text[offset], 1));
      }
      return m;
    }
    case XML_ERROR_UNCLOSED_TOKEN:
      return "unclosed tag: expected '>' or '/>' before the end of the file";
    case XML_ERROR_PARTIAL_CHAR:
      return "incomplete character at the end of the file";
    case XML_ERROR_SYNTAX:
      return "XML syntax error: expected an element, a comment or character data";
    case XML_ERROR_DUPLICATE_ATTRIBUTE:
      return "duplicate attribute: each attribute may appear once per element";
    case XML_ERROR_JUNK_AFTER_DOC_ELEMENT:
      return "content after the root element: expected the end of the file (a file has exactly one root "
             "element)";
    case XML_ERROR_UNDEFINED_ENTITY:
      return "undefined entity: expected one of &lt; &gt; &amp; &quot; &apos; or a character reference";
    case XML_ERROR_BAD_CHAR_REF:
      return "invalid character reference: expected &#N; or &#xH; naming a character XML allows";
    case XML_ERROR_UNCLOSED_CDATA_SECTION:
      return "unclosed CDATA section: expected ]]> before the end of the file";
    case XML_ERROR_MISPLACED_XML_PI:
      return "XML declaration (<?xml ...?>) is only allowed at the very start of the file";
    case XML_ERROR_XML_DECL:
      return "malformed XML declaration: expected <?xml version=\"1.0\" encoding=\"UTF-8\"?>";
    case XML_ERROR_UNKNOWN_ENCODING:
    case XML_ERROR_INCORRECT_ENCODING:
      return "unsupported encoding: expected UTF-8";
    case XML_ERROR_ASYNC_ENTITY:
    case XML_ERROR_RECURSIVE_ENTITY_REF:
    case XML_ERROR_AMPLIFICATION_LIMIT_BREACH:
      return "entity expansion refused";
    default:
      return std::string("not well-formed XML: ") + XML_ErrorString(code);
  }
}

}  // namespace

const XmlAttribute* XmlElement::attribute(std::string_view attr_name) const noexcept {
  for (const auto& a : attributes) {
    if (a.name == attr_name) return &a;
  }
  return nullptr;
}

XmlLimits XmlLimits::defaults() noexcept {
  return {capacity::kXmlFileBytes, capacity::kXmlDepth, capacity::kXmlElements,
          capacity::kXmlAttributesPerElement};
}

std::optional<XmlDocument> parse_xml(std::string_view text, std::uint32_t file, Diagnostics& diags,
                                     const XmlLimits& limits) {
  const LineIndex lines(text);
  if (text.size() > limits.max_bytes) {
    diags.error({file, 1, 1}, "xml-too-large",
                "file is " + std::to_string(text.size()) + " bytes: expected at most " +
                    std::to_string(limits.max_bytes));
    return std::nullopt;
  }
  std::string_view body = text;
  std::size_t skip = 0;
  if (body.substr(0, 3) == "\xEF\xBB\xBF") skip = 3;  // UTF-8 byte order mark
  if (std::all_of(body.begin() + static_cast<std::ptrdiff_t>(skip), body.end(), is_xml_space)) {
    diags.error({file, 1, 1}, "xml-empty", "empty file: expected an XML document with a root element");
    return std::nullopt;
  }
  std::string why;
  if (const auto bad = find_bad_byte(text, why); bad != std::string_view::npos) {
    diags.error(lines.locate(file, bad), "xml-encoding", why);
    return std::nullopt;
  }

  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate("UTF-8"),
                                                                                        &XML_ParserFree);
  if (!parser) throw std::bad_alloc();
  ParseContext ctx;
  ctx.text = text;
  ctx.lines = &lines;
  ctx.file = file;
  ctx.diags = &diags;
  ctx.limits = limits;
  ctx.parser = parser.get();
  XML_SetUserData(parser.get(), &ctx);
  XML_SetElementHandler(parser.get(), on_start, on_end);
  XML_SetCharacterDataHandler(parser.get(), on_text);
  XML_SetStartDoctypeDeclHandler(parser.get(), on_doctype);
  XML_SetEntityDeclHandler(parser.get(), on_entity_decl);
  XML_SetSkippedEntityHandler(parser.get(), on_skipped_entity);
  XML_SetExternalEntityRefHandler(parser.get(), on_external_entity);
  XML_SetParamEntityParsing(parser.get(), XML_PARAM_ENTITY_PARSING_NEVER);

  // expat takes an int length; the size limit above keeps us far below INT_MAX.
  const auto status = XML_Parse(parser.get(), text.data(), static_cast<int>(text.size()), XML_TRUE);
  if (status != XML_STATUS_OK) {
    if (!ctx.aborted) {
      const XML_Error code = XML_GetErrorCode(parser.get());
      std::size_t offset = ctx.current_offset();
      // expat points at the name of a bad closing tag; point at its '<'.
      if (offset >= 2 && text.substr(offset - 2, 2) == "</") offset -= 2;
      diags.error(lines.locate(file, offset), "xml-malformed", expat_message(ctx, code, offset));
    }
    return std::nullopt;
  }
  ctx.doc.file = file;
  return std::move(ctx.doc);
}

std::string missing_path_hint(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path whole(path);
  fs::path there;  // the longest part of `path` that is there
  for (auto part = whole.begin(); part != whole.end(); ++part) {
    const fs::path next = there.empty() ? *part : there / *part;
    if (fs::exists(next, ec)) {
      there = next;
      continue;
    }
    // Names with the missing part's extension, compared without it ("nope.xml" is not near "more.xml").
    const std::string extension = part->extension().string();
    std::vector<std::string> stems;
    std::size_t listed = 0;
    for (fs::directory_iterator it(there.empty() ? fs::path(".") : there, ec), end;
         !ec && it != end && listed < kPathHintEntries; it.increment(ec), ++listed) {
      const fs::path name = it->path().filename();
      if (name.extension().string() == extension) stems.push_back(name.stem().string());
    }
    std::size_t budget = 1'000'000;  // letter pairs: a directory's names, a few thousand at most
    const std::string near = nearest_name(part->stem().string(), stems, budget);
    if (near.empty()) return {};
    fs::path meant = there.empty() ? fs::path(near + extension) : there / (near + extension);
    for (auto rest = std::next(part); rest != whole.end(); ++rest) meant /= *rest;
    return fs::exists(meant, ec) ? did_you_mean_text(meant.string()) : std::string();
  }
  return {};
}

namespace {

// An open regular file, or why not. Opened without blocking so a FIFO or a device named by a
// hostile configuration cannot stall the reader; anything but a regular file is refused.
class InputFile {
 public:
  explicit InputFile(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)) {
    if (fd_ < 0) {
      const int error = errno;
      why_ = std::string("cannot open: ") + std::strerror(error) + (error == ENOENT ? missing_path_hint(path) : "");
      return;
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      why_ = std::string("cannot stat: ") + std::strerror(errno);
    } else if (S_ISDIR(st.st_mode)) {
      why_ = "is a directory, not a file";
    } else if (!S_ISREG(st.st_mode)) {
      why_ = "not a regular file (a device, FIFO or socket cannot be read as input)";
    }
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] bool ok() const noexcept { return why_.empty(); }
  [[nodiscard]] const std::string& why() const noexcept { return why_; }
  // Up to `n` bytes; -1 on error (errno set).
  ssize_t read(char* buf, std::size_t n) const noexcept {
    while (true) {
      const ssize_t got = ::read(fd_, buf, n);
      if (got >= 0 || errno != EINTR) return got;
    }
  }

 private:
  int fd_;
  std::string why_;
};

}  // namespace

std::optional<std::string> read_file_head(const std::string& path, std::size_t bytes, std::string& why) {
  const InputFile f(path);
  if (!f.ok()) {
    why = f.why();
    return std::nullopt;
  }
  std::string data(bytes, '\0');
  std::size_t have = 0;
  while (have < bytes) {
    const ssize_t n = f.read(data.data() + have, bytes - have);
    if (n < 0) {
      why = std::string("read error: ") + std::strerror(errno);
      return std::nullopt;
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  data.resize(have);
  return data;
}

std::optional<std::string> read_file_bounded(const std::string& path, std::size_t max_bytes, std::string& why) {
  const InputFile f(path);
  if (!f.ok()) {
    why = f.why();
    return std::nullopt;
  }
  std::string data;
  char buf[65536];
  while (true) {
    const ssize_t n = f.read(buf, sizeof buf);
    if (n < 0) {
      why = std::string("read error: ") + std::strerror(errno);
      return std::nullopt;
    }
    if (n == 0) break;
    if (data.size() + static_cast<std::size_t>(n) > max_bytes) {
      why = "file is larger than " + std::to_string(max_bytes) + " bytes";
      return std::nullopt;
    }
    data.append(buf, static_cast<std::size_t>(n));
  }
  return data;
}

std::optional<XmlDocument> read_xml_file(const std::string& path, Diagnostics& diags, std::string* content,
                                         const XmlLimits& limits) {
  const std::uint32_t file = diags.add_file(path);
  std::string why;
  auto data = read_file_bounded(path, limits.max_bytes, why);
  if (!data) {
    diags.error({file, 0, 0}, "io", why);
    return std::nullopt;
  }
  auto doc = parse_xml(*data, file, diags, limits);
  if (content != nullptr) *content = std::move(*data);
  return doc;
}

// ---- values ----------------------------------------------------------------------------------

std::string quote(std::string_view s) {
  std::string out = "'";
  std::size_t n = 0;
  for (const char c : s) {
    if (++n > 40) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      out += hex_byte(u);
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

std::optional<double> parse_number(std::string_view s, std::string& why) {
  if (s.empty()) {
    why = "empty value";
    return std::nullopt;
  }
  if (is_xml_space(s.front()) || is_xml_space(s.back())) {
    why = "blanks around the number";
    return std::nullopt;
  }
  std::string_view digits = s;
  if (digits.front() == '+') digits.remove_prefix(1);
  // from_chars accepts "nan", "inf" and hex floats: refuse anything that is not plain decimal.
  for (const char c : digits) {
    const bool ok = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == 'e' || c == 'E' || c == '+';
    if (!ok) {
      why = "not a decimal number";
      return std::nullopt;
    }
  }
  double v = 0;
  const auto* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    why = "number out of range";
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != end) {
    why = "not a decimal number";
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    why = "number out of range";
    return std::nullopt;
  }
  return v;
}

std::optional<std::uint64_t> parse_unsigned(std::string_view s, std::string& why) {
  if (s.empty()) {
    why = "empty value";
    return std::nullopt;
  }
  std::uint64_t v = 0;
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec == std::errc::result_out_of_range) {
    why = "number out of range";
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != end) {
    why = "not a whole non-negative number";
    return std::nullopt;
  }
  return v;
}

std::optional<bool> parse_bool(std::string_view s) {
  if (s == "true" || s == "on" || s == "1") return true;
  if (s == "false" || s == "off" || s == "0") return false;
  return std::nullopt;
}

// ---- AttributeReader -------------------------------------------------------------------------

const XmlAttribute* AttributeReader::optional(std::string_view name) {
  known_.push_back(name);
  return element_.attribute(name);
}

const XmlAttribute* AttributeReader::required(std::string_view name) {
  const XmlAttribute* a = optional(name);
  if (a == nullptr) {
    diags_.error(element_.loc, "missing-attribute",
                 "<" + element_.name + "> needs the attribute '" + std::string(name) + "'");
  }
  return a;
}

std::optional<double> AttributeReader::number(std::string_view name, bool is_required, const Range& range) {
  const XmlAttribute* a = is_required ? required(name) : optional(name);
  if (a == nullptr) return std::nullopt;
  std::string why;
  const auto v = parse_number(a->value, why);
  if (!v) {
    diags_.error(a->value_loc, "bad-number",
                 "invalid number " + quote(a->value) + " for '" + std::string(name) + "' of <" + element_.name +
                     ">: " + why + "; expected " + std::string(range.what));
    return std::nullopt;
  }
  if (*v < range.min || *v > range.max) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " in [%.10g, %.10g]", range.min, range.max);
    diags_.error(a->value_loc, "out-of-range",
                 "'" + std::string(name) + "' of <" + element_.name + "> is " + a->value + ": expected " +
                     std::string(range.what) + buf);
    return std::nullopt;
  }
  return v;
}

std::optional<std::uint64_t> AttributeReader::unsigned_number(std::string_view name, bool is_required,
                                                              std::uint64_t max, std::string_view what) {
  const XmlAttribute* a = is_required ? required(name) : optional(name);
  if (a == nullptr) return std::nullopt;
  std::string why;
  const auto v = parse_unsigned(a->value, why);
  if (!v) {
    // A negative or fractional time is a range error, not a syntax error, for the reader.
    std::string num_why;
    if (parse_number(a->value, num_why)) {
      diags_.error(a->value_loc, "out-of-range",
                   "'" + std::string(name) + "' of <" + element_.name + "> is " + a->value + ": expected " +
                       std::string(what) + " (a whole number >= 0)");
    } else {
      diags_.error(a->value_loc, "bad-number",
                   "invalid number " + quote(a->value) + " for '" + std::string(name) + "' of <" +
                       element_.name + ">: " + why + "; expected " + std::string(what));
    }
    return std::nullopt;
  }
  if (*v > max) {
    diags_.error(a->value_loc, "out-of-range",
                 "'" + std::string(name) + "' of <" + element_.name + "> is " + a->value + ": expected " +
                     std::string(what) + " of at most " + std::to_string(max));
    return std::nullopt;
  }
  return v;
}

std::optional<bool> AttributeReader::boolean(std::string_view name, bool is_required) {
  const XmlAttribute* a = is_required ? required(name) : optional(name);
  if (a == nullptr) return std::nullopt;
  const auto v = parse_bool(a->value);
  if (!v) {
    diags_.error(a->value_loc, "bad-enum",
                 "invalid value " + quote(a->value) + " for attribute '" + std::string(name) + "' of <" +
                     element_.name + ">: expected " + std::string(kBoolSpellings));
  }
  return v;
}

std::optional<std::string> AttributeReader::identifier(std::string_view name, bool is_required) {
  const XmlAttribute* a = is_required ? required(name) : optional(name);
  if (a == nullptr) return std::nullopt;
  const std::string& v = a->value;
  const auto head_ok = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  const auto tail_ok = [&](char c) {
    return head_ok(c) || (c >= '0' && c <= '9') || c == '.' || c == ':' || c == '-';
  };
  if (v.empty() || v.size() > 128 || !head_ok(v.front()) || !std::all_of(v.begin(), v.end(), tail_ok)) {
    diags_.error(a->value_loc, "bad-name",
                 "invalid name " + quote(v) + " for '" + std::string(name) + "' of <" + element_.name +
                     ">: expected a letter or '_' followed by letters, digits, '_', '.', ':' or '-' (at most "
                     "128)");
    return std::nullopt;
  }
  return v;
}

void AttributeReader::finish() {
  for (const auto& a : element_.attributes) {
    if (std::find(known_.begin(), known_.end(), a.name) != known_.end()) continue;
    std::string allowed;
    for (std::size_t i = 0; i < known_.size(); ++i) {
      if (std::find(known_.begin(), known_.begin() + static_cast<std::ptrdiff_t>(i), known_[i]) !=
          known_.begin() + static_cast<std::ptrdiff_t>(i)) {
        continue;
      }
      if (!allowed.empty()) allowed += ", ";
      allowed += known_[i];
    }
    const bool one = !allowed.empty() && allowed.find(',') == std::string::npos;
    diags_.error(a.loc, "unknown-attribute",
                 "unknown attribute '" + a.name + "' on <" + element_.name + ">: " +
                     (allowed.empty() ? std::string("<" + element_.name + "> takes no attributes")
                      : one           ? "the only attribute of <" + element_.name + "> is " + allowed
                                      : "the attributes of <" + element_.name + "> are " + allowed) +
                     diags_.did_you_mean(a.loc, a.name, known_));
  }
}

}  // namespace archangel::config
