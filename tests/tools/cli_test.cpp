// The `archangel` command line, run as a user runs it: exit codes, output formats, the bad-file
// corpus, and the flatten round trip through a file.
#include <gtest/gtest.h>

#include <regex>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "run_process.hpp"
#include "test_paths.hpp"
#include "text_files.hpp"
#include "udp_peer.hpp"

namespace archangel::test {
namespace {

namespace fs = std::filesystem;

ProcessResult cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv{cli_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv);
}

std::string lib(const std::string& sub = {}) { return sub.empty() ? library_dir() : library_dir() + "/" + sub; }

TEST(Cli, HelpAndUsageErrors) {
  const auto help = cli({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  EXPECT_NE(help.out.find("flatten"), std::string::npos);
  const auto check_help = cli({"check", "--help"});
  EXPECT_EQ(check_help.status, 0);
  EXPECT_NE(check_help.out.find("--werror"), std::string::npos);
  // The release and the commit it was built from (or that there is none: not a checkout).
  const auto version = cli({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(std::regex_match(version.out, std::regex(R"(archangel \d+\.\d+\.\d+ \((git [0-9a-f]{7,}(-dirty)?|)"
                                                       R"(revision unknown)\)\n)")))
      << version.out;
  EXPECT_EQ(cli({}).status, 2);
  EXPECT_EQ(cli({"check"}).status, 2);
  EXPECT_EQ(cli({"check", "--format", "xml", lib()}).status, 2);
  EXPECT_EQ(cli({"check", "--no-such-option", lib()}).status, 2);
  EXPECT_EQ(cli({"frobnicate"}).status, 2);
  const auto no_output = cli({"flatten", lib()});
  EXPECT_EQ(no_output.status, 2);
  EXPECT_NE(no_output.err.find("flatten: -o FILE or --dump text|json is required"), std::string::npos) << no_output.err;
}

// A mistyped command or option is a usage error (exit 2) that names the command it is in, the
// nearest name there is, and that command's help.
TEST(Cli, AMistypedCommandOrOptionIsAnsweredWithTheNearestOne) {
  const auto command = cli({"stauts"});
  EXPECT_EQ(command.status, 2);
  EXPECT_NE(command.err.find("archangel: unknown command 'stauts': expected check, flatten, sim, bench-loop, run, "
                             "vision, record, replay or status; did you mean 'status'?\nRun 'archangel --help'"),
            std::string::npos)
      << command.err;
  const auto option = cli({"sim", "--sed", "3"});
  EXPECT_EQ(option.status, 2);
  EXPECT_EQ(option.err,
            "archangel sim: unknown option '--sed'; did you mean '--seed'?\nRun 'archangel sim --help' for its "
            "options.\n");
  // --name=value is the option --name; a prefix of only one option is taken as meant.
  EXPECT_NE(cli({"sim", "--sede=4"}).err.find("unknown option '--sede'; did you mean '--seed'?"), std::string::npos);
  EXPECT_NE(cli({"bench-loop", "--cpu", "-1", "--sec", "2"}).err.find("unknown option '--sec'; did you mean '--seconds'?"),
            std::string::npos);
  // Nothing near: nothing guessed, and a one-letter option is not near another.
  EXPECT_EQ(cli({"status", "-j"}).err,
            "archangel status: unknown option '-j'\nRun 'archangel status --help' for its options.\n");
  EXPECT_NE(cli({"--verison"}).err.find("archangel: unknown option '--verison'; did you mean '--version'?"),
            std::string::npos);
  EXPECT_NE(cli({"--json", "status"}).err.find("unknown option '--json': a command's options follow its name"),
            std::string::npos);
  // Other usage errors name their command and its help.
  const auto missing = cli({"run", "--config"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("archangel run: --config: 1 required TEXT missing\nRun 'archangel run --help' for its "
                             "options."),
            std::string::npos)
      << missing.err;
}

// Every command's help, and the error for a wrong choice, is plain text that names the choices
// (an enum given to CLI11 printed its values as raw bytes: "{gcc->\0,json->\1}", cut at the NUL).
TEST(Cli, HelpAndChoiceErrorsArePlainText) {
  const auto plain = [](const std::string& text) {
    return std::none_of(text.begin(), text.end(), [](char c) {
      const auto u = static_cast<unsigned char>(c);
      return u < 0x20 && c != '\n' && c != '\t';
    });
  };
  for (const char* command : {"check", "flatten", "sim", "bench-loop", "run", "vision", "status", "record", "replay"}) {
    const auto help = cli({command, "--help"});
    EXPECT_EQ(help.status, 0) << command;
    EXPECT_TRUE(plain(help.out)) << command << ":\n" << help.out;
  }
  EXPECT_NE(cli({"check", "--help"}).out.find("--format TEXT:{gcc,json}"), std::string::npos);
  const auto wrong = cli({"check", "--format", "xml", lib()});
  EXPECT_EQ(wrong.status, 2);
  EXPECT_NE(wrong.err.find("--format: xml not in {gcc,json}"), std::string::npos) << wrong.err;
  EXPECT_TRUE(plain(wrong.err)) << wrong.err;
  const auto upper = cli({"check", "--format", "JSON", lib()});
  EXPECT_EQ(upper.status, 0) << upper.err;
  EXPECT_TRUE(nlohmann::json::parse(upper.out)["diagnostics"].is_array()) << "JSON is json";
}

// Numbers out of range are usage errors that say what is wanted (not CLI11's range of a double,
// not a negative seed taken as 2^64 - 5).
TEST(Cli, BadNumbersAreUsageErrorsThatSayWhatIsWanted) {
  const auto zero = cli({"sim", "--challenge", "passing", "--seconds", "0"});
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("--seconds: '0' is not a number of seconds greater than 0"), std::string::npos) << zero.err;
  EXPECT_LT(zero.err.size(), 200U) << zero.err;
  for (const char* bad : {"-2", "abc", "inf", "nan", "1e999", "3s"}) {
    const auto r = cli({"run", "--seconds", bad});
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("is not a number of seconds greater than 0"), std::string::npos) << r.err;
  }
  EXPECT_EQ(cli({"status", "--timeout", "-1"}).status, 2);
  for (const char* bad : {"-5", "1.5", "99999999999999999999", ""}) {
    const auto r = cli({"sim", "--challenge", "passing", "--seed", bad});
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("is not a whole number from 0 to 18446744073709551615"), std::string::npos) << r.err;
  }
  EXPECT_EQ(cli({"record", "--out", "x.rec", "--frames", "-3"}).status, 2);
  // Durations whose nanoseconds would not fit the clock, and a simulated run longer than the day a
  // challenge file may ask for.
  const auto forever = cli({"run", "--seconds", "1e30"});
  EXPECT_EQ(forever.status, 2);
  EXPECT_NE(forever.err.find("--seconds: '1e30' is not a number of seconds greater than 0 and at most 1000000000"),
            std::string::npos)
      << forever.err;
  const auto long_sim = cli({"sim", "--challenge", "passing", "--seconds", "86401"});
  EXPECT_EQ(long_sim.status, 2);
  EXPECT_NE(long_sim.err.find("'86401' is not a number of seconds greater than 0 and at most 86400"), std::string::npos)
      << long_sim.err;
  // A CPU this machine does not have: the measurement would not be the one asked for.
  for (const char* cpu : {"9999", "-2", "one"}) {
    const auto r = cli({"bench-loop", "--seconds", "1", "--cpu", cpu});
    EXPECT_EQ(r.status, 2) << cpu;
    EXPECT_NE(r.err.find("--cpu: '" + std::string(cpu) + "' is not -1 or a CPU of this machine (0 to "),
              std::string::npos)
        << r.err;
  }
  // A configuration folder that is not there is said as such, not as a challenge that is missing.
  for (const char* command : {"sim", "bench-loop", "run", "replay"}) {
    const auto r = command == std::string("replay") ? cli({command, "x.rec", "--config-dir", "/no/such/dir"})
                                                    : cli({command, "--config-dir", "/no/such/dir"});
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_NE(r.err.find("--config-dir: '/no/such/dir' is not a directory (no such file or directory)"),
              std::string::npos)
        << command << ": " << r.err;
  }
  const auto empty_dir = cli({"sim", "--config-dir", fs::temp_directory_path().string()});
  EXPECT_EQ(empty_dir.status, 2);
  EXPECT_NE(empty_dir.err.find("challenges holds no challenge files (*.xml)"), std::string::npos) << empty_dir.err;
}

// A full disk (/dev/full: every write fails with ENOSPC) is an error, said, with exit 1: a cut
// trace, picture or JSON report is not taken for a whole one.
TEST(Cli, OutputThatCannotBeWrittenIsAnError) {
  ASSERT_TRUE(fs::exists("/dev/full"));
  const auto shell = [](const std::string& args) {
    return run_process({"/bin/sh", "-c", "exec " + cli_path() + " " + args + " > /dev/full"});
  };
  const std::vector<std::string> commands{"check --format json " + lib("racetrack"),
                                          "flatten --dump json " + lib("racetrack"),
                                          "sim --challenge racetrack --seconds 1 --json"};
  for (const auto& args : commands) {
    const auto r = shell(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("archangel: cannot write the standard output"), std::string::npos) << args << ": " << r.err;
  }
  const auto trace = cli({"sim", "--challenge", "racetrack", "--seconds", "1", "--trace", "/dev/full"});
  EXPECT_EQ(trace.status, 1);
  EXPECT_NE(trace.err.find("archangel sim: cannot write /dev/full: No space left on device"), std::string::npos)
      << trace.err;
  const auto svg = cli({"sim", "--challenge", "racetrack", "--seconds", "1", "--svg", "/dev/full"});
  EXPECT_EQ(svg.status, 1);
  EXPECT_NE(svg.err.find("archangel sim: cannot write /dev/full"), std::string::npos) << svg.err;
  EXPECT_EQ(svg.err.find("the run's picture is in"), std::string::npos) << svg.err;
  // flatten -o never puts the table in place of a device.
  const auto table = cli({"flatten", lib("racetrack"), "-o", "/dev/full"});
  EXPECT_EQ(table.status, 1);
  EXPECT_NE(table.err.find("/dev/full: not a regular file (a device, FIFO or socket)"), std::string::npos) << table.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(Cli, LibraryChecksCleanWithWerror) {
  const auto r = cli({"check", "--werror", lib()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto s = cli({"check", "--stats", lib("goal_scoring")});
  EXPECT_EQ(s.status, 0);
  EXPECT_NE(s.out.find("worst case per robot per cycle: 8 tests, 2 positions, 2 actions, 3 candidates"),
            std::string::npos)
      << s.out;
}

TEST(Cli, JsonFormatIsMachineReadable) {
  const std::string bad = source_dir() + "/tests/behaviours/bad/bad_enum.xml";
  const auto r = cli({"check", "--format", "json", "--stats", bad});
  EXPECT_EQ(r.status, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["errors"], 1);
  EXPECT_EQ(j["diagnostics"][0]["line"], 5);
  EXPECT_EQ(j["diagnostics"][0]["column"], 17);
  EXPECT_EQ(j["diagnostics"][0]["code"], "bad-enum");
  EXPECT_TRUE(j.contains("stats"));
}

TEST(Cli, MissingPathIsAnInputError) {
  const auto r = cli({"check", "/nonexistent/file.xml"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent/file.xml: error: no such file or directory"), std::string::npos) << r.err;
  // One part misspelt: the path that is there.
  const std::string typo = source_dir() + "/behaviours/libary/goal_scoring";
  const auto near = cli({"check", typo});
  EXPECT_EQ(near.status, 1);
  EXPECT_NE(near.err.find(typo + ": error: no such file or directory; did you mean '" + source_dir() +
                          "/behaviours/library/goal_scoring'? [io]"),
            std::string::npos)
      << near.err;
}

// check --config: a daemon configuration with its behaviours, as `archangel run` loads them, and
// what the daemon would refuse at start-up, each at its element; nothing is opened (the shipped
// IR configuration checks clean on a machine without its devices).
TEST(Cli, CheckConfigSaysWhatTheDaemonWouldRefuseAndWhere) {
  for (const char* shipped : {"control-pc.xml", "control-pc-lego.xml", "control-pc-sim.xml"}) {
    const auto r = cli({"check", "--config", source_dir() + "/config/" + shipped, "--werror"});
    EXPECT_EQ(r.status, 0) << shipped << ": " << r.err;
    EXPECT_EQ(r.err, "") << shipped;
  }
  const fs::path dir = fs::temp_directory_path() / ("archangel-check-config-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bad = (dir / "bad.xml").string();
  std::ofstream(bad) << "<archangel>\n  <include file=\"" << source_dir() << "/config/control-pc.xml\"/>\n"
                     << "  <robot name=\"ghost\" team=\"yellow\" id=\"3\" kind=\"lego\" root=\"noSuchBehaviour\">\n"
                     << "    <link type=\"grsim\"/>\n  </robot>\n"
                     << "  <robot name=\"pf\" team=\"yellow\" id=\"4\" kind=\"lego\" root=\"shooting\">\n"
                     << "    <link type=\"power_functions\" device=\"/dev/lirc0\" channel=\"3\"/>\n  </robot>\n"
                     << "  <robot name=\"odd\" team=\"yellow\" id=\"5\" kind=\"lego\" root=\"shooting\">\n"
                     << "    <link type=\"sim\"/>\n  </robot>\n"
                     << "  <robot name=\"typo\" team=\"yellow\" id=\"6\" kind=\"lego\" root=\"shootng\">\n"
                     << "    <link type=\"grsim\"/>\n  </robot>\n"
                     << "</archangel>\n";
  const auto r = cli({"check", "--config", bad});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(bad + ":3:3: error: robot 'ghost': root behaviour 'noSuchBehaviour' is not in the behaviour "
                             "set [daemon-refuses]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(bad + ":6:3: error: Power Functions link /dev/lirc0: channel 4 (and the next, for the second "
                             "receiver of a four-motor robot)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(bad + ":9:3: error: robot 'odd': a <link type=\"sim\"> needs <vision source=\"sim\">"),
            std::string::npos)
      << r.err;
  // A root that is a near miss of a behaviour of the set is answered with it.
  EXPECT_NE(r.err.find(bad + ":12:3: error: robot 'typo': root behaviour 'shootng' is not in the behaviour set; did "
                             "you mean 'shooting'? [daemon-refuses]"),
            std::string::npos)
      << r.err;
  // The Power Functions robot's two receivers also take longer than its 20 ms interval: a warning.
  EXPECT_NE(r.err.find(bad + ":6:3: warning: sender pf (pf): one round of writes can keep its links busy "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("4 error(s), 1 warning(s)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("<command line>"), std::string::npos) << "a missing root is said at its robot";
  const auto j = nlohmann::json::parse(cli({"check", "--config", bad, "--format", "json"}).out);
  EXPECT_EQ(j["errors"], 4);
  EXPECT_EQ(j["diagnostics"][0]["code"], "daemon-refuses");
  EXPECT_EQ(j["diagnostics"][0]["line"], 3);
  // Other behaviours for the same configuration: its robots' root must be among them.
  const auto other = cli({"check", "--config", source_dir() + "/config/control-pc.xml",
                          source_dir() + "/behaviours/library/racetrack"});
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("root behaviour 'shooting' is not in the behaviour set [daemon-refuses]"),
            std::string::npos)
      << other.err;
  // A table file that is not whole is said at the table file.
  const std::string table = (dir / "goal.atbl").string();
  ASSERT_EQ(cli({"flatten", test::library_dir() + "/goal_scoring", "-o", table}).status, 0);
  const std::string with_table = (dir / "table.xml").string();
  std::ofstream(with_table) << "<archangel><include file=\"" << source_dir() << "/config/control-pc.xml\"/><table file=\""
                            << table << "\"/></archangel>\n";
  // A whole one checks clean; --stats says where the statistics are (a table has none of its own).
  const auto whole = cli({"check", "--config", with_table, "--stats"});
  EXPECT_EQ(whole.status, 0) << whole.err;
  EXPECT_EQ(whole.out, "");
  EXPECT_EQ(whole.err.rfind(table + ": note: --stats: a table file has no statistics of its own: check the "
                                    "behaviours it was flattened from (archangel check --stats DIR)",
                            0),
            0U)
      << whole.err;
  fs::resize_file(table, 100);
  const auto cut = cli({"check", "--config", with_table});
  EXPECT_EQ(cut.status, 1);
  EXPECT_EQ(cut.err.rfind(table + ": error: truncated table file: ", 0), 0U) << cut.err;
  // What is about the whole configuration is said at its file: no robot, no behaviours.
  const std::string empty = (dir / "empty.xml").string();
  std::ofstream(empty) << "<archangel><include file=\"" << source_dir() << "/config/defaults.xml\"/><behaviours path=\""
                       << test::library_dir() << "/goal_scoring\"/></archangel>\n";
  EXPECT_EQ(cli({"check", "--config", empty}).err.rfind(
                empty + ": error: the configuration has no <robot> to control [daemon-refuses]\n", 0),
            0U);
  // A challenge scenario is not a daemon's configuration by itself: said once, with what runs it.
  const std::string scenario = source_dir() + "/config/challenges/passing.xml";
  EXPECT_EQ(cli({"check", "--config", scenario}).err,
            scenario + ": error: a challenge scenario, whose robots drive in the simulator: `archangel sim "
                       "--challenge " + scenario + "` runs it; the daemon runs it from a configuration that includes "
                       "it and adds <vision source=\"sim\">, as config/control-pc-sim.xml does [daemon-refuses]\n"
                       "1 error(s), 0 warning(s)\n");
  // The simulator as the world without a scenario, and a robot with no way to reach it.
  const std::string unlinked = (dir / "unlinked.xml").string();
  std::ofstream(unlinked) << "<archangel>\n  <include file=\"" << source_dir() << "/config/defaults.xml\"/>\n"
                          << "  <behaviours path=\"" << test::library_dir() << "/goal_scoring\"/>\n"
                          << "  <vision source=\"sim\"/>\n"
                          << "  <robot name=\"striker\" team=\"blue\" id=\"0\" kind=\"lego\" root=\"shooting\"/>\n"
                          << "</archangel>\n";
  EXPECT_EQ(cli({"check", "--config", unlinked}).err,
            unlinked + ":4:3: error: <vision source=\"sim\"> runs the field simulator, which needs a <challenge> "
                       "scenario [daemon-refuses]\n" +
                unlinked + ":5:3: error: robot 'striker' has no <link> [daemon-refuses]\n2 error(s), 0 warning(s)\n");
  // `run` refuses the same, said the same way, before it connects to shared memory (no RouDi runs
  // here) or opens a device.
  const auto no_robot = cli({"run", "--config", empty, "--seconds", "1"});
  EXPECT_EQ(no_robot.status, 1);
  EXPECT_EQ(no_robot.err, empty + ": error: the configuration has no <robot> to control [daemon-refuses]\n");
  const std::string refused = (dir / "refused.xml").string();
  std::ofstream(refused) << "<archangel>\n  <include file=\"" << source_dir() << "/config/control-pc.xml\"/>\n"
                         << "  <robot name=\"odd\" team=\"yellow\" id=\"5\" kind=\"lego\" root=\"shooting\">\n"
                         << "    <link type=\"sim\"/>\n  </robot>\n</archangel>\n";
  const auto run_refused = cli({"run", "--config", refused, "--seconds", "1"});
  EXPECT_EQ(run_refused.status, 1);
  EXPECT_EQ(run_refused.err, refused + ":3:3: error: robot 'odd': a <link type=\"sim\"> needs <vision source=\"sim\"> "
                                       "[daemon-refuses]\n");
  // Behaviours that are not there: said at the attribute that names them; not said when other
  // behaviours are given instead (so a configuration for another machine checks with --werror).
  const std::string elsewhere = (dir / "elsewhere.xml").string();
  std::ofstream(elsewhere) << "<archangel><include file=\"" << source_dir()
                           << "/config/control-pc.xml\"/><behaviours replace=\"true\" path=\"gone\"/></archangel>\n";
  const auto gone = cli({"check", "--config", elsewhere});
  EXPECT_EQ(gone.status, 1);
  EXPECT_NE(gone.err.find(elsewhere + ":1:"), std::string::npos) << gone.err;
  EXPECT_NE(gone.err.find(": warning: <behaviours path> 'gone' is '" + (dir / "gone").string() +
                          "', which does not exist (a relative path is relative to the file that names it) "
                          "[missing-path]"),
            std::string::npos)
      << gone.err;
  const auto instead = cli({"check", "--config", elsewhere, test::library_dir() + "/goal_scoring", "--werror"});
  EXPECT_EQ(instead.status, 0) << instead.err;
  EXPECT_EQ(instead.err.find("missing-path"), std::string::npos) << instead.err;
  const std::string nothing = (dir / "nothing.xml").string();
  std::ofstream(nothing) << "<archangel/>\n";
  EXPECT_EQ(cli({"check", "--config", nothing}).err.rfind(nothing + ": error: no behaviours: expected ", 0), 0U);
  // Neither a path nor a configuration: a usage error.
  EXPECT_EQ(cli({"check"}).status, 2);
  fs::remove_all(dir);
}

// Two robots whose links drive one receiver (a Power Functions channel, a serial bridge id, an RCX
// tower, which has no addressing): each would take both robots' commands. Refused by check and run
// at the second robot, naming the first; one device under two names is one device.
TEST(Cli, TwoRobotsOnOneReceiverAreRefused) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cli-receivers";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream((dir / "tower").string()) << "";
  fs::create_symlink(dir / "tower", dir / "tower-by-id");
  const auto config = [&](const std::string& name, const std::string& link1, const std::string& link2,
                          const std::string& attributes2) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << "<archangel>\n  <include file=\"" << source_dir() << "/config/control-pc-lego.xml\"/>\n"
                        << "  <robot name=\"passer\">" << link1 << "</robot>\n"
                        << "  <robot name=\"receiver\"" << attributes2 << ">" << link2 << "</robot>\n</archangel>\n";
    return path;
  };
  struct Case {
    std::string name, link1, link2, said, attributes2 = {};
  };
  const std::string tty = R"(<link type="serial" device="/dev/ttyUSB0"/>)";
  const std::string lirc = R"(<link type="power_functions" device="/dev/lirc0" )";
  const std::vector<Case> cases{
      // lego robots are holonomic: channel 0 takes Power Functions channels 1 and 2.
      {"pf.xml", lirc + R"(channel="0"/>)", lirc + R"(channel="1"/>)",
       "drives Power Functions /dev/lirc0 channel 2, as the link of robot 'passer' does: each robot would take both "
       "robots' commands; give each its own channel or transmitter"},
      {"serial.xml", tty, tty, ""},  // ids 0 and 1: one bridge, two robots
      {"serial_id.xml", tty, tty,
       "drives serial bridge /dev/ttyUSB0 id 0, as the link of robot 'passer' does: each robot would take both "
       "robots' commands; give each its own id or device",
       R"( team="yellow" id="0")"},  // blue 0 and yellow 0: one bridge id
      {"rcx.xml", R"(<link type="rcx" device=")" + (dir / "tower").string() + R"("/>)",
       R"(<link type="rcx" device=")" + (dir / "tower-by-id").string() + R"("/>)",
       "drives RCX tower " + fs::canonical(dir / "tower").string() +
           ", as the link of robot 'passer' does: each robot would take both robots' commands; give each its own tower "
           "(an RCX takes every message in range)"},
  };
  for (const auto& c : cases) {
    const std::string path = config(c.name, c.link1, c.link2, c.attributes2);
    const auto checked = cli({"check", "--config", path});
    if (c.said.empty()) {
      EXPECT_EQ(checked.status, 0) << c.name << ": " << checked.err;
      continue;
    }
    EXPECT_EQ(checked.status, 1) << c.name;
    EXPECT_NE(checked.err.find(path + ":4:3: error: robot 'receiver': its <link> " + c.said + " [daemon-refuses]\n"),
              std::string::npos)
        << checked.err;
    const auto run = cli({"run", "--config", path, "--seconds", "1"});
    EXPECT_EQ(run.status, 1);
    EXPECT_NE(run.err.find("error: robot 'receiver': its <link> " + c.said), std::string::npos) << run.err;
  }
  // The shipped IR configuration: channels 1+2 and 3+4 of one transmitter.
  EXPECT_EQ(cli({"check", "--config", source_dir() + "/config/control-pc-lego.xml"}).status, 0);
  fs::remove_all(dir);
}

// Robots of two grSims whose robot status comes to one port: only one socket gets the port's
// datagrams, so check --config warns at the second robot. One grSim, or two on their own ports, do not.
TEST(Cli, TwoGrSimsOnOneStatusPortAreWarnedAbout) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cli-status-port";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto config = [&](const std::string& name, const std::string& link) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << "<archangel>\n  <include file=\"" << source_dir() << "/config/control-pc.xml\"/>\n"
                        << "  <robot name=\"keeper\" team=\"blue\" id=\"1\" kind=\"ssl\" root=\"shooting\">\n"
                        << "    " << link << "\n  </robot>\n</archangel>\n";
    return path;
  };
  const std::string shared = config("shared.xml", R"(<link type="grsim" address="127.0.0.2" port="20011"/>)");
  const auto checked = cli({"check", "--config", shared});
  EXPECT_EQ(checked.status, 0) << checked.err;
  EXPECT_NE(checked.err.find(shared + ":3:3: warning: robot 'keeper': grSim's robot status comes to UDP port 30011 "
                                      "from 127.0.0.2, as it does for robot 'striker' from another grSim at 127.0.0.1: "
                                      "only one socket gets the port's datagrams (the one opened last), so one "
                                      "grSim's status is not read; give each grSim its own status port (<link "
                                      "status_port>) [status-port-shared]"),
            std::string::npos)
      << checked.err;
  EXPECT_EQ(cli({"check", "--werror", "--config", shared}).status, 1);
  for (const std::string& fine : {std::string(R"(<link type="grsim" address="127.0.0.1" port="20011"/>)"),
                                  std::string(R"(<link type="grsim" address="127.0.0.2" status_port="30013"/>)"),
                                  std::string(R"(<link type="grsim" address="127.0.0.2" status_port="0"/>)")}) {
    const auto ok = cli({"check", "--werror", "--config", config("fine.xml", fine)});
    EXPECT_EQ(ok.status, 0) << fine << "\n" << ok.err;
  }
  fs::remove_all(dir);
}

// Each bad file: exit 1 (with --werror, so warning-only files count) and the first diagnostic is
// on the golden file's first line and column.
TEST(Cli, EveryBadFileFailsWithALocatedDiagnostic) {
  const fs::path dir = source_dir() + "/tests/behaviours/bad";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".xml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 30u);
  for (const auto& f : files) {
    const auto r = cli({"check", "--werror", f.string()});
    EXPECT_EQ(r.status, 1) << f;
    std::ifstream golden(dir / (f.stem().string() + ".expected"));
    std::string first;
    std::getline(golden, first);
    // golden: "name.xml:L:C: ..."; the CLI prints the path it was given.
    const std::string where = first.substr(0, first.find(": "));
    const std::string expect = f.parent_path().string() + "/" + where;
    EXPECT_EQ(r.err.substr(0, expect.size()), expect) << r.err;
  }
}

TEST(Cli, FlattenToFileAndDumpRoundTrip) {
  const std::string table = ::testing::TempDir() + "/cli-library.atbl";
  const auto w = cli({"flatten", lib(), "-o", table});
  ASSERT_EQ(w.status, 0) << w.err;
  const auto from_xml = cli({"flatten", "--dump", "text", lib()});
  const auto from_file = cli({"flatten", "--dump", "text", table});
  ASSERT_EQ(from_xml.status, 0);
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_EQ(from_xml.out, from_file.out);
  EXPECT_NE(from_xml.out.find("behaviours 20"), std::string::npos);
  const auto json = cli({"flatten", "--dump", "json", table});
  ASSERT_EQ(json.status, 0);
  EXPECT_EQ(nlohmann::json::parse(json.out)["behaviours"].size(), 20u);
}

TEST(Cli, CorruptTableFileIsRejected) {
  const std::string table = ::testing::TempDir() + "/cli-corrupt.atbl";
  ASSERT_EQ(cli({"flatten", lib("racetrack"), "-o", table}).status, 0);
  {
    std::fstream f(table, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x55');
  }
  const auto r = cli({"flatten", "--dump", "text", table});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("corrupt table file: CRC-32"), std::string::npos) << r.err;
  fs::resize_file(table, 60);
  const auto t = cli({"flatten", "--dump", "text", table});
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.err.find("truncated table file"), std::string::npos) << t.err;
}

TEST(Cli, FlattenRefusesASetWithErrors) {
  const std::string out = ::testing::TempDir() + "/never-written.atbl";
  fs::remove(out);
  const auto r = cli({"flatten", source_dir() + "/tests/behaviours/bad/cycle_in_behaviour_lists.xml", "-o", out});
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(out));
}

// What flatten would refuse, check says too; a tree deeper than the engine descends has no work
// bound, and --stats says so instead of printing one that means nothing.
TEST(Cli, CheckSaysWhatFlattenWouldRefuseAndWhenThereIsNoWorkBound) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cli-too-large";
  fs::create_directories(dir);
  const std::string lists = source_dir() + "/tests/behaviours/bad/target_lists_over_capacity.xml";  // 65 lists
  const std::string said =
      lists + ": error: the behaviour set does not fit one table: it makes 65 target lists: the limit is 64 [too-large]";
  const auto checked = cli({"check", lists});
  EXPECT_EQ(checked.status, 1);
  EXPECT_NE(checked.err.find(said), std::string::npos) << checked.err;
  const auto flattened = cli({"flatten", lists, "-o", (dir / "t.atbl").string()});
  EXPECT_EQ(flattened.status, 1) << flattened.err;  // was "internal error" (exit 70)
  EXPECT_NE(flattened.err.find(said), std::string::npos) << flattened.err;
  EXPECT_FALSE(fs::exists(dir / "t.atbl"));

  const auto deep = cli({"check", "--stats", source_dir() + "/tests/behaviours/bad/tree_too_deep.xml"});
  EXPECT_EQ(deep.status, 1);
  EXPECT_NE(deep.out.find("worst case per robot per cycle: not computed: the tree under 'level0' is deeper than the "
                          "engine descends\n"),
            std::string::npos)
      << deep.out;
  const auto json = cli({"check", "--stats", "--format", "json", source_dir() + "/tests/behaviours/bad/tree_too_deep.xml"});
  EXPECT_EQ(nlohmann::json::parse(json.out)["stats"]["worst_case"],
            nlohmann::json({{"not_computed", "the tree under 'level0' is deeper than the engine descends"}}));
}

// Not with the sanitizers, which reserve terabytes of address space, nor under qemu, where the
// limit is the emulator's, which reserves 128 MB for its translated code before the program starts.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && !defined(ARCHANGEL_TESTS_EMULATED)
// A command that needs more memory than the process may have says so, and where the limit may
// come from, instead of calling it a bug of ours.
TEST(Cli, OutOfMemoryIsSaidAsSuchNotAsAnInternalError) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cli-out-of-memory";
  fs::create_directories(dir);
  for (int f = 0; f < 4; ++f) {  // 32 000 behaviours, 8 MB: a check needs about 80 MB
    std::ofstream out(dir / ("f" + std::to_string(f) + ".xml"));
    out << "<behaviours>\n";
    for (int i = 0; i < 8000; ++i) {
      out << "<behaviour name=\"b" << f << "_" << i << "\"><reward value=\"1\"/><applicability><condition><ball "
          << "isFound=\"true\"><add value=\"0.9\"/></ball></condition></applicability><execute><goto within=\"50\">"
          << "<absolute_position x=\"1000\" y=\"760\" orientation=\"0\"/></goto></execute></behaviour>\n";
    }
    out << "</behaviours>\n";
  }
  // 40 MB of address space: a small set checks within it (the limit leaves room to start).
  const auto small = run_process({"/bin/sh", "-c", "ulimit -v 40000 && exec \"$0\" check \"$1\"", cli_path(), lib("racetrack")});
  EXPECT_EQ(small.status, 0) << small.err;
  const auto r = run_process({"/bin/sh", "-c", "ulimit -v 40000 && exec \"$0\" check \"$1\"", cli_path(), dir.string()});
  EXPECT_EQ(r.status, 70);
  EXPECT_EQ(r.err,
            "archangel: out of memory: the command needed more memory than this process may use (see ulimit -v, or the "
            "service's MemoryMax)\n");
  fs::remove_all(dir);
}
#endif

TEST(Cli, SimRunsAChallengeAndPrintsItsScore) {
  const auto r = cli({"sim", "--challenge", "racetrack", "--seconds", "40", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["challenge"], "racetrack");
  EXPECT_GE(j["laps"].get<int>(), 3);
  EXPECT_EQ(j["corner_cuts"].get<int>(), 0);
  const auto bad = cli({"sim", "--challenge", "rugby"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("no challenge 'rugby'; expected one of:"), std::string::npos) << bad.err;
  // A path is loaded as given, and what is wrong with it is said there (not "no challenge").
  const auto missing = cli({"sim", "--challenge", "/nonexistent/rugby.xml"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/nonexistent/rugby.xml: error: cannot open: No such file or directory"),
            std::string::npos)
      << missing.err;
  const auto device = cli({"sim", "--challenge", "/dev/null"});
  EXPECT_EQ(device.status, 1);
  EXPECT_NE(device.err.find("/dev/null: error: not a regular file"), std::string::npos) << device.err;
  const auto trace = cli({"sim", "--realtime", "--trace", "/tmp/x.csv"});
  EXPECT_EQ(trace.status, 2);
  EXPECT_NE(trace.err.find("--trace needs the lockstep run"), std::string::npos) << trace.err;
}

// A behaviour set that has warnings runs, and its warnings are said (as `check` says them) when it
// is loaded: by `sim --behaviours` here, by `run` and `replay --against` through the same loader.
TEST(Cli, ABehaviourSetsWarningsAreSaidWhenItIsLoaded) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-warn-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy(lib("goal_scoring"), dir);
  std::ofstream(dir / "spare.xml")
      << R"(<behaviour name="spare"><applicability value="1"/><execute><kick type="forward"/></execute></behaviour>)";
  const auto r = cli({"sim", "--challenge", "goal_scoring", "--seconds", "5", "--behaviours", dir.string(), "--json"});
  fs::remove_all(dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("spare.xml:1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: behaviour 'spare' is never referenced from a root (shooting) [unreferenced-behaviour]"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["challenge"], "goal_scoring");
}

// --progress says the score every 10 s of the run, a line each when stderr is no terminal.
TEST(Cli, SimProgressSaysTheScoreEveryTenSeconds) {
  const auto r = cli({"sim", "--challenge", "racetrack", "--seconds", "25", "--progress"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("[    10 s] racetrack: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[    20 s] racetrack: "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[    30 s]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no terminal: no rewriting";
}

TEST(Cli, SimRealtimeRunsTheRealThreadsForItsDuration) {
  const auto r = cli({"sim", "--realtime", "--challenge", "goal_scoring", "--seconds", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("goal scoring: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(seed 1, real time)"), std::string::npos) << r.out;
  // 2 s of 10 ms releases, every one accounted for in the statistics: run, or skipped after an
  // overrun (a loaded machine).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(control: (\d+) cycles of 10\.00 ms, .*\((\d+) releases skipped)")))
      << r.err;
  const int releases = std::stoi(m[1].str()) + std::stoi(m[2].str());
  EXPECT_GE(releases, 199) << r.err;
  EXPECT_LE(releases, 201) << r.err;
  EXPECT_NE(r.err.find("wake-up latency: min"), std::string::npos) << r.err;
  EXPECT_TRUE(r.err.rfind("machine: kernel ", 0) == 0 || r.err.find("\nmachine: kernel ") != std::string::npos)
      << "what they were measured on, on a line of its own: " << r.err;
  EXPECT_NE(r.err.find("robot striker:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("final stop written"), std::string::npos) << r.err;
}

// `sim --record`: the run's every control cycle, which the replay command it prints checks bit
// for bit; lockstep and real time alike.
TEST(Cli, SimRecordsItsRunAndTheReplayItSuggestsChecksIt) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-sim-rec-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const bool realtime : {false, true}) {
    const std::string rec = (dir / (realtime ? "realtime.rec" : "lockstep.rec")).string();
    std::vector<std::string> args{"sim", "--challenge", "goal_scoring", "--seconds", "3", "--record", rec};
    if (realtime) args.push_back("--realtime");
    const auto r = cli(args);
    ASSERT_EQ(r.status, 0) << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(recording: (\d+) cycles and (\d+) frames into (\S+); check )"
                                                       R"(it with: archangel (replay \S+ --config \S+)\n)")))
        << r.err;
    if (!realtime) {
      EXPECT_EQ(m[1].str(), "300") << "100 Hz for 3 s";
    }
    EXPECT_GT(std::stoi(m[1].str()), 250) << r.err;
    EXPECT_GT(std::stoi(m[2].str()), 60) << "30 Hz vision";
    EXPECT_EQ(m[3].str(), rec);
    std::vector<std::string> replay;
    std::istringstream words(m[4].str());
    for (std::string w; words >> w;) replay.push_back(w);
    const auto check = cli(replay);
    EXPECT_EQ(check.status, 0) << check.err << check.out;
    EXPECT_NE(check.out.find("the same as recorded in all " + m[1].str() + " cycles"), std::string::npos)
        << check.out;
  }
  // Of another behaviour set, the replay it suggests names the set too, and checks the run.
  const std::string other = (dir / "other-set.rec").string();
  const auto with_set = cli({"sim", "--challenge", "goal_scoring", "--seconds", "2", "--behaviours", lib("goal_scoring"),
                             "--record", other});
  ASSERT_EQ(with_set.status, 0) << with_set.err;
  std::smatch suggested;
  ASSERT_TRUE(std::regex_search(with_set.err, suggested,
                                std::regex(R"(check it with: archangel (replay \S+ --config \S+ --behaviours \S+)\n)")))
      << with_set.err;
  std::vector<std::string> replay_set;
  std::istringstream set_words(suggested[1].str());
  for (std::string w; set_words >> w;) replay_set.push_back(w);
  EXPECT_EQ(replay_set.back(), lib("goal_scoring"));
  const auto set_check = cli(replay_set);
  EXPECT_EQ(set_check.status, 0) << set_check.err << set_check.out;
  EXPECT_NE(set_check.out.find("the same as recorded in all 200 cycles"), std::string::npos) << set_check.out;
  // Into a directory: a new file per run, named for it.
  const fs::path runs = dir / "runs";
  fs::create_directories(runs);
  const auto into = cli({"sim", "--challenge", "passing", "--seconds", "1", "--record", runs.string()});
  ASSERT_EQ(into.status, 0) << into.err;
  std::smatch named;
  ASSERT_TRUE(std::regex_search(into.err, named, std::regex(R"(frames into (\S+/archangel-\d{8}-\d{6}-\d+\.rec);)")))
      << into.err;
  EXPECT_TRUE(fs::exists(named[1].str())) << named[1].str();
  EXPECT_EQ(std::distance(fs::directory_iterator(runs), fs::directory_iterator{}), 1);
  const auto bad = cli({"sim", "--challenge", "goal_scoring", "--seconds", "1", "--record", "/nonexistent/dir/x.rec"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("--record: cannot write recording /nonexistent/dir/x.rec"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

// A recording that cannot be written to its end (a full disk; here a file size limit, `ulimit -f`,
// which fails the write that passes it as a full disk does) ends whole at the last cycle the file
// holds: said with that cycle, exit 1 (it is shorter than the run), and its replay checks every
// cycle it holds. The process is not ended by SIGXFSZ.
TEST(Cli, ARecordingCutByAFullDiskEndsWholeAndReplays) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-sim-full-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string rec = (dir / "cut.rec").string();
  // 200 blocks: 100 KiB in the 512-byte blocks of dash (Debian's /bin/sh), 200 KiB in bash's; 20 s
  // of goal scoring is about 700 KiB.
  const auto r = run_process({"/bin/sh", "-c",
                              "ulimit -f 200 && exec " + cli_path() +
                                  " sim --challenge goal_scoring --seconds 20 --record " + rec});
  EXPECT_EQ(r.status, 1) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(recording: (\d+) cycles and \d+ frames into (\S+); stopped: )"
                                                     R"(cannot write recording (\S+): File too large: the )"
                                                     R"(recording ends, whole, with cycle (\d+)\n)")))
      << r.err;
  EXPECT_EQ(m[2].str(), rec);
  EXPECT_EQ(m[4].str(), m[1].str()) << "the cycles from 1, none missing";
  const int cycles = std::stoi(m[1].str());
  EXPECT_GT(cycles, 30) << r.err;
  EXPECT_LT(cycles, 2000) << "not all of the run's 2000";
  EXPECT_NE(r.out.find("goal scoring: "), std::string::npos) << "the run went on to its score: " << r.out;
  EXPECT_LE(fs::file_size(rec), 200U * 1024U);
  const auto check = cli({"replay", rec});
  EXPECT_EQ(check.status, 0) << check.err << check.out;
  EXPECT_NE(check.out.find("the same as recorded in all " + m[1].str() + " cycles"), std::string::npos) << check.out;
  EXPECT_EQ(check.err.find("truncated"), std::string::npos) << check.err;
  fs::remove_all(dir);
}

// `sim --serve`: an address that is not ADDRESS:PORT, the lockstep run's outputs and seeds, and
// --serve's options without it are usage errors; a commands port another program listens on (grSim itself) is said, exit 1, before the
// world runs.
TEST(Cli, TheServedSimulatorSaysWhatItCannotServe) {
  const auto bad = cli({"sim", "--serve", "--vision-to", "127.0.0.1"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--vision-to: '127.0.0.1' is not ADDRESS:PORT (e.g. 127.0.0.1:10020)"), std::string::npos)
      << bad.err;
  const auto recorded = cli({"sim", "--serve", "--record", "x.rec"});
  EXPECT_EQ(recorded.status, 2);
  EXPECT_NE(recorded.err.find("--serve runs the world only"), std::string::npos) << recorded.err;
  const auto seeds = cli({"sim", "--serve", "--seeds", "2"});
  EXPECT_EQ(seeds.status, 2);
  EXPECT_NE(seeds.err.find("--seeds runs lockstep without --realtime, --serve,"), std::string::npos) << seeds.err;
  const auto lockstep = cli({"sim", "--vision-to", "127.0.0.1:5", "--seconds", "1"});
  EXPECT_EQ(lockstep.status, 2) << "a --serve option without --serve: " << lockstep.err;
  EXPECT_NE(lockstep.err.find("--vision-to requires --serve"), std::string::npos) << lockstep.err;
  const test::UdpPeer other;  // another program on the port
  const std::string port = std::to_string(other.port());
  const auto taken = cli({"sim", "--serve", "--vision-to", "127.0.0.1:9", "--commands-port", port, "--seconds", "1"});
  EXPECT_EQ(taken.status, 1);
  EXPECT_NE(taken.err.find("archangel sim: --serve: UDP port " + port +
                           " is taken (grSim, or another served simulator, listens there)"),
            std::string::npos)
      << taken.err;
  EXPECT_EQ(taken.out, "") << "no world ran";
}

// Garbage on the served simulator's ports (another program's datagrams) is counted and, on the SSL
// simulation protocol's (its teams' and its control port), answered with an error; none of it is logged (protobuf logs a message that
// misses a required field when asked to), and the world runs on.
TEST(Cli, GarbageOnTheServedSimulatorsPortsIsCountedNotLogged) {
  // The ports: probed free (closed before the simulator binds them), the SSL pair consecutive.
  const std::uint16_t commands = test::UdpPeer().port();
  const std::uint16_t ssl = test::free_port_pair();
  const std::uint16_t control = test::UdpPeer().port();
  test::UdpPeer sender;
  // Field 1, empty: grSim's commands, or a RobotCommand, without their required fields.
  const std::string junk("\x0a\x00", 2);
  // Field 1 holding a teleported robot without its required id (an empty SimulatorControl would be a
  // SimulatorCommand that asks nothing).
  const std::string control_junk("\x0a\x02\x12\x00", 4);
  std::vector<test::WhileRunning> events;
  for (int k = 0; k < 20; ++k) {
    events.push_back({300 + 20 * k, [&](int) {
                        sender.send_to(commands, junk);
                        sender.send_to(ssl, junk);
                        sender.send_to(control, control_junk);
                      }});
  }
  const auto r = test::run_process({cli_path(), "sim", "--serve", "--vision-to", "127.0.0.1:9", "--commands-port",
                                    std::to_string(commands), "--ssl-port", std::to_string(ssl), "--control-port",
                                    std::to_string(control), "--seconds", "1.5"},
                                   events);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("libprotobuf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" 20 command datagrams (20 malformed), 0 robot commands taken"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("SSL simulation protocol: 20 datagrams (20 malformed), 20 answers sent; simulator control: 20 "
                       "datagrams (20 malformed), 0 teleports (0 refused), 20 answers sent"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("goal scoring: "), std::string::npos) << r.out;
}

// A disk that takes not even the header (`ulimit -f 0`): the file is removed, and the line at the end
// says nothing was kept, not that cycles went into a file that is gone. The run goes on to its score.
TEST(Cli, ARecordingWhoseHeaderTheDiskDoesNotTakeIsSaidAsNothingKept) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-sim-none-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string rec = (dir / "none.rec").string();
  const auto r = run_process({"/bin/sh", "-c",
                              "ulimit -f 0 && exec " + cli_path() +
                                  " sim --challenge goal_scoring --seconds 5 --record " + rec});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("archangel sim: recording: nothing kept; stopped: cannot write recording " + rec +
                       ": File too large: not even its header reached the file, which is removed\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find(" into "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("goal scoring: "), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(rec));
  fs::remove_all(dir);
}

// `replay` streams a recording: a run four times as long replays in about the memory of the short
// one (it held the whole file, and the frames and cycles parsed from it, before: about 2.7 times the
// file, some 40 MB more for the long run here). What a day's recording needs of the replaying machine.
TEST(Cli, AReplayHoldsOneRecordAtATimeNotTheRecording) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-replay-rss-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<long> rss;
  std::vector<std::uintmax_t> sizes;
  for (const char* seconds : {"60", "240"}) {
    const std::string rec = (dir / (std::string(seconds) + ".rec")).string();
    const auto made = cli({"sim", "--challenge", "goal_scoring", "--seconds", seconds, "--record", rec});
    ASSERT_EQ(made.status, 0) << made.err;
    sizes.push_back(fs::file_size(rec));
    for (const bool svg : {false, true}) {
      std::vector<std::string> args{"replay", rec};
      if (svg) {
        args.insert(args.end(), {"--svg", (dir / "run.svg").string()});
      }
      const auto r = cli(args);
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_NE(r.out.find("the same as recorded in all "), std::string::npos) << r.out;
      if (!svg) rss.push_back(r.max_rss_kb);
    }
    const auto info = cli({"replay", rec, "--info"});
    EXPECT_EQ(info.status, 0) << info.err;
    EXPECT_LT(info.max_rss_kb, rss.back() + 1024);
  }
  ASSERT_GT(sizes[1], 3 * sizes[0]) << "the long run's recording is some 15 MB larger";
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // their allocators keep freed memory
  EXPECT_LT(rss[1], rss[0] + 4 * 1024) << "peak resident kB of the replays of " << sizes[0] << " and " << sizes[1]
                                       << " bytes";
#endif
  // Cut short, and replayed with a set that decides otherwise before the cut: the damage is said
  // up front, the difference found, and the pass that stops there is not taken for a file changed
  // while it was read.
  const std::string cut = (dir / "60.rec").string();
  fs::resize_file(cut, sizes[0] - 100);
  const fs::path closer = dir / "closer";
  test::copy_edited(lib("goal_scoring"), closer, [](const std::string& name, std::string& text) {
    if (name == "kickForward.xml") text = test::replace_all(text, "<robot within=\"200\">", "<robot within=\"150\">");
  });
  for (const char* how : {"--behaviours", "--against"}) {
    const auto r = cli({"replay", cut, how, closer.string()});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("archangel replay: error: " + cut + ": byte "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("truncated: cycle record"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("changed while being replayed"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find(std::string(how) == "--against" ? "first difference at cycle" : "differs from the recording at"),
              std::string::npos)
        << r.out;
  }
  fs::remove_all(dir);
}

// A recording names its configuration: replay takes it when --config is not given, and says when
// it is given another. A lockstep run has no wall time, so the same command records the same bytes.
TEST(Cli, AReplayTakesTheRecordedConfigurationAndSaysWhenItIsGivenAnother) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-origin-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string a = (dir / "a.rec").string();
  const std::string b = (dir / "b.rec").string();
  for (const auto& rec : {a, b}) {
    const auto r = cli({"sim", "--challenge", "goal_scoring", "--seed", "4", "--seconds", "2", "--record", rec});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(test::read_text(a), test::read_text(b)) << "the same lockstep run, the same file";

  const std::string challenge = source_dir() + "/config/challenges/goal_scoring.xml";
  const auto same = cli({"replay", a});
  EXPECT_EQ(same.status, 0) << same.err << same.out;
  EXPECT_NE(same.err.find("configuration " + challenge + ", as the recording says"), std::string::npos) << same.err;
  EXPECT_NE(same.out.find("recorded by archangel sim --challenge goal_scoring --seed 4 --seconds 2 (archangel "),
            std::string::npos)
      << same.out;
  EXPECT_NE(same.out.find("the same as recorded in all 200 cycles"), std::string::npos) << same.out;
  EXPECT_EQ(same.err.find("note:"), std::string::npos) << same.err;
  // What it holds and where it comes from, without a configuration or a replay.
  const auto info = cli({"replay", a, "--info"});
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find(a + ": control cycles (version 3): 200 cycles (1 to 200, "), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("robots striker\n  behaviours: source hash "), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("  configuration: " + challenge + ", source hash "), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("  recorded by archangel sim --challenge goal_scoring --seed 4 --seconds 2"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("  whole: every record intact"), std::string::npos) << info.out;
  // Drawn as recorded, then replayed as ever.
  const std::string picture = (dir / "a.svg").string();
  const auto drawn = cli({"replay", a, "--svg", picture});
  EXPECT_EQ(drawn.status, 0) << drawn.err;
  EXPECT_NE(drawn.err.find("the recorded run's picture is in " + picture), std::string::npos) << drawn.err;
  EXPECT_NE(drawn.out.find("the same as recorded in all 200 cycles"), std::string::npos) << drawn.out;
  EXPECT_NE(test::read_text(picture).find("<title>" + a + ": 200 control cycles over 2.0 s; recorded by archangel sim"),
            std::string::npos);
  // A picture that cannot be written is said before any work, with why, and nothing is replayed.
  const std::string nowhere = (dir / "no-such-dir" / "a.svg").string();
  const auto unwritable = cli({"replay", a, "--svg", nowhere});
  EXPECT_EQ(unwritable.status, 1);
  EXPECT_NE(unwritable.err.find("--svg: cannot write " + nowhere + ": No such file or directory"), std::string::npos)
      << unwritable.err;
  EXPECT_EQ(unwritable.out, "") << "nothing replayed";

  // The challenge with one setting changed, in a file of its own.
  const std::string other = (dir / "other.xml").string();
  std::ofstream(other) << "<archangel><include file=\"" << challenge
                       << "\"/><task_manager hysteresis=\"0.5\"/></archangel>\n";
  const auto changed = cli({"replay", a, "--config", other, "--json"});
  EXPECT_NE(changed.err.find("note: " + a + " was recorded with the configuration " + challenge + " of source hash "),
            std::string::npos)
      << changed.err;
  EXPECT_NE(changed.err.find(other + " (with what it includes) has "), std::string::npos) << changed.err;
  EXPECT_EQ(changed.err.find("as the recording says"), std::string::npos) << "--config was given";
  const auto j = nlohmann::json::parse(changed.out);
  EXPECT_EQ(j["origin"]["configuration"], challenge);
  EXPECT_EQ(j["configuration"]["file"], other);
  EXPECT_NE(j["origin"]["configuration_hash"], j["configuration"]["source_hash"]);
  EXPECT_EQ(j["origin"]["behaviours"], j["behaviours"]) << "the behaviours are the same";
  EXPECT_TRUE(j["origin"]["started"].is_null()) << "a lockstep run has no wall time";

  // Recorded from a configuration that is gone: the default, said so.
  const std::string gone = (dir / "gone.xml").string();
  fs::copy_file(other, gone);
  const std::string c = (dir / "c.rec").string();
  ASSERT_EQ(cli({"sim", "--challenge", gone, "--seconds", "1", "--record", c}).status, 0);
  fs::remove(gone);
  const auto fallback = cli({"replay", c});
  EXPECT_NE(fallback.err.find("note: the recording's configuration " + gone + " is not here; replaying with "),
            std::string::npos)
      << fallback.err;
  fs::remove_all(dir);
}

// A behaviour author's check: a challenge over several seeds, and whether a changed set still
// meets its acceptance (exit 1 when it does not).
TEST(Cli, SimOverSeedsSaysWhetherTheChallengesAcceptanceIsMet) {
  const auto good = cli({"sim", "--challenge", "obstacle_run", "--seeds", "3", "--seed", "5"});
  EXPECT_EQ(good.status, 0) << good.err;
  for (const char* seed : {"seed 5: obstacle run: ", "seed 6: ", "seed 7: "}) {
    EXPECT_NE(good.out.find(seed), std::string::npos) << good.out;
  }
  EXPECT_NE(good.out.find("obstacle_run over 3 seeds (5 to 7): crossings min "), std::string::npos) << good.out;
  EXPECT_NE(good.out.find("acceptance (at least 6 crossings in 120 s, at most 1 obstacle touch per run on average): "
                          "met in all 3 seeds"),
            std::string::npos)
      << good.out;

  // The treasure hunt with its dwell shortened: every mark comes too early.
  const fs::path dir = fs::temp_directory_path() / ("archangel-seeds-" + std::to_string(::getpid()));
  test::copy_edited(test::library_dir() + "/treasure_hunt", dir, [](const std::string&, std::string& text) {
    text = test::replace_all(text, "minExecMicroSecs=\"5000000\"", "minExecMicroSecs=\"2000000\"");
  });
  std::vector<std::string> args{"sim", "--challenge", "treasure_hunt", "--seeds", "2", "--behaviours"};
  for (const char* f : {"treasureHunt.xml", "treasureHuntTurn.xml", "treasureHuntChase.xml"}) {
    args.push_back((dir / f).string());
  }
  const auto bad = cli(args);
  EXPECT_EQ(bad.status, 1) << bad.err << bad.out;
  EXPECT_NE(bad.out.find("NOT met\n  seed 1: 0 of 5 treasures marked after the dwell, 5 marked too early\n  seed 2: "),
            std::string::npos)
      << bad.out;
  args.emplace_back("--json");
  const auto as_json = cli(args);
  const auto j = nlohmann::json::parse(as_json.out);
  EXPECT_EQ(j["scores"].size(), 2U);
  EXPECT_EQ(j["scores"][1]["seed"], 2);
  EXPECT_TRUE(j["acceptance"]["judged"].get<bool>());
  EXPECT_FALSE(j["acceptance"]["met"].get<bool>());
  EXPECT_EQ(j["acceptance"]["shortfalls"].size(), 2U);
  fs::remove_all(dir);

  const auto shorter = cli({"sim", "--challenge", "passing", "--seeds", "2", "--seconds", "20"});
  EXPECT_EQ(shorter.status, 0) << shorter.err;
  EXPECT_NE(shorter.out.find("acceptance: not judged (the runs' time limit is not the challenge's 300 s)"),
            std::string::npos)
      << shorter.out;
  const auto shorter_json = cli({"sim", "--challenge", "passing", "--seeds", "2", "--seconds", "20", "--json"});
  const auto acceptance = nlohmann::json::parse(shorter_json.out)["acceptance"];
  EXPECT_FALSE(acceptance["judged"].get<bool>());
  EXPECT_EQ(acceptance["why"], "the runs' time limit is not the challenge's 300 s");
  EXPECT_EQ(cli({"sim", "--seeds", "2", "--record", "/tmp/x.rec"}).status, 2);
}

TEST(Cli, SimDrawsItsRunIntoAnSvgFile) {
  const std::string svg = (fs::temp_directory_path() / ("archangel-run-" + std::to_string(::getpid()) + ".svg")).string();
  const auto r = cli({"sim", "--challenge", "passing", "--seconds", "5", "--svg", svg});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("the run's picture is in " + svg), std::string::npos) << r.err;
  const std::string text = test::read_text(svg);
  EXPECT_TRUE(text.starts_with("<?xml")) << text.substr(0, 100);
  EXPECT_NE(text.find("<title>passing: "), std::string::npos);
  EXPECT_NE(text.find(">robot1 (blue): "), std::string::npos) << "both robots in the legend";
  EXPECT_NE(text.find(">robot2 (blue): "), std::string::npos);
  EXPECT_TRUE(text.ends_with("</svg>\n"));
  fs::remove(svg);
  EXPECT_EQ(cli({"sim", "--realtime", "--svg", svg}).status, 2);
  const auto bad = cli({"sim", "--svg", "/nonexistent/dir/x.svg", "--seconds", "1"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("cannot write /nonexistent/dir/x.svg"), std::string::npos) << bad.err;
}

TEST(Cli, SimRealtimeStopsEveryRobotOnSigterm) {
  const auto r = run_process({cli_path(), "sim", "--realtime", "--challenge", "passing", "--seconds", "60"}, {},
                             SIGTERM, 1500);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("SIGTERM: stopped every robot"), std::string::npos) << r.err;
  // Both robots of the passing drill were sent their stop before the process exited.
  std::size_t stops = 0;
  for (std::size_t at = r.err.find("final stop written"); at != std::string::npos;
       at = r.err.find("final stop written", at + 1)) {
    ++stops;
  }
  EXPECT_EQ(stops, 2u) << r.err;
  EXPECT_EQ(r.err.find("NOT written"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("passing: "), std::string::npos) << r.out;
}

// A lockstep run interrupted (Ctrl-C) ends at the next simulated second with the score so far
// and its recording whole (the replay checks every cycle in it); exit 128 + the signal.
TEST(Cli, SimLockstepStopsOnSigintWithTheScoreSoFarAndAWholeRecording) {
  const std::string rec = (fs::temp_directory_path() / ("archangel-sigint-" + std::to_string(::getpid()) + ".rec")).string();
  const auto r = run_process({cli_path(), "sim", "--challenge", "goal_scoring", "--seconds", "86400", "--json",
                              "--record", rec},
                             {}, SIGINT, 700);
  EXPECT_EQ(r.status, 128 + SIGINT) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["stopped"].get<bool>());
  const double seconds = j["seconds"].get<double>();
  EXPECT_GT(seconds, 0);
  EXPECT_LT(seconds, 86400);
  char said[128];
  std::snprintf(said, sizeof said, "archangel sim: SIGINT: stopped after %.0f of 86400 simulated seconds", seconds);
  EXPECT_NE(r.err.find(said), std::string::npos) << r.err;
  const auto replay = cli({"replay", rec, "--json"});
  EXPECT_EQ(replay.status, 0) << replay.err;
  const auto jr = nlohmann::json::parse(replay.out);
  EXPECT_TRUE(jr["same_as_recorded"].get<bool>()) << replay.out;
  EXPECT_EQ(jr["recorded_cycles"].get<std::uint64_t>(), j["cycles"].get<std::uint64_t>());
  fs::remove(rec);
  // Over seeds: the seeds run so far, not judged.
  const auto seeds = run_process({cli_path(), "sim", "--challenge", "goal_scoring", "--seeds", "3", "--seconds", "86400"},
                                 {}, SIGTERM, 700);
  EXPECT_EQ(seeds.status, 128 + SIGTERM) << seeds.err;
  EXPECT_NE(seeds.err.find("archangel sim: SIGTERM: stopped in seed 1, 1 of 3 seeds run; not judged"), std::string::npos)
      << seeds.err;
  EXPECT_NE(seeds.out.find("seed 1: goal scoring: "), std::string::npos) << seeds.out;
  EXPECT_EQ(seeds.out.find("acceptance"), std::string::npos) << seeds.out;
}

TEST(Cli, BenchLoopMeasuresTheControlLoopAndItsBaseline) {
  const auto r = cli({"bench-loop", "--period-us", "2000", "--seconds", "1", "--baseline", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["period_us"], 2000);
  // 1 s working and 1 s idle, half a second at a time, at 2 ms: about 1000 cycles in all.
  EXPECT_GT(j["cycles"].get<int>(), 800);
  EXPECT_GT(j["baseline"]["cycles"].get<int>(), 300);
  for (const char* k : {"min_ns", "p50_ns", "p99_ns", "p999_ns", "max_ns"}) {
    EXPECT_GT(j["wakeup"][k].get<double>(), 0) << k;
    EXPECT_GT(j["runtime"][k].get<double>(), 0) << k;
  }
  EXPECT_LE(j["wakeup"]["p50_ns"].get<double>(), j["wakeup"]["p99_ns"].get<double>());
  EXPECT_GT(j["p99_ratio_to_baseline"].get<double>(), 0);
  EXPECT_EQ(j["behaviours"], "shipped");
  // What it was measured on, read from this machine (rt's Machine tests judge other machines).
  utsname u{};
  ASSERT_EQ(::uname(&u), 0);
  EXPECT_EQ(j["machine"]["kernel"], u.release);
  std::string mask;  // where new interrupts go, a hex mask: 3 is CPUs 0-1
  std::getline(std::ifstream("/proc/irq/default_smp_affinity"), mask);
  if (mask == "3") {
    EXPECT_EQ(j["machine"]["interrupts_on_cpus"], "0-1") << j["machine"];
  }
  EXPECT_EQ(j["machine"]["preempt_rt"].get<bool>(), std::string(u.version).find("PREEMPT_RT") != std::string::npos);
  EXPECT_EQ(j["machine"]["unlike_a_control_pc"][j["machine"]["preempt_rt"].get<bool>() ? 0 : 1],
            "the control thread on no CPU of its own (--cpu)")
      << j["machine"];
  const auto shown = cli({"bench-loop", "--period-us", "2000", "--seconds", "0.2", "--cpu", "0"});
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_EQ(shown.out.rfind(std::string("machine: kernel ") + u.release, 0), 0U) << shown.out;
  std::string isolated;  // none on a machine set up as docs/deployment.md says (it isolates CPU 1)
  std::getline(std::ifstream("/sys/devices/system/cpu/isolated"), isolated);
  if (isolated.empty()) {
    EXPECT_NE(shown.out.find("cpu 0 not isolated (isolcpus=0)"), std::string::npos) << shown.out;
  }
  const auto bad = cli({"bench-loop", "--period-us", "10"});
  EXPECT_EQ(bad.status, 2);

  // A behaviour author's set instead of the shipped one (on the frames it makes the challenge
  // produce); one that does not load is said, and nothing runs.
  const fs::path dir = fs::temp_directory_path() / ("archangel-bench-set-" + std::to_string(::getpid()));
  copy_edited(library_dir() + "/goal_scoring", dir / "mine", [](const std::string& name, std::string& text) {
    if (name == "kickForward.xml") text = replace_all(text, "<robot within=\"200\">", "<robot within=\"150\">");
  });
  const auto mine = cli({"bench-loop", "--seconds", "0.5", "--json", "--behaviours", (dir / "mine").string()});
  ASSERT_EQ(mine.status, 0) << mine.err;
  const auto jm = nlohmann::json::parse(mine.out);
  EXPECT_EQ(jm["behaviours"], nlohmann::json::array({(dir / "mine").string()}));
  EXPECT_NE(jm["behaviours_hash"], j["behaviours_hash"]) << "the edited set ran, not the shipped one";
  EXPECT_GT(jm["cycles"].get<int>(), 300);
  copy_edited(library_dir() + "/goal_scoring", dir / "broken", [](const std::string& name, std::string& text) {
    if (name == "kickForward.xml") text = replace_all(text, "<robot within=\"200\">", "<robot within=\"far\">");
  });
  const auto broken = cli({"bench-loop", "--seconds", "0.5", "--behaviours", (dir / "broken").string()});
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.err.find("kickForward.xml:"), std::string::npos) << broken.err;
  EXPECT_EQ(broken.out, "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace archangel::test
