// Flattening and the table file format: deduplication, round trip, and rejection of truncated,
// corrupted, oversized and crafted files.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <iterator>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>

#include "tables.hpp"
#include "test_paths.hpp"

namespace archangel::behaviours {
namespace {

Table compile_paths(const std::vector<std::string>& paths) {
  config::Diagnostics d;
  const auto set = load_behaviour_set(paths, d);
  auto t = compile(set, d);
  if (!t) throw std::runtime_error("library does not compile");
  return *t;
}

Table library_table() { return compile_paths({test::library_dir()}); }

std::string text_of(const Table& t) {
  std::ostringstream s;
  dump_text(s, t);
  return s.str();
}

TEST(Compile, SharedPositionsAndTestsAreStoredOnce) {
  config::Diagnostics d;
  const std::vector<SourceText> src{{"t.xml", R"(<behaviour name="a"><applicability>
    <condition><robot within="50"><absolute_position x="1" y="2"/><add value="0.5"/></robot></condition>
    <condition><robot within="50"><absolute_position x="1" y="2"/><add value="0.25"/></robot>
               <robot fartherThan="10"><absolute_position x="1" y="2"/></robot></condition>
  </applicability><execute><goto><absolute_position x="1" y="2"/></goto></execute></behaviour>)"}};
  const auto t = compile(parse_behaviour_set(src, d), d);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->positions.size(), 1u);
  EXPECT_EQ(t->tests.size(), 2u);  // within 50, fartherThan 10
  ASSERT_EQ(t->conditions.size(), 2u);
  EXPECT_FLOAT_EQ(t->conditions[0].delta, 0.5f);
  EXPECT_FLOAT_EQ(t->conditions[1].delta, 0.25f);
  EXPECT_EQ(t->condition_tests[t->conditions[0].tests.first], t->condition_tests[t->conditions[1].tests.first]);
  EXPECT_EQ(t->actions[0].position, 0u);
}

TEST(Compile, StatesTransitionsAndFlagsOfKickForward) {
  const Table t = compile_paths({test::library_dir() + "/goal_scoring"});
  const auto b = t.find_behaviour("kickForward");
  ASSERT_NE(b, kNoIndex);
  const FlatBehaviour& kf = t.behaviours[b];
  EXPECT_EQ(kf.min_exec_ns, 150'000'000u);
  EXPECT_NE(kf.flags & flag::kAutoReset, 0);
  ASSERT_EQ(kf.states.count, 2u);
  const FlatState& kick = t.states[kf.initial_state];
  EXPECT_EQ(t.name(kick.name), "kick");
  EXPECT_EQ(kick.min_exec_ns, 70'000'000u);
  EXPECT_EQ(kick.triggers.count, 1u);
  EXPECT_EQ(t.state_name(t.transitions[kick.next].target), "backup");
  EXPECT_EQ(t.actions[kick.actions.first].kick, KickType::forward);
  const auto root = t.find_behaviour("shooting");
  EXPECT_NE(t.behaviours[root].flags & flag::kFromChildren, 0);
  EXPECT_EQ(t.roots, (std::vector<std::uint32_t>{root}));
}

TEST(TableFile, RoundTripPreservesEverything) {
  const Table t = library_table();
  const auto bytes = serialize(t);
  std::string why;
  const auto back = deserialize(bytes, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(*back, t);
  EXPECT_EQ(text_of(*back), text_of(t));
  EXPECT_EQ(dump_json(*back), dump_json(t));
  // Serialization is deterministic.
  EXPECT_EQ(serialize(*back), bytes);
}

TEST(TableFile, EveryTruncationIsRejected) {
  const auto bytes = serialize(library_table());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::string why;
    EXPECT_FALSE(deserialize({bytes.data(), n}, why)) << "accepted a table cut at " << n;
    EXPECT_FALSE(why.empty());
  }
}

TEST(TableFile, EveryBitFlipIsRejected) {
  const auto good = serialize(library_table());
  for (std::size_t i = 0; i < good.size(); ++i) {
    auto bytes = good;
    bytes[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
    std::string why;
    EXPECT_FALSE(deserialize(bytes, why)) << "accepted a flip in byte " << i;
  }
}

TEST(TableFile, OversizedAndForeignFilesAreRejectedWithTheReason) {
  const auto good = serialize(library_table());
  std::string why;
  auto longer = good;
  longer.push_back(0);
  EXPECT_FALSE(deserialize(longer, why));
  EXPECT_NE(why.find("1 bytes after its declared end"), std::string::npos) << why;

  auto wrong_magic = good;
  wrong_magic[0] = 'X';
  EXPECT_FALSE(deserialize(wrong_magic, why));
  EXPECT_NE(why.find("bad magic"), std::string::npos) << why;

  auto version = good;
  version[8] = 9;
  EXPECT_FALSE(deserialize(version, why));
  EXPECT_NE(why.find("version 9 is not supported"), std::string::npos) << why;

  auto big_endian = good;
  std::swap(big_endian[12], big_endian[15]);
  std::swap(big_endian[13], big_endian[14]);
  EXPECT_FALSE(deserialize(big_endian, why));
  EXPECT_NE(why.find("foreign byte order"), std::string::npos) << why;

  auto huge = good;
  huge[31] = 0x7F;  // payload size near 2^63
  EXPECT_FALSE(deserialize(huge, why));
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
}

// A file edited after it was written (a bad writer, a hostile file) with its payload size and CRC
// made right again (test::resealed): the section reader says at which byte, and of which section,
// what is wrong.
using test::resealed;
std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
void set_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

TEST(TableFile, CorruptSectionsUnderAValidCrcSayWhereAndWhat) {
  const auto good = serialize(library_table());
  std::string why;
  ASSERT_TRUE(deserialize(resealed(good), why)) << why;  // resealing alone changes nothing
  // The first section of fixed-size elements (a section: tag, entries, element size, then the
  // elements; strings, of element size 0, each with its length first).
  std::size_t first = kTableHeaderBytes;
  while (u32_at(good, first + 8) == 0) {
    std::size_t at = first + 12;
    for (std::uint32_t n = u32_at(good, first + 4); n > 0; --n) at += 4 + u32_at(good, at);
    first = at;
    ASSERT_LT(first + 12, good.size());
  }
  const std::string tag(good.begin() + static_cast<std::ptrdiff_t>(first),
                        good.begin() + static_cast<std::ptrdiff_t>(first) + 4);
  const std::uint32_t size = u32_at(good, first + 8);

  auto count = good;
  set_u32(count, 36, 13);
  EXPECT_FALSE(deserialize(resealed(count), why));
  EXPECT_NE(why.find("13 sections, expected 14"), std::string::npos) << why;

  auto renamed = good;
  renamed[first] = 'Q';
  EXPECT_FALSE(deserialize(resealed(renamed), why));
  EXPECT_NE(why.find("at byte " + std::to_string(first + 12) + ": expected section " + tag + ", found Q" +
                     tag.substr(1)),
            std::string::npos)
      << why;

  auto element = good;
  set_u32(element, first + 8, size + 4);
  EXPECT_FALSE(deserialize(resealed(element), why));
  EXPECT_NE(why.find("section " + tag + ": element size " + std::to_string(size + 4) + ", expected " +
                     std::to_string(size)),
            std::string::npos)
      << why;

  auto many = good;
  set_u32(many, first + 4, 0x7FFFFFFF);
  EXPECT_FALSE(deserialize(resealed(many), why));
  EXPECT_NE(why.find("section " + tag + " has 2147483647 entries: the limit is "), std::string::npos) << why;

  auto cut = good;  // the last section loses its last byte; the header is made to agree
  cut.pop_back();
  EXPECT_FALSE(deserialize(resealed(cut), why));
  EXPECT_NE(why.find("corrupt table file at byte "), std::string::npos) << why;
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;

  auto longer = good;
  longer.insert(longer.end(), {1, 2, 3});
  EXPECT_FALSE(deserialize(resealed(longer), why));
  EXPECT_NE(why.find("3 unused bytes after the last section"), std::string::npos) << why;
}

// serialize() writes a correct CRC, so a table edited in memory gives a file whose only fault is
// the edited index: the loader's bounds checks, not the CRC, must catch it.
std::vector<std::uint8_t> with_fixed_crc(const Table& t) { return serialize(t); }

TEST(TableFile, CraftedIndicesWithAValidCrcAreRejected) {
  const Table good = library_table();
  std::string why;
  {
    Table t = good;
    t.children[0] = static_cast<std::uint32_t>(t.behaviours.size());
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("child 0: behaviour index out of range"), std::string::npos) << why;
  }
  {
    Table t = good;
    t.tests[0].position = 1'000'000;
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("test 0: position index out of range"), std::string::npos) << why;
  }
  {
    Table t = good;
    t.behaviours[0].conditions = {static_cast<std::uint32_t>(t.conditions.size()), 2};
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("span out of range"), std::string::npos) << why;
  }
  {
    Table t = good;
    // A cycle: the first root lists itself.
    const auto r = t.roots[0];
    t.behaviours[r].children = {0, 1};
    t.children[0] = r;
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_FALSE(why.empty());
  }
  {
    Table t = good;
    t.positions[0].reference = static_cast<Reference>(200);
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("enumerated value out of range"), std::string::npos) << why;
  }
  {
    Table t = good;
    t.tests[0].within = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("not finite"), std::string::npos) << why;
  }
  {
    // Finite, but no place XML allows: a goto there would overflow the planner's grid arithmetic.
    Table t = good;
    t.positions[0].x = 1e30F;
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("position 0: number is not finite or beyond 2e6"), std::string::npos) << why;
  }
  {
    Table t = good;
    const auto s = t.behaviours[t.find_behaviour("kickForward")].states.first;
    t.transitions[t.states[s].next].target = static_cast<std::uint32_t>(t.states.size() - 1);  // another behaviour's
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("does not name a state of the same behaviour"), std::string::npos) << why;
  }
  {
    // A state's trigger_child is checked against its behaviour's children: with that behaviour's
    // span of children far out of range, the check must not read there (found by fuzz_table_file:
    // the states were checked before the behaviours' spans).
    Table t = good;
    const auto b = t.find_behaviour("kickForward");
    const auto s = t.behaviours[b].states.first;
    ASSERT_GT(t.states[s].triggers.count, 0u);
    FlatTransition& x = t.transitions[t.states[s].triggers.first];
    x.kind = FlatTransitionKind::trigger_child;
    x.target = 0;
    t.behaviours[b].children = {0x7FFF'0000u, 4};
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("behaviour " + std::to_string(b) + ": span out of range"), std::string::npos) << why;
  }
  // Names come from XML, so they are UTF-8; one that is not is a corrupt table (found by
  // fuzz_table_file: the JSON dump threw on it).
  for (const std::string bad : {"\xff", "a\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    Table t = good;
    t.names[0] = bad;
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find("name 0: not UTF-8"), std::string::npos) << why;
  }
  Table t = good;
  t.names[0] = "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96";  // é, €, a robot face
  EXPECT_TRUE(deserialize(with_fixed_crc(t), why)) << why;
}

// Each check of a loaded table names the element and what is wrong with it: a crafted or corrupt
// file (its CRC made right) is refused with that, one corruption at a time.
TEST(TableFile, EachCorruptionIsNamedWithTheElementAndWhatIsWrong) {
  const Table good = library_table();
  ASSERT_FALSE(good.draw.empty());
  ASSERT_FALSE(good.target_lists.empty());
  const auto first = [](const auto& items, const auto& pred) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (pred(items[i])) return i;
    }
    throw std::runtime_error("the library has none");
  };
  const std::size_t distance = first(good.tests, [](const FlatTest& x) { return (x.flags & flag::kWithin) != 0; });
  const std::size_t with_states = first(good.behaviours, [](const FlatBehaviour& b) { return b.states.count > 0; });
  const std::size_t owner =
      first(good.behaviours, [](const FlatBehaviour& b) { return (b.flags & flag::kOwnsTargetList) != 0; });
  const std::size_t triggering = first(good.states, [](const FlatState& x) { return x.triggers.count > 0; });
  const auto elsewhere = static_cast<std::uint32_t>(
      first(good.states, [&](const FlatState& x) { return x.behaviour != good.states[triggering].behaviour; }));
  const auto n = [](std::size_t i) { return std::to_string(i); };
  const std::pair<std::function<void(Table&)>, std::string> cases[] = {
      {[](Table& t) { t.tests[0].subject = static_cast<decltype(t.tests[0].subject)>(200); },
       "test 0: enumerated value out of range"},
      {[&](Table& t) { t.tests[distance].position = kNoIndex; }, "test " + n(distance) + ": a distance test without a position"},
      {[](Table& t) { t.tests[0].probability = 2; }, "test 0: number out of range"},
      {[](Table& t) { t.actions[0].kick = static_cast<KickType>(200); }, "action 0: enumerated value out of range"},
      {[](Table& t) { t.actions[0].within = -1; }, "action 0: number out of range"},
      {[](Table& t) { t.draw[0].a = std::numeric_limits<float>::infinity(); },
       "draw primitive 0: not finite or beyond 2e6"},
      {[](Table& t) { t.target_lists[0].updatable = 2; }, "target list 0: bad value"},
      {[&](Table& t) { t.behaviours[with_states].initial_state = t.behaviours[with_states].states.end(); },
       "behaviour " + n(with_states) + ": initial state outside its states"},
      {[](Table& t) { t.behaviours[0].base = 1.5F; }, "behaviour 0: applicability or reward out of [0, 1]"},
      {[&](Table& t) { t.behaviours[owner].flags &= static_cast<std::uint8_t>(~flag::kOwnsTargetList); },
       "behaviour " + n(owner) + ": target list does not match its owner"},
      {[](Table& t) { t.states[0].actions = {0x7FFF'0000u, 1}; }, "state 0: span out of range"},
      {[&](Table& t) { t.transitions[t.states[triggering].triggers.first].target = elsewhere; },
       "state " + n(triggering) + ": trigger target outside its behaviour"},
  };
  for (const auto& [corrupt, said] : cases) {
    Table t = good;
    corrupt(t);
    EXPECT_EQ(validate(t).value_or("(valid)"), said);
    std::string why;
    EXPECT_FALSE(deserialize(with_fixed_crc(t), why));
    EXPECT_NE(why.find(said), std::string::npos) << why;
  }
  EXPECT_EQ(validate(good), std::nullopt);
}

// File names are whatever the file system holds: the JSON dump replaces what is not UTF-8
// (U+FFFD) rather than failing.
TEST(TableFile, TheJsonDumpTakesFileNamesThatAreNotUtf8) {
  Table t = library_table();
  t.files[0] = "behaviours/\xe9t\xe9.xml";  // Latin-1
  const std::string json = dump_json(t);
  EXPECT_NE(json.find("behaviours/\xef\xbf\xbdt\xef\xbf\xbd.xml"), std::string::npos);
}

TEST(TableFile, WritesAtomicallyAndReadsBack) {
  const Table t = library_table();
  const std::string path = ::testing::TempDir() + "/library.atbl";
  std::string why;
  ASSERT_TRUE(write_table_file(path, t, why)) << why;
  const auto back = read_table_file(path, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(*back, t);
  EXPECT_FALSE(read_table_file(path + ".missing", why));
  EXPECT_NE(why.find("cannot open"), std::string::npos);
}

// A table that cannot be written is said under the name asked for, and leaves nothing behind: the
// old table stays whole, and no temporary file is left beside it.
TEST(TableFile, AFailedWriteSaysTheFileAskedForAndLeavesNothingBehind) {
  namespace fs = std::filesystem;
  const Table t = library_table();
  std::string why;
  EXPECT_FALSE(write_table_file("/nonexistent/dir/x.atbl", t, why));
  EXPECT_EQ(why.rfind("/nonexistent/dir/x.atbl: cannot create (", 0), 0U) << why;
  EXPECT_NE(why.find("No such file or directory"), std::string::npos) << why;
  const fs::path dir = fs::path(::testing::TempDir()) / "table-into-a-directory";
  fs::remove_all(dir);
  fs::create_directories(dir / "x.atbl");
  EXPECT_FALSE(write_table_file((dir / "x.atbl").string(), t, why));
  EXPECT_EQ(why, (dir / "x.atbl").string() + ": is a directory: expected the name of the table file to write");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "only x.atbl/ is left";
  // A device or a FIFO is not replaced by the table (as root, the rename would put a file in the
  // place of /dev/null).
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_FALSE(write_table_file((dir / "fifo").string(), t, why));
  EXPECT_EQ(why, (dir / "fifo").string() + ": not a regular file (a device, FIFO or socket): a table file replaces "
                                           "only a regular file");
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2) << "x.atbl/ and fifo";
  // A symbolic link stays: the file it names gets the table, made when it is not there yet.
  fs::create_symlink("target.atbl", dir / "link.atbl");
  ASSERT_TRUE(write_table_file((dir / "link.atbl").string(), t, why)) << why;
  EXPECT_TRUE(fs::is_symlink(dir / "link.atbl"));
  ASSERT_TRUE(read_table_file((dir / "target.atbl").string(), why)) << why;
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  EXPECT_FALSE(write_table_file((dir / "loop_a").string(), t, why));
  EXPECT_EQ(why, (dir / "loop_a").string() + ": cannot follow the symbolic link: too many levels of links");
  fs::remove_all(dir);
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
}

// Slicing by 8 is the bit-at-a-time definition, at every length, start and split into pieces.
TEST(Crc32, EightBytesAtATimeIsTheBitwiseDefinition) {
  const auto bitwise = [](std::span<const std::uint8_t> bytes, std::uint32_t previous) {
    std::uint32_t crc = ~previous;
    for (const std::uint8_t b : bytes) {
      crc ^= b;
      for (int i = 0; i < 8; ++i) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
  };
  std::vector<std::uint8_t> data(300);
  std::uint32_t x = 12345;
  for (auto& b : data) {
    x = x * 1103515245u + 12345u;
    b = static_cast<std::uint8_t>(x >> 16);
  }
  const std::span<const std::uint8_t> all(data);
  for (std::size_t start = 0; start < 9; ++start) {
    for (std::size_t n = 0; start + n <= data.size(); n += (n < 40 ? 1 : 37)) {
      const auto piece = all.subspan(start, n);
      ASSERT_EQ(crc32(piece), bitwise(piece, 0)) << "start " << start << ", " << n << " bytes";
      const std::size_t cut = n / 3;
      EXPECT_EQ(crc32(piece.subspan(cut), crc32(piece.first(cut))), bitwise(piece, 0)) << "in two pieces";
    }
  }
}

}  // namespace
}  // namespace archangel::behaviours
