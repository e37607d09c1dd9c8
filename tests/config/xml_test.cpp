// The XML reading layer: locations, limits, refusal of entities and DTDs, encoding checks, strict
// value parsing and the diagnostics sink.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <archangel/config/diagnostics.hpp>
#include <archangel/shm/capacities.hpp>
#include <archangel/config/xml.hpp>
#include <nlohmann/json.hpp>

namespace archangel::config {
namespace {

struct Parsed {
  Diagnostics diags;
  std::optional<XmlDocument> doc;
};

std::unique_ptr<Parsed> parse(const std::string& text, const XmlLimits& limits = XmlLimits::defaults()) {
  auto p = std::make_unique<Parsed>();
  const auto file = p->diags.add_file("t.xml");
  p->doc = parse_xml(text, file, p->diags, limits);
  return p;
}

std::string first_error(const Parsed& p) {
  const auto all = p.diags.sorted();
  return all.empty() ? std::string() : format_gcc(all.front());
}

TEST(XmlReader, ElementsAndAttributesCarryLineAndColumn) {
  const auto p = parse("<a>\n  <b  x=\"1\"\n     yy='2'/>\n</a>\n");
  ASSERT_TRUE(p->doc);
  const auto& root = p->doc->root();
  EXPECT_EQ(root.name, "a");
  EXPECT_EQ(root.loc, (Location{1, 1, 1}));
  ASSERT_EQ(root.children.size(), 1u);
  const auto& b = p->doc->child(root, 0);
  EXPECT_EQ(b.loc, (Location{1, 2, 3}));
  ASSERT_EQ(b.attributes.size(), 2u);
  EXPECT_EQ(b.attributes[0].loc, (Location{1, 2, 7}));
  EXPECT_EQ(b.attributes[0].value_loc, (Location{1, 2, 10}));
  EXPECT_EQ(b.attributes[1].name, "yy");
  EXPECT_EQ(b.attributes[1].loc, (Location{1, 3, 6}));
  EXPECT_EQ(b.attributes[1].value_loc, (Location{1, 3, 10}));
  EXPECT_EQ(b.parent, 0u);
}

// A document on one line (generated or minified) is located element by element as well; the
// count goes on from the last place asked for (it restarted at the line's start for each, so such
// a file of 4 MB took minutes), and must land where counting from the start lands.
TEST(XmlReader, ColumnsOnOneLongLineAreCountedOnFromTheLastPlace) {
  constexpr std::uint32_t kElements = 30000;
  std::string text = "<a>";
  for (std::uint32_t i = 0; i < kElements; ++i) text += "<b x=\"\xC3\xA9\"/>";  // 10 code points, 11 bytes
  const auto p = parse(text + "</a>");
  ASSERT_TRUE(p->doc) << first_error(*p);
  const auto& root = p->doc->root();
  ASSERT_EQ(root.children.size(), kElements);
  for (std::uint32_t i = 0; i < kElements; i += 997) {
    const auto& b = p->doc->child(root, i);
    EXPECT_EQ(b.loc, (Location{1, 1, 4 + 10 * i})) << i;
    ASSERT_EQ(b.attributes.size(), 1u);
    EXPECT_EQ(b.attributes[0].loc, (Location{1, 1, 4 + 10 * i + 3})) << i;
    EXPECT_EQ(b.attributes[0].value_loc, (Location{1, 1, 4 + 10 * i + 6})) << i;
  }
  const auto last = parse(text + "<c/></a>\n<d/>");  // an error after it, on the next line
  EXPECT_EQ(first_error(*last),
            "t.xml:2:1: error: content after the root element: expected the end of the file (a file has exactly one "
            "root element) [xml-malformed]");
}

TEST(XmlReader, ColumnsCountCodePointsNotBytes) {
  // "é" is two bytes; the element after it is at column 6, not 7.
  const auto p = parse("<a>é  <b/></a>");
  ASSERT_TRUE(p->doc);
  EXPECT_EQ(p->doc->child(p->doc->root(), 0).loc.column, 7u);
  const auto q = parse("<a>éé<b/></a>");
  ASSERT_TRUE(q->doc);
  EXPECT_EQ(q->doc->child(q->doc->root(), 0).loc.column, 6u);
}

TEST(XmlReader, TextIsCollectedWithItsLocation) {
  const auto p = parse("<a>\n   hello <![CDATA[world]]>\n</a>");
  ASSERT_TRUE(p->doc);
  EXPECT_EQ(p->doc->root().text, "hello world");
  EXPECT_EQ(p->doc->root().text_loc, (Location{1, 2, 4}));
}

TEST(XmlReader, PredefinedEntitiesAndCharacterReferencesAreExpanded) {
  const auto p = parse("<a v=\"&lt;&amp;&#65;&#x42;\"/>");
  ASSERT_TRUE(p->doc);
  EXPECT_EQ(p->doc->root().attributes[0].value, "<&AB");
}

TEST(XmlReader, AcceptsByteOrderMarkCommentsAndExternalDoctypeWithoutLoadingIt) {
  const auto p = parse("\xEF\xBB\xBF<?xml version=\"1.0\"?>\n<!DOCTYPE a SYSTEM \"/nonexistent/x.dtd\">\n<!-- c -->\n<a/>");
  ASSERT_TRUE(p->doc) << first_error(*p);
  EXPECT_EQ(p->diags.errors(), 0u);
}

TEST(XmlReader, RefusesInternalSubsetAndEveryEntityDeclaration) {
  const auto p = parse("<!DOCTYPE a [<!ENTITY x \"y\">]>\n<a>&x;</a>");
  EXPECT_FALSE(p->doc);
  EXPECT_NE(first_error(*p).find("internal DTD subset"), std::string::npos) << first_error(*p);
}

TEST(XmlReader, RefusesUndeclaredEntityEvenWithExternalDoctype) {
  const auto p = parse("<!DOCTYPE a SYSTEM \"x.dtd\">\n<a>\n  &boom;</a>");
  EXPECT_FALSE(p->doc);
  EXPECT_EQ(first_error(*p).substr(0, 10), "t.xml:3:3:") << first_error(*p);
}

TEST(XmlReader, DepthLimitIsExact) {
  XmlLimits limits = XmlLimits::defaults();
  limits.max_depth = 4;
  EXPECT_TRUE(parse("<a><b><c><d/></c></b></a>", limits)->doc);
  const auto p = parse("<a><b><c><d><e/></d></c></b></a>", limits);
  EXPECT_FALSE(p->doc);
  EXPECT_NE(first_error(*p).find("t.xml:1:13: error: elements nested deeper than 4"), std::string::npos)
      << first_error(*p);
}

TEST(XmlReader, ElementAttributeAndSizeLimits) {
  XmlLimits limits = XmlLimits::defaults();
  limits.max_elements = 3;
  EXPECT_TRUE(parse("<a><b/><c/></a>", limits)->doc);
  EXPECT_FALSE(parse("<a><b/><c/><d/></a>", limits)->doc);
  limits = XmlLimits::defaults();
  limits.max_attributes = 2;
  EXPECT_TRUE(parse("<a x='1' y='2'/>", limits)->doc);
  EXPECT_FALSE(parse("<a x='1' y='2' z='3'/>", limits)->doc);
  limits = XmlLimits::defaults();
  limits.max_bytes = 10;
  const auto p = parse("<a>0123456789</a>", limits);
  EXPECT_FALSE(p->doc);
  EXPECT_NE(first_error(*p).find("expected at most 10"), std::string::npos);
}

TEST(XmlReader, LocatesInvalidUtf8AndControlBytes) {
  EXPECT_EQ(first_error(*parse("<a>\n ok \xC3\x28</a>")).substr(0, 10), "t.xml:2:5:");
  EXPECT_NE(first_error(*parse("<a>\x01</a>")).find("control byte 0x01"), std::string::npos);
  EXPECT_NE(first_error(*parse("<a>\xED\xA0\x80</a>")).find("invalid UTF-8"), std::string::npos);  // surrogate
  EXPECT_NE(first_error(*parse("<a>\xF0\x9F\x98</a>")).find("invalid UTF-8"), std::string::npos);  // truncated
  EXPECT_TRUE(parse("<a>\xF0\x9F\x98\x80 \t</a>")->doc);                                           // emoji ok
}

TEST(XmlReader, EmptyAndMalformedInputSayWhatWasExpected) {
  EXPECT_EQ(first_error(*parse("")),
            "t.xml:1:1: error: empty file: expected an XML document with a root element [xml-empty]");
  EXPECT_EQ(first_error(*parse("<a>\n<b>\n</a>")),
            "t.xml:3:1: error: mismatched closing tag: expected </b> to close <b> from line 2 [xml-malformed]");
  EXPECT_EQ(first_error(*parse("<a>\n<b>")),
            "t.xml:2:4: error: unexpected end of file: expected </b> to close <b> from line 2 [xml-malformed]");
}

// Each way a file can be malformed is said with where, and what was expected there.
TEST(XmlReader, EachMalformationSaysWhatWasExpectedWhere) {
  EXPECT_EQ(first_error(*parse("  \n ")),
            "t.xml:1:1: error: empty file: expected an XML document with a root element [xml-empty]");
  const std::pair<const char*, const char*> cases[] = {
      {"<a x='1' x='2'/>", "t.xml:1:10: error: duplicate attribute: each attribute may appear once per element"},
      {"<a/>\n<b/>", "t.xml:2:1: error: content after the root element: expected the end of the file (a file has "
                     "exactly one root element)"},
      {"<a>&#0;</a>", "t.xml:1:4: error: invalid character reference: expected &#N; or &#xH; naming a character "
                      "XML allows"},
      {"<a><![CDATA[x</a>", "t.xml:1:18: error: unclosed CDATA section: expected ]]> before the end of the file"},
      {"<a><?xml version='1.0'?></a>", "t.xml:1:4: error: XML declaration (<?xml ...?>) is only allowed at the "
                                       "very start of the file"},
      {"<?xml encoding='UTF-8'?><a/>", "t.xml:1:7: error: malformed XML declaration: expected <?xml "
                                       "version=\"1.0\" encoding=\"UTF-8\"?>"},
      {"<a\n", "t.xml:1:1: error: unclosed tag: expected '>' or '/>' before the end of the file"},
      {"<a></a", "t.xml:1:4: error: unclosed tag: expected '>' or '/>' before the end of the file"},
      {"<a>\n < b/></a>", "t.xml:2:3: error: not well-formed XML: '<' must start a tag name, a comment or "
                          "</closing-tag> (&lt; writes one in text)"},
      {"<a>fish & chips</a>", "t.xml:1:10: error: not well-formed XML: '&' must start &amp;, &lt;, &gt;, &quot;, "
                              "&apos; or &#...; (&amp; writes one in text)"},
      {"<a x=1/>", "t.xml:1:6: error: not well-formed XML: expected a quoted attribute value (\"...\" or '...')"},
      {"<a><!DOCTYPE x></a>", "t.xml:1:6: error: not well-formed XML: '<!' must start a comment <!-- ... --> or a "
                              "CDATA section <![CDATA[ ... ]]> here (a <!DOCTYPE ...> comes before the root element "
                              "only)"},
      {"<a>]]></a>", "t.xml:1:6: error: not well-formed XML: ']]>' may not appear in text: write ]]&gt;"},
  };
  for (const auto& [text, said] : cases) {
    EXPECT_EQ(first_error(*parse(text)), std::string(said) + " [xml-malformed]") << text;
  }
  // Text of another declared encoding is read as the UTF-8 it must be (its bytes are checked as such).
  EXPECT_TRUE(parse("<?xml version='1.0' encoding='ISO-8859-1'?><a>plain</a>")->doc);
}

TEST(XmlReader, ReadsFilesAndReportsMissingOnes) {
  Diagnostics diags;
  EXPECT_FALSE(read_xml_file("/nonexistent/dir/file.xml", diags));
  ASSERT_EQ(diags.errors(), 1u);
  EXPECT_EQ(format_gcc(diags.sorted()[0]),
            "/nonexistent/dir/file.xml: error: cannot open: No such file or directory [io]");
}

// A path with one misspelt part is answered with the path that is there.
TEST(XmlReader, AMissingPathWithOneMisspeltPartIsAnsweredWithThePathThatIsThere) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "xml-path-hint";
  fs::remove_all(dir);
  fs::create_directories(dir / "library" / "goal_scoring");
  std::ofstream((dir / "library" / "goal_scoring" / "kickForward.xml").string()) << "<behaviour/>";
  const std::string d = dir.string();
  const std::string meant = d + "/library/goal_scoring/kickForward.xml";
  EXPECT_EQ(missing_path_hint(d + "/libary/goal_scoring/kickForward.xml"), "; did you mean '" + meant + "'?");
  EXPECT_EQ(missing_path_hint(d + "/library/goal_scorin/kickForward.xml"), "; did you mean '" + meant + "'?");
  EXPECT_EQ(missing_path_hint(d + "/library/goal_scoring/kickforwad.xml"), "; did you mean '" + meant + "'?");
  EXPECT_EQ(missing_path_hint(d + "/library/goal_scorin"), "; did you mean '" + d + "/library/goal_scoring'?");
  // Two parts wrong, a part near nothing, a path that is there: nothing guessed.
  EXPECT_EQ(missing_path_hint(d + "/libary/goal_scorin/kickForward.xml"), "");
  EXPECT_EQ(missing_path_hint(d + "/library/passing"), "");
  // A file's extension is not part of its likeness: "nope.xml" is not near "more.xml".
  std::ofstream((dir / "more.xml").string()) << "<archangel/>";
  EXPECT_EQ(missing_path_hint(d + "/nope.xml"), "");
  EXPECT_EQ(missing_path_hint(d + "/moer.xml"), "; did you mean '" + d + "/more.xml'?");
  EXPECT_EQ(missing_path_hint(d + "/more.xm"), "");
  EXPECT_EQ(missing_path_hint(meant), "");
  // The readers say it where a file is not there.
  Diagnostics diags;
  EXPECT_FALSE(read_xml_file(d + "/library/goal_scoring/kickForwad.xml", diags));
  ASSERT_EQ(diags.errors(), 1u);
  EXPECT_EQ(diags.sorted()[0].message, "cannot open: No such file or directory; did you mean '" + meant + "'?");
  fs::remove_all(dir);
}

TEST(XmlReader, RefusesWhatIsNotARegularFileWithoutBlocking) {
  // A FIFO nobody writes to would block a plain open() forever; a device never ends.
  char dir[] = "/tmp/archangel-xml-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string fifo = std::string(dir) + "/fifo.xml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo, std::string("/dev/zero"), std::string(dir)}) {
    Diagnostics diags;
    EXPECT_FALSE(read_xml_file(path, diags)) << path;
    ASSERT_EQ(diags.errors(), 1u) << path;
    const std::string msg = format_gcc(diags.sorted()[0]);
    EXPECT_NE(msg.find(path + ": error: "), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("not a regular file") != std::string::npos || msg.find("is a directory") != std::string::npos)
        << msg;
  }
  std::string why;
  EXPECT_FALSE(read_file_head(fifo, 16, why));
  EXPECT_NE(why.find("not a regular file"), std::string::npos) << why;
  std::remove(fifo.c_str());
  rmdir(dir);
}

TEST(XmlReader, RefusesAFileLargerThanTheLimitBeforeParsing) {
  char path[] = "/tmp/archangel-big-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  const std::string chunk(1 << 20, ' ');
  for (int i = 0; i < 3; ++i) ASSERT_EQ(write(fd, chunk.data(), chunk.size()), static_cast<ssize_t>(chunk.size()));
  close(fd);
  Diagnostics diags;
  XmlLimits limits;
  limits.max_bytes = 2 << 20;
  EXPECT_FALSE(read_xml_file(path, diags, nullptr, limits));
  ASSERT_EQ(diags.errors(), 1u);
  EXPECT_NE(format_gcc(diags.sorted()[0]).find("file is larger than 2097152 bytes [io]"), std::string::npos);
  std::remove(path);
}

TEST(Values, NumbersParseWholeAndFinite) {
  std::string why;
  EXPECT_EQ(parse_number("1", why), 1.0);
  EXPECT_EQ(parse_number("-2.5", why), -2.5);
  EXPECT_EQ(parse_number("+3", why), 3.0);
  EXPECT_EQ(parse_number("1e3", why), 1000.0);
  EXPECT_EQ(parse_number(".5", why), 0.5);
  for (const char* bad : {"", " 1", "1 ", "nan", "NaN", "inf", "-infinity", "0x10", "1e400", "1..2", "--1", "1e",
                          "1,5", "five"}) {
    EXPECT_FALSE(parse_number(bad, why)) << bad;
  }
  EXPECT_FALSE(parse_number("1e400", why));
  EXPECT_EQ(why, "number out of range");
}

TEST(Values, UnsignedAndBooleans) {
  std::string why;
  EXPECT_EQ(parse_unsigned("5000000", why), 5000000u);
  EXPECT_FALSE(parse_unsigned("-1", why));
  EXPECT_FALSE(parse_unsigned("1.5", why));
  EXPECT_FALSE(parse_unsigned("99999999999999999999999", why));
  for (const char* t : {"true", "on", "1"}) EXPECT_EQ(parse_bool(t), true) << t;
  for (const char* f : {"false", "off", "0"}) EXPECT_EQ(parse_bool(f), false) << f;
  for (const char* x : {"yes", "True", "", "2"}) EXPECT_FALSE(parse_bool(x)) << x;
}

TEST(AttributeReader, ReportsMissingUnknownMalformedAndOutOfRange) {
  const auto p = parse("<e a='1' b='x' c='7' d='maybe' zz='?'/>");
  ASSERT_TRUE(p->doc);
  Diagnostics& d = p->diags;
  AttributeReader r(p->doc->root(), d);
  EXPECT_EQ(r.number("a", true, {0, 10, "a thing"}), 1.0);
  EXPECT_FALSE(r.number("b", true, {0, 10, "a thing"}));
  EXPECT_FALSE(r.number("c", true, {0, 5, "a thing"}));
  EXPECT_FALSE(r.boolean("d", false));
  EXPECT_FALSE(r.required("missing"));
  r.finish();
  std::vector<std::string> lines;
  for (const auto& x : d.sorted()) lines.push_back(format_gcc(x));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t.xml:1:1: error: <e> needs the attribute 'missing' [missing-attribute]");
  EXPECT_EQ(lines[1],
            "t.xml:1:13: error: invalid number 'x' for 'b' of <e>: not a decimal number; expected a thing [bad-number]");
  EXPECT_EQ(lines[2], "t.xml:1:19: error: 'c' of <e> is 7: expected a thing in [0, 5] [out-of-range]");
  EXPECT_EQ(lines[3],
            "t.xml:1:25: error: invalid value 'maybe' for attribute 'd' of <e>: expected true, false, on, off, 1 or 0 "
            "[bad-enum]");
  EXPECT_EQ(lines[4],
            "t.xml:1:32: error: unknown attribute 'zz' on <e>: the attributes of <e> are a, b, c, d, missing "
            "[unknown-attribute]");
}

TEST(AttributeReader, AMisspelledNameOrValueGetsTheNearestKnownOne) {
  const auto p = parse("<e fartherthan='1' farther_than='2' withn='3' colour='gren' kind='purple' zzzz='4'/>");
  ASSERT_TRUE(p->doc);
  Diagnostics& d = p->diags;
  AttributeReader r(p->doc->root(), d);
  (void)r.optional("within");
  (void)r.optional("fartherThan");
  enum class Colour : std::uint8_t { green, grey };
  static constexpr EnumName<Colour> kColours[] = {{"green", Colour::green}, {"grey", Colour::grey}};
  EXPECT_FALSE(r.enumeration<Colour>("colour", false, kColours));
  EXPECT_FALSE(r.enumeration<Colour>("kind", false, kColours));
  r.finish();
  std::vector<std::string> lines;
  for (const auto& x : d.sorted()) lines.push_back(x.message);
  ASSERT_EQ(lines.size(), 6u);
  // Case does not count as a difference, so the other case is the nearest of all.
  EXPECT_EQ(lines[0],
            "unknown attribute 'fartherthan' on <e>: the attributes of <e> are within, fartherThan, colour, kind; "
            "did you mean 'fartherThan'?");
  EXPECT_EQ(lines[1],
            "unknown attribute 'farther_than' on <e>: the attributes of <e> are within, fartherThan, colour, kind; "
            "did you mean 'fartherThan'?");
  EXPECT_EQ(lines[2],
            "unknown attribute 'withn' on <e>: the attributes of <e> are within, fartherThan, colour, kind; "
            "did you mean 'within'?");
  EXPECT_EQ(lines[3], "invalid value 'gren' for attribute 'colour' of <e>: expected green or grey; did you mean 'green'?");
  // Nothing near: nothing guessed.
  EXPECT_EQ(lines[4], "invalid value 'purple' for attribute 'kind' of <e>: expected green or grey");
  EXPECT_EQ(lines[5], "unknown attribute 'zzzz' on <e>: the attributes of <e> are within, fartherThan, colour, kind");
}

TEST(AttributeReader, AnElementWithOneAttributeSaysItIsTheOnlyOne) {
  const auto p = parse("<e mett='1'/>");
  ASSERT_TRUE(p->doc);
  AttributeReader r(p->doc->root(), p->diags);
  (void)r.optional("met");
  r.finish();
  ASSERT_EQ(p->diags.sorted().size(), 1u);
  EXPECT_EQ(p->diags.sorted().front().message,
            "unknown attribute 'mett' on <e>: the only attribute of <e> is met; did you mean 'met'?");
}

TEST(Diagnostics, TheNearestNameIsWithinAThirdOfItsLength) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("Ball", "ball"), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("sede", "seed"), 1u) << "two neighbours swapped are one edit";
  EXPECT_EQ(edit_distance("verison", "version"), 1u);
  EXPECT_EQ(edit_distance("ca", "abc"), 3u) << "a swapped pair is not edited again";
  Diagnostics d;
  const Location at{d.add_file("t.xml"), 1, 1};
  const std::vector<std::string_view> names{"robot_kind", "robot", "field"};
  EXPECT_EQ(d.did_you_mean(at, "robot_knd", names), "; did you mean 'robot_kind'?");
  EXPECT_EQ(d.did_you_mean(at, "robt", names), "; did you mean 'robot'?");
  EXPECT_EQ(d.did_you_mean(at, "fild", names), "; did you mean 'field'?");
  EXPECT_EQ(d.did_you_mean(at, "robt", names, Spelling::element), "; did you mean <robot>?");
  // Names of up to 5 letters allow 1 edit, a 9-letter one 3; beyond that nothing is guessed.
  EXPECT_EQ(d.did_you_mean(at, "fiild", names), "; did you mean 'field'?");
  EXPECT_EQ(d.did_you_mean(at, "fxxld", names), "");
  EXPECT_EQ(d.did_you_mean(at, "nope", std::vector<std::string_view>{"more"}), "");
  EXPECT_EQ(d.did_you_mean(at, "robot_kxxx", names), "; did you mean 'robot_kind'?");
  EXPECT_EQ(d.did_you_mean(at, "robot_xxxx", names), "");
  EXPECT_EQ(d.did_you_mean(at, "rbot_kind", names), "; did you mean 'robot_kind'?");
  EXPECT_EQ(d.did_you_mean(at, "robto", names), "; did you mean 'robot'?") << "a swap";
  // A name all of whose letters would change is no near miss.
  EXPECT_EQ(d.did_you_mean(at, "zz", std::vector<std::string_view>{"a", "b"}), "");
  EXPECT_EQ(d.did_you_mean(at, "c", std::vector<std::string_view>{"a"}), "");
  // A name itself is not suggested for itself.
  EXPECT_EQ(d.did_you_mean(at, "robot", std::vector<std::string_view>{"robot"}), "");
}

TEST(Diagnostics, NoNameIsSearchedForAnErrorThatIsNotShown) {
  Diagnostics d;
  const Location at{d.add_file("t.xml"), 1, 1};
  const std::vector<std::string_view> names{"robot"};
  for (std::size_t i = 0; i < capacity::kDiagnosticsPerFile; ++i) {
    EXPECT_EQ(d.did_you_mean(at, "robt", names), "; did you mean 'robot'?");
    d.error(at, "unknown-element", "x");
  }
  EXPECT_EQ(d.did_you_mean(at, "robt", names), "");
  const Location other{d.add_file("u.xml"), 1, 1};
  EXPECT_EQ(d.did_you_mean(other, "robt", names), "; did you mean 'robot'?");
}

// Hundreds of long names, each asked for against a thousand others (a hostile set), cost at most
// Diagnostics::kSuggestionCells letter pairs in all: then nothing more is guessed.
TEST(Diagnostics, TheSearchForNearNamesHasABudgetPerRun) {
  std::vector<std::string> names;
  for (int i = 0; i < 1000; ++i) {
    std::string n(128, 'a');
    for (int k = 0; k < 12; ++k) n[static_cast<std::size_t>(k * 10)] = static_cast<char>('a' + (i >> (k % 12)) % 26);
    names.push_back(n);
  }
  std::string wanted = names.back();
  wanted[127] = 'z';
  const std::size_t per_search = 1000 * 129 * 129;
  ASSERT_LT(per_search, Diagnostics::kSuggestionCells);
  ASSERT_GT(2 * per_search, Diagnostics::kSuggestionCells);
  Diagnostics d;
  const Location at{d.add_file("t.xml"), 1, 1};
  EXPECT_EQ(d.did_you_mean(at, wanted, names), "; did you mean '" + names.back() + "'?");
  // The second whole search does not fit in what is left; nor does anything after it.
  EXPECT_EQ(d.did_you_mean(at, wanted, names), "");
  EXPECT_EQ(d.did_you_mean(at, "robt", std::vector<std::string_view>{"robot"}), "");
  // Another run has its own.
  Diagnostics e;
  EXPECT_EQ(e.did_you_mean(Location{e.add_file("t.xml"), 1, 1}, "robt", std::vector<std::string_view>{"robot"}),
            "; did you mean 'robot'?");
}

TEST(Diagnostics, SortedByPlaceWithNotesAfterTheirError) {
  Diagnostics d;
  const auto f1 = d.add_file("one.xml");
  const auto f2 = d.add_file("two.xml");
  d.warning({f2, 1, 1}, "w", "late file");
  d.error({f1, 9, 2}, "e", "second");
  d.note({f1, 2, 1}, "n", "explains second");
  d.error({f1, 3, 4}, "e", "first");
  const auto all = d.sorted();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].message, "first");
  EXPECT_EQ(all[1].message, "second");
  EXPECT_EQ(all[2].message, "explains second");
  EXPECT_EQ(all[3].message, "late file");
  EXPECT_EQ(d.errors(), 2u);
  EXPECT_EQ(d.warnings(), 1u);
}

TEST(Diagnostics, CapsErrorsPerFileAndSaysSo) {
  Diagnostics d;
  const auto f = d.add_file("flood.xml");
  for (int i = 0; i < 500; ++i) d.error({f, static_cast<std::uint32_t>(i + 1), 1}, "e", "x");
  EXPECT_EQ(d.errors(), 500u);
  const auto all = d.sorted();
  EXPECT_EQ(all.size(), 101u);
  EXPECT_EQ(all.back().code, "too-many-errors");
}

// Warnings are capped as errors are (a checker can make millions), each counted; a note explains
// the diagnostic before it, so one after a diagnostic that is not kept is not kept either.
TEST(Diagnostics, CapsWarningsAndDropsTheNotesOfWhatIsNotKept) {
  Diagnostics d;
  const auto f = d.add_file("many.xml");
  const auto g = d.add_file("other.xml");
  for (int i = 0; i < 300; ++i) {
    const Location at{f, static_cast<std::uint32_t>(i + 1), 1};
    EXPECT_EQ(d.shown(Severity::warning, at), i < 100) << i;
    d.warning(at, "w", "warning " + std::to_string(i));
    EXPECT_EQ(d.shown(Severity::note, at), i < 100) << i;
    d.note({f, 1, 1}, "n", "explains warning " + std::to_string(i));
  }
  for (int i = 0; i < 150; ++i) {
    d.error({f, static_cast<std::uint32_t>(i + 1), 2}, "e", "error " + std::to_string(i));
    d.note({f, 1, 1}, "n", "explains error " + std::to_string(i));
  }
  EXPECT_TRUE(d.shown(Severity::warning, {g, 1, 1}));  // the cap is per file
  d.warning({g, 1, 1}, "w", "elsewhere");
  EXPECT_EQ(d.warnings(), 301u);
  EXPECT_EQ(d.errors(), 150u);
  const auto all = d.sorted();
  // 100 warnings and 100 errors with their notes, the two "not shown" notes, the other file's.
  ASSERT_EQ(all.size(), 100u * 2 + 100u * 2 + 2 + 1);
  std::size_t warnings = 0;
  std::size_t notes = 0;
  for (const auto& x : all) {
    if (x.severity == Severity::warning) ++warnings;
    if (x.code == "n") ++notes;
    EXPECT_NE(x.message, "explains warning 100");
    EXPECT_NE(x.message, "explains error 100");
  }
  EXPECT_EQ(warnings, 101u);
  EXPECT_EQ(notes, 200u);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const auto& x) { return x.code == "too-many-warnings"; }), 1);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const auto& x) { return x.code == "too-many-errors"; }), 1);
}

TEST(Diagnostics, JsonCarriesEveryField) {
  Diagnostics d;
  const auto f = d.add_file("a \"quoted\" name.xml");
  d.error({f, 3, 7}, "bad-enum", "what");
  std::ostringstream out;
  write_diagnostics(out, d, DiagnosticFormat::json);
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["errors"], 1);
  EXPECT_EQ(j["diagnostics"][0]["file"], "a \"quoted\" name.xml");
  EXPECT_EQ(j["diagnostics"][0]["line"], 3);
  EXPECT_EQ(j["diagnostics"][0]["column"], 7);
  EXPECT_EQ(j["diagnostics"][0]["severity"], "error");
  EXPECT_EQ(j["diagnostics"][0]["code"], "bad-enum");
}

}  // namespace
}  // namespace archangel::config
