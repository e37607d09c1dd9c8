// The system configuration loader: includes, attribute-by-attribute overrides, matching kinds and
// robots by name, every value range checked with its location, cross-checks, hostile files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <archangel/config/system.hpp>

#include "test_paths.hpp"
#include "text_files.hpp"

namespace archangel::config {
namespace {

namespace fs = std::filesystem;

// A scratch directory of configuration files, removed afterwards.
class Files {
 public:
  Files() {
    char dir[] = "/tmp/archangel-cfg-XXXXXX";
    if (mkdtemp(dir) == nullptr) throw std::runtime_error("mkdtemp");
    dir_ = dir;
  }
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << text;
    return path;
  }
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

std::vector<std::string> messages(const Diagnostics& d) {
  std::vector<std::string> out;
  for (const auto& x : d.sorted()) out.push_back(format_gcc(x));
  return out;
}

std::optional<SystemConfig> parse(const std::string& text, Diagnostics& d) {
  return parse_config("c.xml", "<archangel>\n" + text + "\n</archangel>\n", "", d);
}

// The one error a text gives.
std::string error_of(const std::string& text) {
  Diagnostics d;
  EXPECT_FALSE(parse(text, d)) << text;
  const auto m = messages(d);
  return m.empty() ? std::string("(no error)") : m.front();
}

TEST(SystemConfig, ShippedDefaultsAndEveryChallengeLoadCleanly) {
  Diagnostics d;
  const auto cfg = load_config(test::source_dir() + "/config/defaults.xml", d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_EQ(d.warnings(), 0u);
  EXPECT_FLOAT_EQ(cfg->field.length, 2740);
  EXPECT_FLOAT_EQ(cfg->field.goal_low(), 435);
  ASSERT_NE(cfg->kind("lego"), nullptr);
  ASSERT_NE(cfg->kind("tank"), nullptr);
  ASSERT_NE(cfg->kind("ssl"), nullptr);
  EXPECT_EQ(cfg->kind("tank")->drive, Drive::differential);
  EXPECT_TRUE(cfg->kind("ssl")->kicker);
  EXPECT_NEAR(cfg->kind("lego")->alignment_tolerance_rad, 15 * M_PI / 180, 1e-5);
  for (const auto& entry : fs::directory_iterator(test::source_dir() + "/config/challenges")) {
    Diagnostics dc;
    const auto c = load_config(entry.path().string(), dc);
    ASSERT_TRUE(c) << entry.path() << ::testing::PrintToString(messages(dc));
    EXPECT_EQ(dc.warnings(), 0u) << entry.path();
    EXPECT_TRUE(c->challenge) << entry.path();
    EXPECT_FALSE(c->robots.empty()) << entry.path();
    EXPECT_FALSE(c->behaviour_paths.empty()) << entry.path();
    for (const auto& p : c->behaviour_paths) EXPECT_TRUE(fs::exists(p)) << p;
  }
}

TEST(SystemConfig, LaterElementsOverrideAttributeByAttribute) {
  Files f;
  f.write("base.xml", R"(<archangel><field length="3000" width="2000"/><control period_us="5000" priority="70"/>
<robot_kind name="k" max_speed="900" radius="80"/><robot name="r" kind="k" id="1"/></archangel>)");
  const auto top = f.write("top.xml", R"(<archangel><include file="base.xml"/><field width="1800"/>
<control priority="90"/><robot_kind name="k" max_speed="1200"/><robot_kind name="k2"/>
<robot name="r" team="yellow"/><robot name="s" kind="k2" id="1"/></archangel>)");
  Diagnostics d;
  const auto cfg = load_config(top, d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_FLOAT_EQ(cfg->field.length, 3000);  // from the included file
  EXPECT_FLOAT_EQ(cfg->field.width, 1800);   // overridden
  EXPECT_EQ(cfg->control.period_us, 5000u);
  EXPECT_EQ(cfg->control.priority, 90);
  ASSERT_EQ(cfg->kinds.size(), 2u);  // k changed in place, k2 added
  EXPECT_FLOAT_EQ(cfg->kind("k")->max_speed, 1200);
  EXPECT_FLOAT_EQ(cfg->kind("k")->radius, 80);
  ASSERT_EQ(cfg->robots.size(), 2u);
  EXPECT_EQ(cfg->robots[0].team, shm::Team::yellow);
  EXPECT_EQ(cfg->robots[0].id, 1u);  // kept from the first <robot name="r">
  EXPECT_EQ(cfg->robots[0].kind, "k");
  ASSERT_EQ(cfg->files.size(), 2u);
}

TEST(SystemConfig, UnitsAreConvertedOnce) {
  Diagnostics d;
  const auto cfg = parse(R"(<perception lost_timeout_ms="300" ball_hold_ms="0"/><control vision_timeout_ms="150" standstill_warning_ms="500"/>
<vision camera_silent_ms="2500"/>
<simulation orientation_noise_deg="90"/><robot_kind name="k" kick_ms="120"><probability alignment_tolerance_deg="10"/></robot_kind>
<robot name="r" kind="k" orientation="180"><link type="serial" device="/dev/ttyUSB0" interval_ms="15" keep_alive_ms="400" stop_after_ms="900"/></robot>)",
                         d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_EQ(cfg->perception.lost_timeout_us, 300'000u);
  EXPECT_EQ(cfg->perception.ball_hold_us, 0u);
  EXPECT_EQ(cfg->control.vision_timeout_us, 150'000u);
  EXPECT_EQ(cfg->control.standstill_warning_us, 500'000u);
  EXPECT_EQ(cfg->vision.camera_silent_us, 2'500'000u);
  EXPECT_NEAR(cfg->simulation.orientation_noise_rad, M_PI / 2, 1e-6);
  EXPECT_EQ(cfg->kind("k")->kick_duration_us, 120'000u);
  EXPECT_NEAR(cfg->kind("k")->alignment_tolerance_rad, 10 * M_PI / 180, 1e-6);
  EXPECT_NEAR(cfg->robots[0].start_orientation, M_PI, 1e-6);
  EXPECT_EQ(cfg->robots[0].link.type, LinkType::serial);
  EXPECT_EQ(cfg->robots[0].link.interval_us, 15'000u);
  EXPECT_EQ(cfg->robots[0].link.keep_alive_us, 400'000u);
  EXPECT_EQ(cfg->robots[0].link.stop_after_us, 900'000u);
}

// An SSL simulation link takes its team's port (10301, 10302) unless its <link port> says another:
// the loader says whether the port was given.
TEST(SystemConfig, AnSslSimulationLinkKnowsWhetherItsPortWasGiven) {
  Diagnostics d;
  const auto cfg = parse(R"(<robot_kind name="k"/><robot name="a" kind="k"><link type="ssl_sim"/></robot>
<robot name="b" kind="k" team="yellow"><link type="ssl_sim" address="10.0.0.7" port="10400"/></robot>)",
                         d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_EQ(cfg->robots[0].link.type, LinkType::ssl_sim);
  EXPECT_FALSE(cfg->robots[0].link.port_set);
  EXPECT_EQ(cfg->robots[1].link.type, LinkType::ssl_sim);
  EXPECT_TRUE(cfg->robots[1].link.port_set);
  EXPECT_EQ(cfg->robots[1].link.port, 10400);
  EXPECT_EQ(cfg->robots[1].link.address, "10.0.0.7");
}

TEST(SystemConfig, AGrSimLinkKnowsWhetherItsStatusPortWasGiven) {
  Diagnostics d;
  const auto cfg = parse(R"(<robot_kind name="k"/><robot name="a" kind="k"><link type="grsim"/></robot>
<robot name="b" kind="k" id="1"><link type="grsim" status_port="40011"/></robot>
<robot name="c" kind="k" id="2"><link type="grsim" status_port="0"/></robot>)",
                         d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_FALSE(cfg->robots[0].link.status_port_set);
  EXPECT_TRUE(cfg->robots[1].link.status_port_set);
  EXPECT_EQ(cfg->robots[1].link.status_port, 40011);
  EXPECT_TRUE(cfg->robots[2].link.status_port_set);
  EXPECT_EQ(cfg->robots[2].link.status_port, 0) << "not read";
  EXPECT_NE(error_of(R"(<robot_kind name="k"/><robot name="a" kind="k"><link status_port="65536"/></robot>)")
                .find("'status_port' of <link> is 65536: expected a UDP port (0: not read) of at most 65535"),
            std::string::npos);
}

TEST(SystemConfig, EveryBadValueIsLocatedAndSaysWhatWasExpected) {
  EXPECT_EQ(error_of(R"(<control standstill_warning_ms="50"/>)"),
            "c.xml:2:33: error: 'standstill_warning_ms' of <control> is 50: expected at least 100 [out-of-range]");
  EXPECT_EQ(error_of(R"(<vision camera_silent_ms="60001"/>)"),
            "c.xml:2:27: error: 'camera_silent_ms' of <vision> is 60001: expected a time in milliseconds of at most "
            "60000 [out-of-range]");
  EXPECT_EQ(error_of(R"(<control priority="0"/>)"),
            "c.xml:2:20: error: 'priority' of <control> is 0: expected at least 1 [out-of-range]");
  EXPECT_EQ(error_of(R"(<control priority="100"/>)"),
            "c.xml:2:20: error: 'priority' of <control> is 100: expected a SCHED_FIFO priority of at most 99 "
            "[out-of-range]");
  EXPECT_NE(error_of(R"(<robot name="r" kind="k" id="16"/><robot_kind name="k"/>)").find("c.xml:2:30: error:"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot name="r" kind="k"><link port="70000"/></robot><robot_kind name="k"/>)").find("'port'"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<field length="-5"/>)").find("c.xml:2:16: error:"), std::string::npos);
  EXPECT_NE(error_of(R"(<field length="1e400"/>)").find("out of range"), std::string::npos);
  EXPECT_NE(error_of(R"(<field goal_width="3000"/>)").find("goal_width is wider than the field"), std::string::npos);
  EXPECT_EQ(error_of(R"(<control overrun="later"/>)"),
            "c.xml:2:19: error: invalid value 'later' for attribute 'overrun' of <control>: expected skip or resync "
            "[bad-enum]");
  EXPECT_NE(error_of(R"(<control cpu="1.5"/>)").find("expected a CPU number, or -1 for none"), std::string::npos);
  EXPECT_NE(error_of(R"(<simulation occlusion="maybe"/>)").find("'occlusion'"), std::string::npos);
  EXPECT_NE(error_of(R"(<perception velocity_window="1"/>)").find("expected at least 2"), std::string::npos);
}

TEST(SystemConfig, UnknownElementsAndAttributesListWhatIsExpected) {
  const auto e = error_of(R"(<feild length="1"/>)");
  EXPECT_NE(e.find("c.xml:2:1: error: unknown element <feild> in <archangel>: expected <include>, <field>"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of(R"(<field lenght="1"/>)")
                .find("c.xml:2:8: error: unknown attribute 'lenght' on <field>: the attributes of <field> are length, "),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot_kind name="k"><offset behind="1"/></robot_kind>)")
                .find("expected <offsets>, <probability> or <potential_fields>"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<field><x/></field>)").find("expected it empty"), std::string::npos);
  EXPECT_NE(error_of(R"(<field>text</field>)").find("unexpected text"), std::string::npos);
  // A misspelling is answered with the nearest name there is.
  EXPECT_NE(e.find("<challenge>; did you mean <field>?"), std::string::npos) << e;
  EXPECT_NE(error_of(R"(<field lenght="1"/>)").find("; did you mean 'length'?"), std::string::npos);
  EXPECT_NE(error_of(R"(<robot_kind name="k"><offset behind="1"/></robot_kind>)").find("; did you mean <offsets>?"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot_knd name="k"/>)").find("; did you mean <robot_kind>?"), std::string::npos);
  EXPECT_EQ(error_of(R"(<camera/>)").find("did you mean"), std::string::npos);
  Diagnostics d;
  EXPECT_FALSE(parse_config("c.xml", "<config/>", "", d));
  EXPECT_NE(messages(d).at(0).find("expected <archangel>"), std::string::npos);
}

// What the loader takes of an element (given by its path from the root), as it says when given a
// child and an attribute it does not know: so the test below needs no list of its own.
struct Taken {
  std::vector<std::string> children;
  std::vector<std::string> attributes;
};

Taken taken(const std::vector<std::string>& path) {
  // One element per line: the element asked about is on line path.size() + 1, its unknown child on
  // the line after. A name, which some elements need to be read at all, on every line.
  std::string text = "<archangel";
  for (const auto& e : path) text += ">\n<" + e + " name=\"n\"";
  text += " zz_unknown=\"1\">\n<zz_unknown/>\n";
  for (auto e = path.rbegin(); e != path.rend(); ++e) text += "</" + *e + ">";
  text += "</archangel>\n";
  Diagnostics d;
  (void)parse_config("c.xml", text, "", d);
  const auto line = static_cast<std::uint32_t>(path.size() + 1);
  const std::string self = path.empty() ? "archangel" : path.back();
  Taken t;
  for (const auto& x : d.sorted()) {
    if (x.code == "unknown-attribute" && x.line == line && x.message.find("on <" + self + ">") != std::string::npos) {
      t.attributes = archangel::test::listed_attributes(x.message, self);
    }
    if (x.code == "unknown-element" && x.line == line + 1 && x.message.find("in <" + self + ">") != std::string::npos) {
      t.children = archangel::test::listed_names(x.message, ": expected <");
    }
  }
  return t;
}

// docs/configuration.md documents every element and attribute the loader takes, each in the section
// of the top-level element it belongs to (<include>, which has none, in "Rules").
TEST(SystemConfig, TheReferenceDocumentsEveryElementAndAttributeTheLoaderTakes) {
  const std::string doc = archangel::test::read_text(archangel::test::source_dir() + "/docs/configuration.md");
  ASSERT_FALSE(doc.empty()) << "docs/configuration.md";
  const auto section = [&](const std::string& top) {
    std::size_t at = doc.find("\n## `<" + top + ">");
    if (at == std::string::npos) at = doc.find("\n## `<" + top + " ");
    if (at == std::string::npos) at = doc.find("\n## Rules");
    const std::size_t end = doc.find("\n## ", at + 1);
    return doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
  };
  std::size_t elements = 0;
  std::size_t attributes = 0;
  std::vector<std::vector<std::string>> todo;
  for (const auto& top : taken({}).children) todo.push_back({top});
  ASSERT_GE(todo.size(), 10U) << "the loader did not list <archangel>'s elements";
  while (!todo.empty()) {
    const auto path = todo.back();
    todo.pop_back();
    ASSERT_LT(path.size(), 5U) << "elements nest deeper than the configuration does";
    const std::string text = section(path.front());
    const auto t = taken(path);
    ++elements;
    EXPECT_NE(text.find("<" + path.back()), std::string::npos)
        << "docs/configuration.md's section of <" << path.front() << "> does not show <" << path.back() << ">";
    for (const auto& a : t.attributes) {
      ++attributes;
      EXPECT_TRUE(archangel::test::documents_attribute(text, path.back(), a))
          << "docs/configuration.md's section of <" << path.front() << "> does not document `" << a << "` of <"
          << path.back() << ">";
    }
    for (const auto& c : t.children) {
      auto child = path;
      child.push_back(c);
      todo.push_back(child);
    }
  }
  EXPECT_GE(elements, 25U);
  EXPECT_GE(attributes, 120U);
}

TEST(SystemConfig, VisionSharedMemoryAndSenderThreads) {
  Diagnostics d;
  const auto cfg = parse(R"(<vision source="udp" address="127.0.0.1" port="10020" scale="0" flip="true" sender="10.1.2.3"/>
<shm roudi="external" app_name="ctl_pc"/><control priority="85" sender_priority="75" sender_cpu="1"/>)",
                         d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_EQ(cfg->vision.source, VisionSource::udp);
  EXPECT_EQ(cfg->vision.address, "127.0.0.1");
  EXPECT_EQ(cfg->vision.port, 10020);
  EXPECT_EQ(cfg->vision.sender, "10.1.2.3");
  EXPECT_EQ(cfg->vision.scale, 0.0F);
  EXPECT_TRUE(cfg->vision.flip);
  EXPECT_EQ(cfg->shm.roudi, RouDiMode::external);
  EXPECT_EQ(cfg->shm.app_name, "ctl_pc");
  EXPECT_EQ(cfg->control.sender_priority, 75);
  EXPECT_EQ(cfg->control.sender_cpu, 1);
  // Defaults: ssl-vision's multicast group and port, an in-process RouDi.
  Diagnostics d2;
  const auto def = parse("", d2);
  ASSERT_TRUE(def);
  EXPECT_EQ(def->vision.address, "224.5.23.2");
  EXPECT_EQ(def->vision.port, 10006);
  EXPECT_EQ(def->vision.sender, "");  // the first heard
  EXPECT_EQ(def->shm.roudi, RouDiMode::in_process);
}

// Every error a text gives.
std::vector<std::string> errors_of(const std::string& text) {
  Diagnostics d;
  EXPECT_FALSE(parse(text, d)) << text;
  return messages(d);
}

TEST(SystemConfig, SimulatedCamerasAreOneOrAGrid) {
  Diagnostics d;
  const auto cfg = parse(R"(<simulation cameras="8" camera_overlap_mm="250" camera_calibration_mm="15" camera_skew_ms="4"
                                         vision_jitter_ms="3"/>
<perception align_cameras="false"/>)",
                         d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  EXPECT_EQ(cfg->simulation.cameras, 8U);
  EXPECT_FLOAT_EQ(cfg->simulation.camera_overlap_mm, 250);
  EXPECT_FLOAT_EQ(cfg->simulation.camera_calibration_mm, 15);
  EXPECT_EQ(cfg->simulation.camera_skew_us, 4000U);
  EXPECT_EQ(cfg->simulation.vision_jitter_us, 3000U);
  EXPECT_EQ(config::SystemConfig{}.simulation.vision_jitter_us, 0U);
  EXPECT_FALSE(cfg->perception.align_cameras);
  EXPECT_TRUE(config::SystemConfig{}.perception.align_cameras);
  EXPECT_EQ(error_of(R"(<simulation cameras="3"/>)"),
            "c.xml:2:22: error: 'cameras' of <simulation> is 3: expected 1 (one angled camera) or 2, 4, 6 or 8 "
            "(overhead cameras in a grid) [bad-value]");
  EXPECT_THAT(error_of(R"(<simulation cameras="9"/>)"), ::testing::HasSubstr("[out-of-range]"));
  EXPECT_THAT(error_of(R"(<simulation cameras="0"/>)"), ::testing::HasSubstr("expected at least 1"));
}

TEST(SystemConfig, BadVisionAndLinkAttributesAreLocated) {
  using ::testing::Contains;
  using ::testing::StartsWith;
  EXPECT_EQ(error_of(R"(<vision address="224.5.23"/>)"),
            "c.xml:2:18: error: 'address' of <vision> is '224.5.23': expected an IPv4 address such as 224.5.23.2 "
            "[bad-value]");
  EXPECT_EQ(error_of(R"(<vision sender="224.5.23.2"/>)"),
            "c.xml:2:17: error: 'sender' of <vision> is '224.5.23.2': expected the vision system's own (unicast) "
            "address, such as 192.168.1.20 [bad-value]");
  EXPECT_EQ(error_of(R"(<vision sender="0.0.0.0"/>)"),
            "c.xml:2:17: error: 'sender' of <vision> is '0.0.0.0': expected the vision system's own (unicast) "
            "address, such as 192.168.1.20 [bad-value]");
  EXPECT_THAT(error_of(R"(<vision sender="vision-pc"/>)"), ::testing::HasSubstr("expected an IPv4 address"));
  EXPECT_THAT(error_of(R"(<vision source="camera"/>)"), StartsWith("c.xml:2:17: error: "));
  EXPECT_THAT(error_of(R"(<vision source="camera"/>)"), ::testing::HasSubstr("udp"));
  EXPECT_THAT(error_of(R"(<shm roudi="maybe"/>)"), StartsWith("c.xml:2:13: error: "));
  // A frame takes a scale below 1/1000 as none (shm::scale_of): the configuration does not give one.
  EXPECT_EQ(error_of(R"(<vision scale="0.0001"/>)"),
            "c.xml:2:16: error: 'scale' of <vision> is '0.0001': expected 0 (fit the field) or a scale from 0.001 "
            "to 1000 [out-of-range]");
  EXPECT_THAT(errors_of(R"(<robot name="r"><link type="rcx"/></robot>)"),
              Contains("c.xml:2:17: error: <link type=\"rcx\"> needs 'device' (a tty such as /dev/ttyUSB0, or a LIRC "
                       "device /dev/lircN) [missing-attribute]"));
  EXPECT_THAT(errors_of(R"(<robot name="r"><link type="power_functions" device="/dev/lirc0" channel="4"/></robot>)"),
              Contains("c.xml:2:75: error: 'channel' of a Power Functions <link> is 4: expected 0..3 (the receiver's "
                       "channels 1..4) [out-of-range]"));
  // A robot named again keeps the type and channel of its earlier <link>: the checks of the second
  // <link> point at that element (found by fuzz_config_xml: they read the attribute it did not have).
  EXPECT_THAT(errors_of(R"(<robot name="r"><link type="rcx"/></robot><robot name="r"><link interval_ms="400"/></robot>)"),
              Contains("c.xml:2:59: error: <link type=\"rcx\"> needs 'device' (a tty such as /dev/ttyUSB0, or a LIRC "
                       "device /dev/lircN) [missing-attribute]"));
  EXPECT_THAT(errors_of(R"(<robot name="r"><link type="power_functions" device="/dev/lirc0" channel="4"/></robot>)"
                        R"(<robot name="r"><link interval_ms="60"/></robot>)"),
              Contains("c.xml:2:103: error: 'channel' of a Power Functions <link> is 4: expected 0..3 (the receiver's "
                       "channels 1..4) [out-of-range]"));
  EXPECT_THAT(errors_of(R"(<robot name="r"><link type="grsim" address="localhost"/></robot>)"),
              Contains(StartsWith("c.xml:2:45: error: 'address' of <link> is 'localhost'")));
}

TEST(SystemConfig, CrossChecksNameTheRobot) {
  EXPECT_NE(error_of(R"(<robot_kind name="k"/><robot name="a" kind="k" id="3"/><robot name="b" kind="k" id="3"/>)")
                .find("robot 'b': another robot already has team blue and id 3"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot_kind name="k"/><robot name="a" kind="q"/>)")
                .find("robot 'a' has kind 'q', which no <robot_kind> defines (known: k)"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot name="a"/>)").find("robot 'a' needs 'kind'"), std::string::npos);
  // A near miss of a name there is ends with it.
  EXPECT_NE(error_of(R"(<robot_kind name="holonomic"/><robot name="a" kind="holonomc"/>)")
                .find("which no <robot_kind> defines (known: holonomic); did you mean 'holonomic'?"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<robot_kind name="k"/><robot name="striker" kind="k"/><challenge><passing_side robot="striker2">)"
                     R"(<half x="0" y="0" width="1" height="1"/><dribble_quadrant x="0" y="0" width="1" height="1"/>)"
                     R"(</passing_side></challenge>)")
                .find("<passing_side> names robot 'striker2', which is not configured; did you mean 'striker'?"),
            std::string::npos);
  // Same id in the other team is another robot.
  Diagnostics d;
  EXPECT_TRUE(parse(R"(<robot_kind name="k"/><robot name="a" kind="k" id="3"/><robot name="b" kind="k" id="3" team="yellow"/>)", d))
      << ::testing::PrintToString(messages(d));
  // A static robot (it only stands on the field) has a kind only for its size: none is the field's
  // robot_radius, a typo is an error. It is not driven, so a root or a link is refused, not ignored.
  Diagnostics st;
  const auto keeper = [&](const std::string& robot) {
    return parse(R"(<robot_kind name="k" radius="75"/><challenge>)" + robot + "</challenge>", st);
  };
  const auto with_static = keeper(R"(<static_robot name="s" team="yellow" x="10" y="20"/>)");
  ASSERT_TRUE(with_static) << ::testing::PrintToString(messages(st));
  ASSERT_EQ(with_static->challenge->static_robots.size(), 1U);
  EXPECT_EQ(with_static->challenge->static_robots[0].start.x, 10.0F);
  EXPECT_NE(error_of(R"(<robot_kind name="k"/><challenge><static_robot name="s" kind="q"/></challenge>)")
                .find("robot 's' has kind 'q', which no <robot_kind> defines (known: k)"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<challenge><static_robot name="s" root="shooting"/></challenge>)")
                .find("unknown attribute 'root' on <static_robot>: the attributes of <static_robot> are name, team, id, "
                      "kind, x, y, orientation"),
            std::string::npos);
  EXPECT_NE(error_of(R"(<challenge><static_robot name="s"><link type="sim"/></static_robot></challenge>)")
                .find("unexpected element <link> in <static_robot>: expected it empty (a static robot is not driven)"),
            std::string::npos);
  // A setting that has no effect is a located warning, not an error.
  Diagnostics w;
  EXPECT_TRUE(parse(R"(<robot_kind name="h" drive="holonomic" min_turn_radius="50"/>)", w));
  ASSERT_EQ(w.warnings(), 1u);
  EXPECT_EQ(messages(w).at(0),
            "c.xml:2:1: warning: robot kind 'h': min_turn_radius has no effect on a holonomic drive [ignored-setting]");
}

// A kicker kicks along its heading: a facing tolerance that lets "high" take a heading so far off
// the line through the ball that a kick from the far end of the field misses the mouth is said
// (the Lego kind's 30 degrees: 9 at "high", 434 mm beside the centre on the thesis field, past the
// 285 mm the mouth leaves a 40 mm ball). The same tolerance without a kicker, or the shipped ssl
// kind's 8 degrees (ShippedDefaultsAndEveryChallengeLoadCleanly), is not.
TEST(SystemConfig, AKickerWhoseFacingToleranceLetsShotsPassThePostIsAWarning) {
  const std::string field = R"(<field length="2740" width="1520" goal_width="650" ball_radius="40"/>)";
  Diagnostics w;
  EXPECT_TRUE(parse(field + "\n" + R"(<robot_kind name="k" kicker="true" kick_speed="4000"/>)", w));
  ASSERT_EQ(w.warnings(), 1u);
  EXPECT_EQ(messages(w).at(0),
            "c.xml:3:1: warning: robot kind 'k' has a kicker, which kicks along its heading, and facing_tolerance_deg "
            "30: at <shot_on_goal probability=\"high\"> the heading may be 9 degrees off the line through the ball, so a "
            "kick aimed at the goal's centre from the far end of the field passes 434 mm beside it, past the 285 mm the "
            "mouth leaves the ball: such shots go past the post (the shipped ssl kind has 8 degrees) [kicker-facing]");
  for (const char* fine : {R"(<robot_kind name="k" kicker="false"/>)",
                           R"(<robot_kind name="k" kicker="true"><probability facing_tolerance_deg="19"/></robot_kind>)",
                           R"(<robot_kind name="k" kicker="true"><probability high="0.9"/></robot_kind>)"}) {
    Diagnostics d;
    EXPECT_TRUE(parse(field + "\n" + fine, d)) << fine;
    EXPECT_EQ(d.warnings(), 0u) << fine << ::testing::PrintToString(messages(d));
  }
  // "high" at 0 takes any heading.
  Diagnostics any;
  EXPECT_TRUE(parse(R"(<robot_kind name="k" kicker="true">
<probability high="0" facing_tolerance_deg="120"/></robot_kind>)",
                    any));
  ASSERT_EQ(any.warnings(), 1u);
  EXPECT_NE(messages(any).at(0).find("the heading may be 120 degrees off the line through the ball, so a kick aimed at "
                                     "the goal's centre from the far end of the field passes the goal line anywhere"),
            std::string::npos)
      << messages(any).at(0);
}

TEST(SystemConfig, IncludesResolveRelativelyAndRefuseCyclesDepthAndMissingFiles) {
  Files f;
  f.write("sub/beh/x.xml", "<behaviour/>");
  f.write("sub/part.xml", R"(<archangel><behaviours path="beh"/><table file="t.atbl"/></archangel>)");
  const auto top = f.write("top.xml", R"(<archangel><include file="sub/part.xml"/></archangel>)");
  Diagnostics d;
  const auto cfg = load_config(top, d);
  ASSERT_TRUE(cfg) << ::testing::PrintToString(messages(d));
  ASSERT_EQ(cfg->behaviour_paths.size(), 1u);
  EXPECT_EQ(cfg->behaviour_paths[0], f.dir() + "/sub/beh");
  EXPECT_EQ(cfg->table_file, f.dir() + "/sub/t.atbl");
  // A variant adds to its base's behaviour paths, or with replace="true" starts them afresh.
  const auto more = f.write("more.xml", R"(<archangel><include file="sub/part.xml"/><behaviours path="y.xml"/></archangel>)");
  const auto added = load_config(more, d);
  ASSERT_TRUE(added);
  EXPECT_EQ(added->behaviour_paths, (std::vector<std::string>{f.dir() + "/sub/beh", f.dir() + "/y.xml"}));
  const auto only = f.write("only.xml", R"(<archangel><include file="sub/part.xml"/>
<behaviours replace="true" path="y.xml"/><behaviours path="z.xml"/></archangel>)");
  const auto replaced = load_config(only, d);
  ASSERT_TRUE(replaced);
  EXPECT_EQ(replaced->behaviour_paths, (std::vector<std::string>{f.dir() + "/y.xml", f.dir() + "/z.xml"}));

  f.write("a.xml", R"(<archangel><include file="b.xml"/></archangel>)");
  const auto b = f.write("b.xml", R"(<archangel>
  <include file="a.xml"/></archangel>)");
  Diagnostics dc;
  EXPECT_FALSE(load_config(b, dc));
  ASSERT_EQ(dc.errors(), 1u);
  EXPECT_EQ(messages(dc)[0], f.dir() + "/a.xml:1:27: error: configuration file '" + f.dir() +
                                 "/b.xml' includes itself [include-cycle]");

  for (int i = 0; i < 10; ++i) {
    f.write("d" + std::to_string(i) + ".xml",
            "<archangel><include file=\"d" + std::to_string(i + 1) + ".xml\"/></archangel>");
  }
  f.write("d10.xml", "<archangel/>");
  Diagnostics dd;
  EXPECT_FALSE(load_config(f.dir() + "/d0.xml", dd));
  EXPECT_NE(messages(dd).at(0).find("includes nested deeper than 8 [too-deep]"), std::string::npos);

  const auto missing = f.write("m.xml", R"(<archangel><include file="nope.xml"/></archangel>)");
  Diagnostics dm;
  EXPECT_FALSE(load_config(missing, dm));
  EXPECT_EQ(messages(dm), (std::vector<std::string>{
                             f.dir() + "/nope.xml: error: cannot open: No such file or directory [io]",
                             f.dir() + "/m.xml:1:27: note: '" + f.dir() + "/nope.xml' is included here [included-from]"}));

  // Behaviours or a table that are not there are said where they are named, resolved, as warnings
  // (a command given other behaviours instead runs without them); the ones that are there are not.
  Diagnostics dw;
  ASSERT_TRUE(load_config(top, dw));
  EXPECT_EQ(messages(dw), (std::vector<std::string>{
                              f.dir() + "/sub/part.xml:1:49: warning: <table file> 't.atbl' is '" + f.dir() +
                              "/sub/t.atbl', which does not exist (a relative path is relative to the file that "
                              "names it) [missing-path]"}));
  const auto absolute = f.write("abs.xml", R"(<archangel><behaviours path="/nonexistent/beh"/></archangel>)");
  Diagnostics da;
  ASSERT_TRUE(load_config(absolute, da));
  EXPECT_EQ(messages(da), (std::vector<std::string>{f.dir() + "/abs.xml:1:30: warning: <behaviours path> "
                                                    "'/nonexistent/beh' does not exist [missing-path]"}));
}

// The source hash names the configuration as read: every file's content, in order, so an edit in
// an included file changes it as an edit in the main file does; loading it again does not.
TEST(SystemConfig, TheSourceHashCoversEveryFileReadAndNothingElse) {
  Files f;
  f.write("part.xml", R"(<archangel><task_manager hysteresis="0.05"/></archangel>)");
  const auto main = f.write("main.xml", R"(<archangel><include file="part.xml"/></archangel>)");
  Diagnostics d;
  const auto first = load_config(main, d);
  const auto again = load_config(main, d);
  ASSERT_TRUE(first && again);
  EXPECT_EQ(first->source_hash, again->source_hash);
  EXPECT_NE(first->source_hash, SystemConfig{}.source_hash);

  f.write("part.xml", R"(<archangel><task_manager hysteresis="0.06"/></archangel>)");
  const auto edited = load_config(main, d);
  ASSERT_TRUE(edited);
  EXPECT_NE(edited->source_hash, first->source_hash);

  // The same bytes from text hash the same as from the file.
  f.write("part.xml", R"(<archangel><task_manager hysteresis="0.05"/></archangel>)");
  const auto from_text =
      parse_config("main.xml", R"(<archangel><include file="part.xml"/></archangel>)", f.dir(), d);
  ASSERT_TRUE(from_text);
  EXPECT_EQ(from_text->source_hash, first->source_hash);
  EXPECT_EQ(d.errors(), 0u);
}

TEST(SystemConfig, HostileIncludesFailFastInsteadOfHanging) {
  Files f;
  const std::string fifo = f.dir() + "/fifo.xml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& target : {std::string("/dev/zero"), fifo, f.dir()}) {
    const auto top = f.write("top.xml", "<archangel><include file=\"" + target + "\"/></archangel>");
    Diagnostics d;
    EXPECT_FALSE(load_config(top, d)) << target;
    ASSERT_EQ(d.errors(), 1u) << target;
    EXPECT_NE(messages(d)[0].find(target + ": error: "), std::string::npos) << messages(d)[0];
  }
  // Each file includes the next ten times, eight deep: 10^8 reads (it ran for minutes; 5 s at six
  // deep). Refused at the 257th read, once.
  for (int k = 0; k <= 8; ++k) {
    std::string xml = "<archangel>\n";
    for (int i = 0; i < 10 && k < 8; ++i) xml += "<include file=\"c" + std::to_string(k + 1) + ".xml\"/>\n";
    f.write("c" + std::to_string(k) + ".xml", xml + "</archangel>\n");
  }
  Diagnostics d;
  EXPECT_FALSE(load_config(f.dir() + "/c0.xml", d));
  ASSERT_EQ(d.errors(), 1u) << messages(d)[0];
  EXPECT_EQ(messages(d)[0], f.dir() + "/c7.xml:6:16: error: more than 256 files read for one configuration (a file "
                                       "included again is read again): expected fewer <include> elements "
                                       "[too-many-includes]");
}

}  // namespace
}  // namespace archangel::config
