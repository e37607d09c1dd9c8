#include "archangel/behaviours/table_io.hpp"

#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <archangel/config/xml.hpp>
#include <archangel/shm/capacities.hpp>

namespace archangel::behaviours {

namespace {

constexpr std::array<std::uint8_t, 8> kMagic{'A', 'R', 'C', 'H', 'T', 'B', 'L', 0};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;

// Writes primitive values little-endian.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(const std::uint8_t& v) { out_.push_back(v); }
  void u16(const std::uint16_t& v) { put(v, 2); }
  void u32(const std::uint32_t& v) { put(v, 4); }
  void u64(const std::uint64_t& v) { put(v, 8); }
  void f32(const float& v) { u32(std::bit_cast<std::uint32_t>(v)); }
  template <typename E>
  void e(const E& v) {
    u8(static_cast<std::uint8_t>(v));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  [[nodiscard]] bool ok() const { return true; }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Reads primitive values with bounds checks; after the first failure every read yields zero.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in, std::size_t base) : in_(in), base_(base) {}
  void u8(std::uint8_t& v) { v = static_cast<std::uint8_t>(get(1)); }
  void u16(std::uint16_t& v) { v = static_cast<std::uint16_t>(get(2)); }
  void u32(std::uint32_t& v) { v = static_cast<std::uint32_t>(get(4)); }
  void u64(std::uint64_t& v) { v = get(8); }
  void f32(float& v) { v = std::bit_cast<float>(static_cast<std::uint32_t>(get(4))); }
  template <typename E>
  void e(E& v) {
    v = static_cast<E>(get(1));
  }
  void str(std::string& s) {
    std::uint32_t n = 0;
    u32(n);
    if (!ok_ || n > 4096 || n > in_.size() - pos_) {
      fail("string of " + std::to_string(n) + " bytes does not fit");
      return;
    }
    s.assign(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
  }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t remaining() const { return in_.size() - pos_; }
  [[nodiscard]] std::size_t offset() const { return base_ + pos_; }
  void fail(std::string why) {
    if (ok_) error_ = "at byte " + std::to_string(offset()) + ": " + std::move(why);
    ok_ = false;
  }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  std::uint64_t get(std::size_t n) {
    if (!ok_) return 0;
    if (n > in_.size() - pos_) {
      fail("truncated: expected " + std::to_string(n) + " more bytes");
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::size_t base_;
  std::size_t pos_ = 0;
  bool ok_ = true;
  std::string error_;
};

// One description of each element's fields, used for both directions.
template <typename A, typename S>
void io_span(A& a, S& s) {
  a.u32(s.first);
  a.u32(s.count);
}
template <typename A, typename S>
void io_src(A& a, S& s) {
  a.u32(s.file);
  a.u32(s.line);
  a.u32(s.column);
}
template <typename A, typename T>
void io(A& a, T& x);

template <typename A>
void io(A& a, std::uint32_t& v) { a.u32(v); }
template <typename A>
void io(A& a, FlatPosition& p) {
  a.e(p.kind); a.e(p.reference); a.e(p.focus_ref); a.u8(p.flags); a.e(p.offset_level);
  a.f32(p.x); a.f32(p.y); a.f32(p.orientation); a.f32(p.offset_mm);
}
template <typename A>
void io(A& a, FlatTest& t) {
  a.e(t.subject); a.u8(t.flags); a.e(t.level); a.u32(t.position);
  a.f32(t.within); a.f32(t.farther); a.f32(t.x0); a.f32(t.y0); a.f32(t.x1); a.f32(t.y1); a.f32(t.probability);
}
template <typename A>
void io(A& a, FlatCondition& c) { a.u8(c.met); a.f32(c.delta); io_span(a, c.tests); }
template <typename A>
void io(A& a, FlatTransition& t) { a.e(t.kind); a.u32(t.target); io_span(a, t.conditions); }
template <typename A>
void io(A& a, FlatAction& x) {
  a.e(x.kind); a.e(x.direction); a.e(x.kick); a.u8(x.control);
  a.u32(x.position); a.f32(x.within); a.f32(x.max_speed);
}
template <typename A>
void io(A& a, FlatDraw& d) { a.e(d.kind); a.e(d.colour); a.f32(d.a); a.f32(d.b); a.f32(d.c); a.f32(d.d); }
template <typename A>
void io(A& a, FlatState& s) {
  a.u32(s.name); a.u32(s.behaviour); a.u64(s.min_exec_ns); a.u64(s.max_exec_ns);
  io_span(a, s.actions); io_span(a, s.draw); io_span(a, s.triggers); a.u32(s.next); a.u8(s.flags); io_src(a, s.src);
}
template <typename A>
void io(A& a, FlatBehaviour& b) {
  a.u32(b.name); a.u64(b.min_exec_ns); a.f32(b.base); a.f32(b.reward); a.u8(b.flags);
  io_span(a, b.conditions); io_span(a, b.children); io_span(a, b.states); a.u32(b.initial_state);
  io_span(a, b.actions); io_span(a, b.draw); a.u32(b.target_list); io_src(a, b.src);
}
template <typename A>
void io(A& a, FlatTargetList& l) { a.u32(l.owner); a.e(l.of_type); a.e(l.sort_by); a.u8(l.updatable); }

template <typename T>
std::uint32_t element_size() {
  std::vector<std::uint8_t> buf;
  Writer w(buf);
  T x{};
  io(w, x);
  return static_cast<std::uint32_t>(buf.size());
}

constexpr std::uint32_t tag(const char (&s)[5]) {
  return static_cast<std::uint32_t>(s[0]) | static_cast<std::uint32_t>(s[1]) << 8 |
         static_cast<std::uint32_t>(s[2]) << 16 | static_cast<std::uint32_t>(s[3]) << 24;
}

std::string tag_name(std::uint32_t t) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((t >> (8 * i)) & 0xFF);
    s += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  return s;
}

// Visits every section of a table in file order; `f(tag, vector, max_count)`.
template <typename TableRef, typename F>
void sections(TableRef& t, F&& f) {
  namespace cap = capacity;
  f(tag("FILE"), t.files, cap::kSourceFiles);
  f(tag("NAME"), t.names, cap::kBehaviours + cap::kStates);
  f(tag("POSN"), t.positions, cap::kPositions);
  f(tag("TEST"), t.tests, cap::kTests);
  f(tag("CTST"), t.condition_tests, cap::kTests * 4);
  f(tag("COND"), t.conditions, cap::kConditions);
  f(tag("TRAN"), t.transitions, cap::kTransitions);
  f(tag("ACTN"), t.actions, cap::kActions);
  f(tag("DRAW"), t.draw, cap::kDrawOps);
  f(tag("STAT"), t.states, cap::kStates);
  f(tag("BEHV"), t.behaviours, cap::kBehaviours);
  f(tag("CHLD"), t.children, cap::kBehaviours * 16);
  f(tag("TLST"), t.target_lists, cap::kTargetLists);
  f(tag("ROOT"), t.roots, cap::kBehaviours);
}
constexpr std::uint32_t kSectionCount = 14;

// CRC of the whole file with the CRC field read as zero: covers the header and the payload.
std::uint32_t file_crc(std::span<const std::uint8_t> bytes) {
  constexpr std::array<std::uint8_t, 4> zero{};
  std::uint32_t c = crc32(bytes.first(32));
  c = crc32(zero, c);
  return crc32(bytes.subspan(36), c);
}

void put_u32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

namespace {

// Slicing by 8 (Intel's method): kCrc[0] is the byte-at-a-time table of the reflected polynomial;
// kCrc[k][b] is the CRC of byte b followed by k zero bytes, so eight bytes fold in one step. Built
// at compile time: no static initialisation at first use.
constexpr std::array<std::array<std::uint32_t, 256>, 8> crc_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}
constexpr auto kCrc = crc_tables();

constexpr std::uint32_t le32(const std::uint8_t* p) noexcept {  // one load on this machine
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t previous) noexcept {
  std::uint32_t c = previous ^ 0xFFFFFFFFu;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; p += 8, n -= 8) {
    const std::uint32_t lo = le32(p) ^ c;
    const std::uint32_t hi = le32(p + 4);
    c = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^ kCrc[4][lo >> 24] ^
        kCrc[3][hi & 0xFFu] ^ kCrc[2][(hi >> 8) & 0xFFu] ^ kCrc[1][(hi >> 16) & 0xFFu] ^ kCrc[0][hi >> 24];
  }
  for (; n > 0; ++p, --n) c = kCrc[0][(c ^ *p) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<std::uint8_t> serialize(const Table& table) {
  std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
  Writer w(out);
  w.u32(kTableFormatVersion);
  w.u32(kByteOrderMark);
  w.u64(table.source_hash);
  w.u64(0);  // payload size, patched below
  w.u32(0);  // CRC, patched below
  w.u32(kSectionCount);
  const std::size_t payload_start = out.size();
  sections(table, [&](std::uint32_t t, const auto& vec, std::size_t) {
    using T = typename std::decay_t<decltype(vec)>::value_type;
    w.u32(t);
    w.u32(static_cast<std::uint32_t>(vec.size()));
    if constexpr (std::is_same_v<T, std::string>) {
      w.u32(0);
      for (const auto& s : vec) w.str(s);
    } else {
      w.u32(element_size<T>());
      for (auto x : vec) io(w, x);
    }
  });
  const std::uint64_t payload = out.size() - payload_start;
  for (int i = 0; i < 8; ++i) out[24 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(payload >> (8 * i));
  put_u32(out, 32, file_crc(out));
  return out;
}

bool looks_like_table(std::span<const std::uint8_t> bytes) noexcept {
  return bytes.size() >= kMagic.size() && std::equal(kMagic.begin(), kMagic.end(), bytes.begin());
}

bool is_table_file(const std::string& path) {
  std::string why;
  const auto head = config::read_file_head(path, kMagic.size(), why);
  return head && looks_like_table({reinterpret_cast<const std::uint8_t*>(head->data()), head->size()});
}

std::optional<Table> deserialize(std::span<const std::uint8_t> bytes, std::string& error) {
  if (bytes.size() < kTableHeaderBytes) {
    error = "truncated table file: " + std::to_string(bytes.size()) + " bytes, expected a " +
            std::to_string(kTableHeaderBytes) + "-byte header at least";
    return std::nullopt;
  }
  if (!looks_like_table(bytes)) {
    error = "not a behaviour table file: bad magic (expected \"ARCHTBL\\0\"; make one with archangel flatten)";
    return std::nullopt;
  }
  Reader head(bytes.subspan(8, kTableHeaderBytes - 8), 8);
  std::uint32_t version = 0;
  std::uint32_t bom = 0;
  std::uint64_t hash = 0;
  std::uint64_t payload = 0;
  std::uint32_t crc = 0;
  std::uint32_t count = 0;
  head.u32(version);
  head.u32(bom);
  head.u64(hash);
  head.u64(payload);
  head.u32(crc);
  head.u32(count);
  if (bom != kByteOrderMark) {
    error = bom == 0x04030201u ? "table file has foreign byte order: expected little-endian"
                               : "corrupt table file: bad byte-order mark";
    return std::nullopt;
  }
  if (version != kTableFormatVersion) {
    error = "table format version " + std::to_string(version) + " is not supported: expected version " +
            std::to_string(kTableFormatVersion) + " (re-run archangel flatten)";
    return std::nullopt;
  }
  if (bytes.size() > capacity::kTableFileBytes) {
    error = "table file is " + std::to_string(bytes.size()) + " bytes: expected at most " +
            std::to_string(capacity::kTableFileBytes);
    return std::nullopt;
  }
  const std::size_t have = bytes.size() - kTableHeaderBytes;
  if (payload != have) {
    error = payload > have ? "truncated table file: header says " + std::to_string(payload) +
                                 " payload bytes, file has " + std::to_string(have)
                           : "table file has " + std::to_string(have - payload) +
                                 " bytes after its declared end (oversized or concatenated)";
    return std::nullopt;
  }
  const auto body = bytes.subspan(kTableHeaderBytes);
  if (const auto actual = file_crc(bytes); actual != crc) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "corrupt table file: CRC-32 is %08X, header says %08X", actual, crc);
    error = buf;
    return std::nullopt;
  }
  if (count != kSectionCount) {
    error = "corrupt table file: " + std::to_string(count) + " sections, expected " + std::to_string(kSectionCount);
    return std::nullopt;
  }
  Table t;
  t.source_hash = hash;
  Reader r(body, kTableHeaderBytes);
  sections(t, [&](std::uint32_t want, auto& vec, std::size_t max) {
    using T = typename std::decay_t<decltype(vec)>::value_type;
    if (!r.ok()) return;
    std::uint32_t got = 0;
    std::uint32_t n = 0;
    std::uint32_t size = 0;
    r.u32(got);
    r.u32(n);
    r.u32(size);
    if (!r.ok()) return;
    if (got != want) return r.fail("expected section " + tag_name(want) + ", found " + tag_name(got));
    if (n > max) {
      return r.fail("section " + tag_name(want) + " has " + std::to_string(n) + " entries: the limit is " +
                    std::to_string(max));
    }
    if constexpr (std::is_same_v<T, std::string>) {
      if (size != 0) return r.fail("section " + tag_name(want) + ": bad element size");
      if (n > r.remaining() / 4) return r.fail("section " + tag_name(want) + " is truncated");
      vec.resize(n);
      for (auto& s : vec) r.str(s);
    } else {
      const std::uint32_t expect = element_size<T>();
      if (size != expect) {
        return r.fail("section " + tag_name(want) + ": element size " + std::to_string(size) + ", expected " +
                      std::to_string(expect));
      }
      if (static_cast<std::uint64_t>(n) * size > r.remaining()) {
        return r.fail("section " + tag_name(want) + " is truncated");
      }
      vec.resize(n);
      for (auto& x : vec) io(r, x);
    }
  });
  if (!r.ok()) {
    error = "corrupt table file " + r.error();
    return std::nullopt;
  }
  if (r.remaining() != 0) {
    error = "corrupt table file: " + std::to_string(r.remaining()) + " unused bytes after the last section";
    return std::nullopt;
  }
  if (auto problem = validate(t)) {
    error = "invalid table file: " + *problem;
    return std::nullopt;
  }
  return t;
}

bool write_table_file(const std::string& given, const Table& table, std::string& error) {
  namespace fs = std::filesystem;
  const auto bytes = serialize(table);
  // A symbolic link is kept: the file it names is replaced. What is there must be a regular file
  // (or nothing): the rename below would put the table in place of a device or a FIFO.
  std::error_code ec;
  fs::path resolved = given;
  for (int links = 0; fs::is_symlink(resolved, ec); ++links) {
    const fs::path target = fs::read_symlink(resolved, ec);
    if (ec || links == 40) {
      error = given + ": cannot follow the symbolic link: " + (ec ? ec.message() : "too many levels of links");
      return false;
    }
    resolved = target.is_absolute() ? target : resolved.parent_path() / target;
  }
  const std::string path = resolved.string();
  const fs::file_type type = fs::status(path, ec).type();
  if (type == fs::file_type::directory) {
    error = given + ": is a directory: expected the name of the table file to write";
    return false;
  }
  if (type != fs::file_type::not_found && type != fs::file_type::regular) {
    error = given + ": not a regular file (a device, FIFO or socket): a table file replaces only a regular file";
    return false;
  }
  // Written under a temporary name beside it, flushed to the disk, then renamed: a reader (a control
  // PC loading it, or after a power cut) sees the old table or the new one, never part of one.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(tmp.c_str(), "wb"), &std::fclose);
  if (!f) {
    error = path + ": cannot create (" + tmp + "): " + std::strerror(errno);
    return false;
  }
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size() &&
                       std::fflush(f.get()) == 0 && ::fsync(::fileno(f.get())) == 0;
  const int write_errno = errno;
  const bool closed = std::fclose(f.release()) == 0;
  if (!written || !closed) {
    error = path + ": write failed (" + tmp + "): " + std::strerror(written ? errno : write_errno);
    std::remove(tmp.c_str());
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = path + ": cannot rename into place: " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

std::optional<Table> read_table_file(const std::string& path, std::string& error) {
  std::string why;
  const auto data = config::read_file_bounded(path, capacity::kTableFileBytes, why);
  if (!data) {
    error = path + ": " + why;
    return std::nullopt;
  }
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(data->data()), data->size());
  auto t = deserialize(bytes, why);
  if (!t) error = path + ": " + why;
  return t;
}

}  // namespace archangel::behaviours
