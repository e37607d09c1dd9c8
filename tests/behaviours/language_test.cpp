// The behaviour language front end: parsing into the AST, the checker's rules, and the work bound.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/check.hpp>
#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/shm/capacities.hpp>

#include "behaviour_shapes.hpp"
#include "test_paths.hpp"
#include "text_files.hpp"

namespace archangel::behaviours {
namespace {

struct Loaded {
  config::Diagnostics diags;
  BehaviourSet set;
  CheckResult result;
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    for (const auto& d : diags.sorted()) out.push_back(config::format_gcc(d));
    return out;
  }
  std::string text() const {
    std::string s;
    for (const auto& l : lines()) s += l + "\n";
    return s;
  }
};

std::unique_ptr<Loaded> load(std::vector<SourceText> sources, CheckOptions options = {}) {
  auto l = std::make_unique<Loaded>();
  l->set = parse_behaviour_set(sources, l->diags);
  l->result = check(l->set, l->diags, options);
  return l;
}

std::unique_ptr<Loaded> load(const std::string& xml, CheckOptions options = {}) {
  return load(std::vector<SourceText>{{"t.xml", xml}}, std::move(options));
}

const char* kKickForward = R"(<behaviour name="kickForward" minExecMicroSecs="150000">
  <init/>
  <reward value="1"/>
  <applicability>
    <condition>
      <robot within="180">
        <reference_position reference="World::ball"/>
        <add value="0.2"/>
      </robot>
      <shot_on_goal checkFacingGoal="true" probability="high">
        <add value="0.25"/>
      </shot_on_goal>
    </condition>
  </applicability>
  <execute initialState="kick" autoResetFSM="true">
    <state name="kick" minExecMicroSecs="70000">
      <kick type="forward"/>
      <next_state name="backup">
        <condition>
          <ball isFound="false"/>
        </condition>
      </next_state>
      <trigger_set>
        <trigger_next_state targetName="backup">
          <condition>
            <ball>
              <within_rect x="2710" y="435" width="30" height="650"/>
            </ball>
          </condition>
        </trigger_next_state>
      </trigger_set>
    </state>
    <state name="backup" minExecMicroSecs="70000">
      <kick type="reverse"/>
      <next_state name="kick">
        <condition met="1"/>
      </next_state>
    </state>
  </execute>
</behaviour>)";

TEST(Parse, ThesisFigure424IntoTheAst) {
  const auto l = load(kKickForward);
  EXPECT_EQ(l->text(), "");
  ASSERT_EQ(l->set.behaviours.size(), 1u);
  const Behaviour& b = l->set.behaviours[0];
  EXPECT_EQ(b.name, "kickForward");
  EXPECT_EQ(b.min_exec_us, 150000u);
  EXPECT_EQ(b.reward, 1.0);
  ASSERT_EQ(b.applicability.conditions.size(), 1u);
  const auto& c = b.applicability.conditions[0];
  ASSERT_EQ(c.tests.size(), 2u);
  EXPECT_EQ(c.tests[0].subject, TestSubject::robot);
  EXPECT_EQ(c.tests[0].within, 180.0);
  EXPECT_EQ(c.tests[0].position->reference, Reference::ball);
  EXPECT_DOUBLE_EQ(c.tests[0].delta, 0.2);
  EXPECT_EQ(c.tests[1].subject, TestSubject::shot_on_goal);
  EXPECT_TRUE(c.tests[1].facing_goal);
  EXPECT_EQ(c.tests[1].probability.level, ProbabilityLevel::high);
  EXPECT_TRUE(b.execute.auto_reset);
  ASSERT_EQ(b.execute.states.size(), 2u);
  const State& kick = b.execute.states[0];
  EXPECT_EQ(kick.min_exec_us, 70000u);
  EXPECT_EQ(kick.actions[0].kick, KickType::forward);
  EXPECT_EQ(kick.next->target, "backup");
  EXPECT_EQ(kick.next->conditions[0].tests[0].is_found, false);
  ASSERT_EQ(kick.triggers.size(), 1u);
  EXPECT_EQ(kick.triggers[0].conditions[0].tests[0].rect->width, 30.0);
  EXPECT_TRUE(b.execute.states[1].next->conditions[0].met);
}

TEST(Parse, GotoTakesControlCommandBeforeOrAfterThePosition) {
  const auto l = load(R"(<behaviours>
  <behaviour name="a"><applicability value="1"/><execute>
    <goto><control_command avoidBall="on"/><absolute_position x="1" y="2" orientation="90"/></goto>
  </execute></behaviour>
  <behaviour name="b"><applicability value="1"/><execute>
    <goto within="40"><reference_position reference="World::ball"/><control_command avoidBall="0" maxSpeed="500"/></goto>
  </execute></behaviour>
</behaviours>)");
  EXPECT_EQ(l->text(), "");
  ASSERT_EQ(l->set.behaviours.size(), 2u);
  const Action& a = l->set.behaviours[0].execute.actions[0];
  EXPECT_EQ(a.control->avoid_ball, true);
  EXPECT_EQ(a.target.orientation_deg, 90.0);
  const Action& b = l->set.behaviours[1].execute.actions[0];
  EXPECT_EQ(b.control->avoid_ball, false);
  EXPECT_EQ(b.control->max_speed, 500.0);
  EXPECT_EQ(b.within, 40.0);
}

TEST(Parse, DescriptiveAndNumericOffsetsAndProbabilities) {
  const auto l = load(R"(<behaviour name="a"><applicability>
  <condition>
    <robot within="50"><relative_ref_focus_position offsetPos="farBehind" reference="World::ball" focusPoint="World::theirGoalCenter"/><add value="0.1"/></robot>
    <robot within="50"><relative_abs_focus_position offsetPos="-120.5" reference="World::ball" focusPoint.x="2740" focusPoint.y="760"/></robot>
    <shot_on_goal facingGoal="false" probability="0.35"/>
  </condition></applicability><execute/></behaviour>)");
  EXPECT_EQ(l->text(), "");
  const auto& tests = l->set.behaviours[0].applicability.conditions[0].tests;
  EXPECT_TRUE(tests[0].position->offset.is_level);
  EXPECT_EQ(tests[0].position->offset.level, OffsetLevel::far_behind);
  EXPECT_EQ(tests[0].position->focus_ref, Reference::their_goal_center);
  EXPECT_FALSE(tests[1].position->offset.is_level);
  EXPECT_EQ(tests[1].position->offset.mm, -120.5);
  EXPECT_EQ(tests[1].position->focus_x, 2740.0);
  EXPECT_FALSE(tests[2].probability.is_level);
  EXPECT_EQ(tests[2].probability.value, 0.35);
}

// The parser, behaviours/archangel.dtd and the grammar (parse.hpp, the same in the reference) take
// the same attributes on every element, and docs/behaviour-language.md documents each: a file that uses every element of the DTD
// (every_element.xml, which validate_library.sh holds to the DTD and the XSD) is given an unknown
// attribute on one element at a time, and the parser's answer (the attributes it takes) is compared
// with the DTD's <!ATTLIST>.
TEST(Parse, TheParserTheDtdAndTheReferenceAgreeOnEveryAttribute) {
  std::string dtd = test::read_text(test::source_dir() + "/behaviours/archangel.dtd");
  const std::string doc = test::read_text(test::source_dir() + "/docs/behaviour-language.md");
  ASSERT_FALSE(dtd.empty());
  ASSERT_FALSE(doc.empty());
  for (auto c = dtd.find("<!--"); c != std::string::npos; c = dtd.find("<!--")) {
    dtd.erase(c, dtd.find("-->", c) + 3 - c);
  }
  // Only %schema-hint; stands for attributes; the other entities are attribute types.
  const std::regex hint(R"re(<!ENTITY % schema-hint "([^"]*)">)re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dtd, m, hint));
  dtd = std::regex_replace(dtd, std::regex("%schema-hint;"), m[1].str());
  std::map<std::string, std::set<std::string>> attributes;  // by element, every element of the DTD
  const std::regex element(R"re(<!ELEMENT\s+(\S+))re");
  for (std::sregex_iterator e(dtd.begin(), dtd.end(), element), end; e != end; ++e) attributes[(*e)[1]];
  const std::regex attlist(R"re(<!ATTLIST\s+(\S+)((?:[^>"]|"[^"]*")*)>)re");
  const std::regex token(R"re(\([^)]*\)|"[^"]*"|\S+)re");
  for (std::sregex_iterator a(dtd.begin(), dtd.end(), attlist), end; a != end; ++a) {
    const std::string body = (*a)[2];
    std::vector<std::string> t;
    for (std::sregex_iterator k(body.begin(), body.end(), token); k != end; ++k) t.push_back((*k)[0]);
    for (std::size_t i = 0; i + 2 < t.size(); i += t[i + 2] == "#FIXED" ? 4 : 3) attributes[(*a)[1]].insert(t[i]);
  }
  ASSERT_GE(attributes.size(), 35U);

  // The grammar, in parse.hpp and in the reference alike, names the same attributes (@name).
  const auto grammar_of = [](const std::string& text, const std::string& begin, const std::string& prefix) {
    std::string g;
    std::istringstream lines(text.substr(text.find(begin)));
    bool in = false;
    for (std::string line; std::getline(lines, line);) {
      if (!in) {
        in = line.rfind(prefix + "file ", 0) == 0;
        if (!in) continue;
      } else if (line.rfind(prefix, 0) != 0 || line.size() == prefix.size() || line.rfind("```", 0) == 0) {
        break;
      }
      g += line.substr(prefix.size()) + "\n";
    }
    return g;
  };
  const std::string header = test::read_text(test::source_dir() + "/behaviours/include/archangel/behaviours/parse.hpp");
  const std::string grammar = grammar_of(header, "// Behaviour XML", "//   ");
  ASSERT_FALSE(grammar.empty()) << "parse.hpp has no grammar";
  EXPECT_EQ(grammar_of(doc, "## Grammar", ""), grammar) << "docs/behaviour-language.md's grammar is not parse.hpp's";
  std::map<std::string, std::set<std::string>> in_grammar;
  std::vector<std::string> defined;
  std::istringstream rules(grammar);
  const std::regex attribute(R"re(@([A-Za-z0-9.]+))re");
  for (std::string line; std::getline(rules, line);) {
    const auto is = line.find(":=");
    if (is != std::string::npos) {
      defined.clear();
      std::string names = line.substr(0, is);
      std::replace(names.begin(), names.end(), ',', ' ');
      std::istringstream words(names);
      for (std::string w; words >> w;) defined.push_back(w);
    }
    for (std::sregex_iterator k(line.begin(), line.end(), attribute), end; k != end; ++k) {
      for (const auto& d : defined) in_grammar[d].insert((*k)[1]);
    }
    for (const auto& d : defined) in_grammar[d];
  }
  for (const auto& [e, want] : attributes) {
    ASSERT_TRUE(in_grammar.count(e)) << "the grammar has no rule for <" << e << ">";
    std::set<std::string> dtd_own;  // the DTD's, without the schema hint an editor adds
    for (const auto& a : want) {
      if (a.find(':') == std::string::npos) dtd_own.insert(a);
    }
    EXPECT_EQ(in_grammar[e], dtd_own) << "<" << e << ">: the grammar's attributes (left) and the DTD's (right)";
  }
  for (const auto& [e, unused] : in_grammar) {
    EXPECT_TRUE(e == "file" || e == "position" || attributes.count(e)) << "the grammar's <" << e << "> is not in the DTD";
  }

  const std::string sink = test::read_text(test::source_dir() + "/tests/behaviours/good/every_element.xml");
  ASSERT_FALSE(sink.empty());
  const auto at_element = [&](const std::string& e) {  // where <e ...> first opens in the sink
    for (auto at = sink.find("<" + e); at != std::string::npos; at = sink.find("<" + e, at + 1)) {
      const char next = sink[at + 1 + e.size()];
      if (next == ' ' || next == '>' || next == '/' || next == '\n') return at + 1 + e.size();
    }
    return std::string::npos;
  };
  {
    config::Diagnostics d;
    (void)parse_behaviour_set(std::vector<SourceText>{{"sink.xml", sink}}, d);
    ASSERT_EQ(d.errors(), 0U) << "the file that uses every element does not parse: "
                              << (d.sorted().empty() ? "" : config::format_gcc(d.sorted().front()));
  }
  for (const auto& [e, want] : attributes) {
    const auto at = at_element(e);
    ASSERT_NE(at, std::string::npos) << "the test's file does not use <" << e << ">, which the DTD has";
    std::string text = sink;
    text.insert(at, " zz_unknown=\"1\"");
    config::Diagnostics d;
    (void)parse_behaviour_set(std::vector<SourceText>{{"sink.xml", text}}, d);
    std::set<std::string> got;
    bool answered = false;
    for (const auto& x : d.sorted()) {
      if (x.code != "unknown-attribute" || x.message.find("on <" + e + ">") == std::string::npos) continue;
      answered = true;  // "<e> takes no attributes" lists none
      for (auto& a : test::listed_attributes(x.message, e)) got.insert(std::move(a));
    }
    EXPECT_TRUE(answered) << "the parser takes an unknown attribute on <" << e << "> without a word";
    EXPECT_EQ(got, want) << "<" << e << ">: the parser's attributes (left) and the DTD's (right)";
    for (const auto& a : want) {
      if (a.find(':') != std::string::npos) continue;  // the schema hint, documented once
      EXPECT_TRUE(test::documents_attribute(doc, e, a))
          << "docs/behaviour-language.md does not document '" << a << "' of <" << e << ">";
    }
  }
}

TEST(Parse, NamesAreGlobalAcrossFiles) {
  const auto l = load(std::vector<SourceText>{
      {"root.xml", R"(<behaviour name="root"><behaviour_list><behaviour_ref name="leaf"/></behaviour_list>
                      <applicability/><execute useBehaviourList="true"/></behaviour>)"},
      {"leaf.xml", R"(<behaviour name="leaf"><applicability value="0.5"/><execute/></behaviour>)"}});
  EXPECT_EQ(l->text(), "");
  EXPECT_EQ(l->result.resolution.roots, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(l->result.resolution.children[0], (std::vector<std::uint32_t>{1}));
}

TEST(Parse, LoadsDirectoriesSortedAndReportsMissingPaths) {
  config::Diagnostics diags;
  const std::vector<std::string> paths{test::library_dir() + "/goal_scoring", "/nonexistent/behaviours"};
  const auto set = load_behaviour_set(paths, diags);
  ASSERT_EQ(set.files.size(), 4u);
  EXPECT_NE(set.files[0].path.find("goBackHome.xml"), std::string::npos);
  EXPECT_NE(set.files[3].path.find("shooting.xml"), std::string::npos);
  ASSERT_EQ(diags.errors(), 1u);
  EXPECT_EQ(config::format_gcc(diags.sorted()[0]), "/nonexistent/behaviours: error: no such file or directory [io]");
}

TEST(Parse, ADirectorysXmlEntriesThatAreNotFilesAreSaidNotLeftOut) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("archangel-skipped-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  fs::copy_file(test::library_dir() + "/racetrack/racetrack.xml", dir / "sub" / "racetrack.xml");
  fs::create_symlink("/nonexistent/gone.xml", dir / "sub" / "dangling.xml");
  ASSERT_EQ(::mkfifo((dir / "fifo.xml").c_str(), 0600), 0);
  fs::create_symlink("..", dir / "sub" / "loop");  // a directory link is not followed (no loop)
  config::Diagnostics diags;
  const auto set = load_behaviour_set(std::vector<std::string>{dir.string()}, diags);
  ASSERT_EQ(set.files.size(), 1u);
  EXPECT_EQ(diags.errors(), 0u);
  std::vector<std::string> said;
  for (const auto& d : diags.sorted()) said.push_back(config::format_gcc(d));
  std::sort(said.begin(), said.end());
  EXPECT_EQ(said, (std::vector<std::string>{
                      (dir / "fifo.xml").string() + ": warning: not read: not a regular file (a FIFO, socket or "
                                                    "device) [skipped-file]",
                      (dir / "sub" / "dangling.xml").string() + ": warning: not read: a symbolic link to nothing "
                                                                "[skipped-file]"}));
  fs::remove_all(dir);
}

TEST(Parse, SourceHashChangesWithContentAndOrder) {
  config::Diagnostics d;
  const std::string a = R"(<behaviour name="a"><applicability value="1"/><execute/></behaviour>)";
  const std::string b = R"(<behaviour name="b"><applicability value="1"/><execute/></behaviour>)";
  const auto ab = parse_behaviour_set(std::vector<SourceText>{{"a", a}, {"b", b}}, d);
  const auto ab2 = parse_behaviour_set(std::vector<SourceText>{{"a", a}, {"b", b}}, d);
  const auto ba = parse_behaviour_set(std::vector<SourceText>{{"b", b}, {"a", a}}, d);
  const auto changed = parse_behaviour_set(std::vector<SourceText>{{"a", a + " "}, {"b", b}}, d);
  EXPECT_EQ(ab.source_hash, ab2.source_hash);
  EXPECT_NE(ab.source_hash, ba.source_hash);
  EXPECT_NE(ab.source_hash, changed.source_hash);
}

// ---- checker -------------------------------------------------------------------------------

TEST(Check, SharedChildUnderTwoRootsWithTheirOwnTargetListsIsFine) {
  // Treasure Hunt change No. 2: the tank root reuses treasureHuntChase under its own list.
  config::Diagnostics d;
  const std::vector<std::string> paths{test::library_dir() + "/treasure_hunt"};
  const auto set = load_behaviour_set(paths, d);
  const auto r = check(set, d);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(d.errors() + d.warnings(), 0u);
  EXPECT_EQ(r.stats.roots, (std::vector<std::string>{"treasureHunt", "treasureHuntTank"}));
}

TEST(Check, ClosestTargetUnderTwoListsWithinOneRootIsAmbiguous) {
  const auto l = load(R"(<behaviours>
  <behaviour name="root"><behaviour_list><behaviour_ref name="p1"/><behaviour_ref name="p2"/></behaviour_list>
    <applicability/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="p1" minExecMicroSecs="1"><init><target_list src="World::videoObjects"/></init>
    <behaviour_list><behaviour_ref name="chase"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="p2" minExecMicroSecs="1"><init><target_list src="World::videoObjects" ofType="robot"/></init>
    <behaviour_list><behaviour_ref name="chase"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="chase"><applicability value="1"/><execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
</behaviours>)");
  EXPECT_FALSE(l->result.ok);
  EXPECT_NE(l->text().find("t.xml:8:68: error: closestTarget in 'chase' is ambiguous: under root 'root' it is "
                           "reached below different target lists ('p1', 'p2')"),
            std::string::npos)
      << l->text();
}

TEST(Check, ExplicitRootsWarnAboutBehavioursNotReachedFromThem) {
  CheckOptions o;
  o.roots = {"a"};
  const auto l = load(R"(<behaviours>
  <behaviour name="a"><applicability value="1"/><execute/></behaviour>
  <behaviour name="stray"><applicability value="1"/><execute/></behaviour>
</behaviours>)",
                      o);
  EXPECT_TRUE(l->result.ok);
  EXPECT_EQ(l->text(), "t.xml:3:20: warning: behaviour 'stray' is never referenced from a root (a) [unreferenced-behaviour]\n");
  CheckOptions unknown;
  unknown.roots = {"aa"};
  const auto m = load(R"(<behaviour name="a"><applicability value="1"/><execute/></behaviour>)", unknown);
  EXPECT_FALSE(m->result.ok);
  EXPECT_EQ(m->lines()[0],
            "<command line>: error: unknown root behaviour 'aa': expected the name of a behaviour in the set; did you "
            "mean 'a'? [unknown-behaviour]");
  // A name with every letter different is no near miss, and gets no guess.
  unknown.roots = {"b"};
  const auto n = load(R"(<behaviour name="a"><applicability value="1"/><execute/></behaviour>)", unknown);
  EXPECT_EQ(n->lines()[0],
            "<command line>: error: unknown root behaviour 'b': expected the name of a behaviour in the set "
            "[unknown-behaviour]");
}

// A root that is not found while a file of the set did not load may be in that file: said so.
TEST(Check, AnUnknownRootSaysWhenTheSetDidNotLoadWhole) {
  config::Diagnostics d;
  const std::vector<std::string> paths{test::library_dir() + "/goal_scoring/goBackHome.xml", "/dev/zero"};
  CheckOptions o;
  o.roots = {"shooting"};
  const auto r = check(load_behaviour_set(paths, d), d, o);
  EXPECT_FALSE(r.ok);
  const auto items = d.sorted();  // and a warning: goBackHome is not reached from a root
  ASSERT_EQ(d.errors(), 2u);
  ASSERT_GE(items.size(), 2u);
  EXPECT_EQ(config::format_gcc(items[0]),
            "<command line>: error: unknown root behaviour 'shooting': expected the name of a behaviour in the set "
            "(the set did not load whole: it may be in a file with errors) [unknown-behaviour]");
  EXPECT_TRUE(std::any_of(items.begin(), items.end(), [](const config::Diagnostic& x) {
    return x.file == "/dev/zero" && x.code == "io" && x.severity == config::Severity::error;
  }));
}

TEST(Check, ComplementaryApplicabilitiesDoNotWarnAboutOscillation) {
  // treasureHuntChase (fartherThan 50) and a turn behaviour (within 50) without minimum times.
  const auto l = load(R"(<behaviours>
  <behaviour name="root"><init><target_list src="World::videoObjects"/></init>
    <behaviour_list><behaviour_ref name="chase"/><behaviour_ref name="turn"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="chase"><applicability><condition><robot fartherThan="50"><reference_position reference="closestTarget"/><add value="0.8"/></robot></condition></applicability><execute/></behaviour>
  <behaviour name="turn"><applicability><condition><robot within="50"><reference_position reference="closestTarget"/><add value="0.8"/></robot></condition></applicability><execute/></behaviour>
</behaviours>)");
  EXPECT_EQ(l->text(), "");
}

TEST(Check, TriggerChildMustBeAListedChild) {
  const auto l = load(R"(<behaviours>
  <behaviour name="root"><behaviour_list><behaviour_ref name="kid"/></behaviour_list><applicability value="1"/>
    <execute initialState="s"><state name="s"><next_state name="s"><condition met="true"/></next_state>
      <trigger_set><trigger_child_behaviour targetName="kid"><condition met="true"/></trigger_child_behaviour></trigger_set>
    </state></execute></behaviour>
  <behaviour name="kid"><applicability value="1"/><execute/></behaviour>
</behaviours>)");
  EXPECT_EQ(l->text(), "");
}

TEST(Check, ApplicabilityFromChildrenTakesTheirMaximum) {
  const auto l = load(R"(<behaviours>
  <behaviour name="root"><behaviour_list><behaviour_ref name="mid"/></behaviour_list><applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="mid"><behaviour_list><behaviour_ref name="z1"/><behaviour_ref name="z2"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="z1" minExecMicroSecs="5"><applicability/><execute/></behaviour>
  <behaviour name="z2" minExecMicroSecs="5"><applicability/><execute/></behaviour>
</behaviours>)");
  // Both leaves are never applicable, so neither is their parent.
  const std::string t = l->text();
  EXPECT_NE(t.find("behaviour 'mid' can never be applicable: it takes the maximum of its children and none"), std::string::npos) << t;
  EXPECT_NE(t.find("behaviour 'z1' can never be applicable"), std::string::npos) << t;
}

TEST(Check, DeepTreesAreRefused) {
  std::string xml = "<behaviours>\n";
  for (int i = 0; i < 20; ++i) {
    xml += "<behaviour name=\"b" + std::to_string(i) + "\">";
    if (i < 19) xml += "<behaviour_list><behaviour_ref name=\"b" + std::to_string(i + 1) + "\"/></behaviour_list>";
    xml += "<applicability value=\"1\"/><execute" + std::string(i < 19 ? " useBehaviourList=\"true\"" : "") +
           "/></behaviour>\n";
  }
  xml += "</behaviours>\n";
  const auto l = load(xml);
  EXPECT_FALSE(l->result.ok);
  EXPECT_NE(l->text().find("behaviour tree under 'b0' is 20 levels deep: expected at most 16"), std::string::npos)
      << l->text();
}

TEST(Check, WorkBoundOfGoalScoring) {
  config::Diagnostics d;
  const std::vector<std::string> paths{test::library_dir() + "/goal_scoring"};
  const auto r = check(load_behaviour_set(paths, d), d);
  ASSERT_TRUE(r.ok);
  // Candidates: the three children of shooting; the worst path runs moveBehindBallAndAim.
  EXPECT_EQ(r.stats.worst.candidates, 3u);
  EXPECT_EQ(r.stats.worst.path, (std::vector<std::string>{"shooting", "moveBehindBallAndAim"}));
  EXPECT_EQ(r.stats.worst.tests, 8u);
  EXPECT_EQ(r.stats.worst.positions, 2u);
  EXPECT_EQ(r.stats.worst.actions, 2u);  // the Aim state: goto (hold the set-up point) and turn
  EXPECT_EQ(r.stats.distinct_tests, 9u);
}

// ---- hostile sets: the checker's work grows with what a set holds, not with its paths --------

using test::behaviour_xml;

// Behaviours as files of at most `per_file` each (a file may hold 4 MB).
std::vector<SourceText> as_files(const std::vector<std::string>& behaviours, std::size_t per_file) {
  std::vector<SourceText> files;
  for (std::size_t i = 0; i < behaviours.size(); i += per_file) {
    std::string xml = "<behaviours>\n";
    for (std::size_t k = i; k < std::min(behaviours.size(), i + per_file); ++k) xml += behaviours[k];
    files.push_back({"f" + std::to_string(files.size()) + ".xml", xml + "</behaviours>\n"});
  }
  return files;
}

// A chain a hundred thousand long is said to be too deep and too many; walking it used to recurse
// once per link and overflowed the stack (a crash of check, flatten, run and a SIGHUP reload).
TEST(Check, AChainOfAHundredThousandBehavioursIsRefusedWithoutRecursion) {
  constexpr int kLength = 100000;
  const auto chain = test::chain_behaviours(kLength);
  const auto l = load(as_files(chain, 10000));
  EXPECT_FALSE(l->result.ok);
  const std::string t = l->text();
  EXPECT_NE(t.find("f0.xml:2:18: error: behaviour tree under 'b0' is 100000 levels deep: expected at most 16 [too-deep]"),
            std::string::npos)
      << t.substr(0, 2000);
  EXPECT_NE(t.find("error: 'b4096' is behaviour 4097 of the set: a table holds at most 4096 behaviours (the set has "
                   "100000) [too-many-behaviours]"),
            std::string::npos)
      << t.substr(0, 2000);
  EXPECT_EQ(l->diags.errors(), 2u);
  EXPECT_EQ(l->result.stats.worst.not_computed, "the set has more behaviours than a table holds");
  EXPECT_TRUE(l->result.stats.worst.path.empty());
}

// Fifteen levels of six behaviours, each listing all six of the next: 6^15 paths from the root. The
// work bound took every path (it would run for days); it now takes each behaviour once, and says
// what the engine would do along the worst path.
TEST(Check, ALatticeOfSharedChildrenIsBoundedOncePerBehaviour) {
  constexpr int kWidth = 6;
  constexpr int kLevels = 15;
  const auto set = test::lattice_behaviours(kWidth, kLevels);
  const auto l = load(as_files(set, set.size()));
  ASSERT_TRUE(l->result.ok) << l->text();
  EXPECT_EQ(l->text(), "");
  const auto& w = l->result.stats.worst;
  EXPECT_EQ(w.not_computed, "");
  // Every level's six applicabilities are evaluated (distinct tests), the path takes the first of
  // each level (ties keep the earlier child), and the leaf's goto is its one action.
  EXPECT_EQ(w.candidates, static_cast<std::size_t>(kWidth * kLevels));
  EXPECT_EQ(w.tests, static_cast<std::size_t>(kWidth * kLevels));
  EXPECT_EQ(w.positions, 2u);  // the tests' point, the goto's target
  EXPECT_EQ(w.actions, 1u);
  ASSERT_EQ(w.path.size(), static_cast<std::size_t>(kLevels + 1));
  EXPECT_EQ(w.path.front(), "root");
  EXPECT_EQ(w.path.back(), "L15_0");
}

// Three thousand siblings that may all oscillate are 4.5 million warnings: all counted, a hundred
// kept (the memory of all of them was gigabytes), and the rest said not to be shown.
TEST(Check, AListOfThousandsOfSiblingsWarnsWithinAFilesCap) {
  constexpr std::size_t kKids = 3000;
  std::vector<std::string> kids;
  for (std::size_t i = 0; i < kKids; ++i) kids.push_back("c" + std::to_string(i));
  std::vector<std::string> set{behaviour_xml("root", kids, 1)};
  for (const auto& k : kids) set.push_back(behaviour_xml(k, {}, 50, /*min_exec=*/false));
  const auto l = load(as_files(set, set.size()));
  EXPECT_TRUE(l->result.ok);
  EXPECT_EQ(l->diags.warnings(), kKids * (kKids - 1) / 2);
  const auto items = l->diags.sorted();
  ASSERT_EQ(items.size(), capacity::kDiagnosticsPerFile + 1);
  EXPECT_EQ(std::count_if(items.begin(), items.end(), [](const config::Diagnostic& d) { return d.code == "may-oscillate"; }),
            static_cast<std::ptrdiff_t>(capacity::kDiagnosticsPerFile));
  EXPECT_NE(l->text().find("warning: 'c0' and 'c1' in 'root' can tie or oscillate"), std::string::npos);
  EXPECT_NE(l->text().find("note: too many warnings in this file; the rest are not shown [too-many-warnings]"),
            std::string::npos);
}

// What does not fit one table is the set's error, said where it can be: the behaviour one over
// the limit, or (for the table's other capacities) the set, by flatten and check alike.
TEST(Check, ASetTooLargeForATableIsAnErrorOfTheSetNotOfTheProgram) {
  std::vector<std::string> many;
  for (std::size_t i = 0; i <= capacity::kBehaviours; ++i) many.push_back(behaviour_xml("b" + std::to_string(i), {}, 5));
  const auto l = load(as_files(many, 2000));
  EXPECT_FALSE(l->result.ok);
  EXPECT_EQ(l->text(), "f2.xml:98:18: error: 'b4096' is behaviour 4097 of the set: a table holds at most 4096 behaviours "
                       "(the set has 4097) [too-many-behaviours]\n");
  config::Diagnostics d;  // 65 target lists (the golden bad file): a table holds 64
  const std::string lists = test::source_dir() + "/tests/behaviours/bad/target_lists_over_capacity.xml";
  const auto set = load_behaviour_set(std::vector<std::string>{lists}, d);
  std::optional<Table> table;
  ASSERT_NO_THROW(table = compile(set, d));
  EXPECT_FALSE(table.has_value());
  ASSERT_EQ(d.sorted().size(), 1u);
  EXPECT_EQ(config::format_gcc(d.sorted()[0]),
            lists + ": error: the behaviour set does not fit one table: it makes 65 target lists: the limit is 64 "
                    "[too-large]");
}

}  // namespace
}  // namespace archangel::behaviours
