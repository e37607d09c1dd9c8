// Closed-loop acceptance of the five thesis challenges in the lockstep simulator (20 seeds each),
// determinism of the command stream, and the thesis's behaviour changes as tests that the XML
// change has its documented effect (each against the behaviour with that change undone).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/portable_math.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/drivers/sim/svg.hpp>

#include "test_paths.hpp"
#include "text_files.hpp"

namespace archangel::drivers::sim {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  config::SystemConfig cfg;
  behaviours::Table table;
};

using test::read_text;
using test::replace_all;

// The challenge's configuration, with its behaviour files (optionally replaced by in-memory
// versions: file name -> new text).
Loaded load(const std::string& challenge, const std::map<std::string, std::string>& replace = {}) {
  config::Diagnostics diags;
  auto cfg = config::load_config(test::source_dir() + "/config/challenges/" + challenge + ".xml", diags);
  if (!cfg) throw std::runtime_error("challenge " + challenge + " does not load");
  std::vector<behaviours::SourceText> sources;
  for (const auto& p : cfg->behaviour_paths) {
    std::vector<std::string> files;
    if (fs::is_regular_file(p)) files.push_back(p);  // a path names a file or a directory
    for (const auto& e : fs::is_directory(p) ? fs::recursive_directory_iterator(p) : fs::recursive_directory_iterator()) {
      if (e.path().extension() == ".xml") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const auto name = fs::path(f).filename().string();
      const auto it = replace.find(name);
      sources.push_back({f, it == replace.end() ? read_text(f) : it->second});
    }
  }
  auto table = behaviours::compile(behaviours::parse_behaviour_set(sources, diags), diags);
  if (!table) {
    std::string text;
    for (const auto& d : diags.sorted()) text += config::format_gcc(d) + "\n";
    throw std::runtime_error("behaviours of " + challenge + " do not compile:\n" + text);
  }
  return {*cfg, *table};
}

Score run(const Loaded& l, std::uint64_t seed, RunOptions options = {}) {
  config::SystemConfig cfg = l.cfg;
  cfg.simulation.seed = seed;
  return run_challenge(cfg, l.table, options);
}

constexpr int kSeeds = 20;

std::string library_file(const std::string& rel) { return read_text(test::library_dir() + "/" + rel); }


// ---- acceptance (thresholds from the engine issue) ----

TEST(ChallengeAcceptance, RacetrackThreeLapsIn120sWithoutCornerCuts) {
  const auto l = load("racetrack");
  for (int s = 1; s <= kSeeds; ++s) {
    const auto score = run(l, s);
    EXPECT_GE(score.laps, 3u) << "seed " << s << ": " << score.summary();
    EXPECT_EQ(score.corner_cuts, 0u) << "seed " << s << ": " << score.summary();
  }
}

TEST(ChallengeAcceptance, TreasureHuntAllFiveMarkedEachAfterFiveSecondsWithin180s) {
  for (const char* c : {"treasure_hunt", "treasure_hunt_tank"}) {
    const auto l = load(c);
    for (int s = 1; s <= kSeeds; ++s) {
      const auto score = run(l, s);
      EXPECT_EQ(score.treasures, 5u) << c << " seed " << s;
      EXPECT_EQ(score.marked_after_dwell, 5u) << c << " seed " << s << ": " << score.summary();
      EXPECT_EQ(score.premature_marks, 0u) << c << " seed " << s << ": " << score.summary();
      EXPECT_GE(score.all_marked_at, 0.0) << c << " seed " << s;
      EXPECT_LE(score.all_marked_at, 180.0) << c << " seed " << s;
    }
  }
}

TEST(ChallengeAcceptance, ObstacleRunSixCrossingsIn120sWithAtMostOneTouchOnAverage) {
  const auto l = load("obstacle_run");
  double touches = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const auto score = run(l, s);
    EXPECT_GE(score.crossings, 6u) << "seed " << s << ": " << score.summary();
    touches += score.touches;
  }
  EXPECT_LE(touches / kSeeds, 1.0);
}

TEST(ChallengeAcceptance, GoalScoringFiveGoalsIn300sAndThreePastAStaticKeeper) {
  const auto open = load("goal_scoring");
  const auto keeper = load("goal_scoring_keeper");
  for (int s = 1; s <= kSeeds; ++s) {
    const auto a = run(open, s);
    EXPECT_GE(a.goals, 5u) << "seed " << s << ": " << a.summary();
    const auto b = run(keeper, s);
    EXPECT_GE(b.goals, 3u) << "keeper, seed " << s << ": " << b.summary();
  }
}

// The goal-scoring set on the kind config/control-pc.xml drives in grSim (goal_scoring_ssl):
// SSL-style robots with a kicker (config/defaults.xml, "ssl"). Its kickForward kicks from a state
// that drives nowhere, as the thesis's Lego robots kicked by driving; a kicker fires only with the
// ball at it, so until the command generator drove such a robot onto the ball it stood beside the
// ball (0 goals in 300 s on every seed).
TEST(ChallengeAcceptance, GoalScoringFiveGoalsIn300sWithKickerRobotsToo) {
  const auto l = load("goal_scoring_ssl");
  ASSERT_EQ(l.cfg.robots.size(), 1U);
  ASSERT_NE(l.cfg.kind(l.cfg.robots[0].kind), nullptr);
  ASSERT_TRUE(l.cfg.kind(l.cfg.robots[0].kind)->kicker);
  std::uint32_t own_goals = 0;
  for (int s = 1; s <= kSeeds; ++s) {
    const auto score = run(l, s);
    EXPECT_GE(score.goals, 5u) << "seed " << s << ": " << score.summary();
    own_goals += score.own_goals;
  }
  // A kicker kicks along its heading: the kind's facing tolerance keeps it on the line through the
  // ball (config/defaults.xml). At the Lego kind's 30 degrees the shots past the post came back
  // into our own goal, 45 times over these seeds; 5 at the shipped 8.
  EXPECT_LE(own_goals, static_cast<std::uint32_t>(kSeeds) / 2) << "own goals over " << kSeeds << " seeds";
}

TEST(ChallengeAcceptance, PassingSixPassesIn300s) {
  const auto l = load("passing");
  for (int s = 1; s <= kSeeds; ++s) {
    const auto score = run(l, s);
    EXPECT_GE(score.passes, 6u) << "seed " << s << ": " << score.summary();
  }
}

// What `archangel sim --seeds` says of a set of runs: each seed that falls short, and why, in one
// line; the runs together where the rule is an average; nothing when a run had another time limit.
TEST(AcceptanceVerdict, SaysWhichSeedsFallShortAndWhy) {
  const auto scores_of = [](const char* challenge, double seconds, std::vector<Score> v) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i].challenge = challenge;
      v[i].seed = i + 1;
      v[i].seconds = seconds;
    }
    return v;
  };
  config::ChallengeConfig ch;
  ch.kind = config::ChallengeKind::racetrack;
  ch.seconds = 120;
  Score good;
  good.laps = 3;
  Score cut = good;
  cut.laps = 2;
  cut.corner_cuts = 1;
  auto v = judge(ch, scores_of("racetrack", 120, {good, cut, good}));
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "at least 3 laps in 120 s without a corner cut");
  EXPECT_FALSE(v->met());
  EXPECT_EQ(v->shortfalls, std::vector<std::string>{"seed 2: 2 laps, 1 corner cut"});
  EXPECT_TRUE(judge(ch, scores_of("racetrack", 120, {good, good}))->met());
  EXPECT_FALSE(judge(ch, scores_of("racetrack", 60, {good}))) << "another time limit: not judged";
  EXPECT_FALSE(judge(ch, {}));

  ch.kind = config::ChallengeKind::treasure_hunt;
  ch.seconds = 180;
  Score found;
  found.treasures = 5;
  found.marked_after_dwell = 5;
  Score early = found;
  early.marked_after_dwell = 3;
  early.premature_marks = 2;
  v = judge(ch, scores_of("treasure_hunt", 180, {found, early}));
  EXPECT_EQ(v->shortfalls,
            std::vector<std::string>{"seed 2: 3 of 5 treasures marked after the dwell, 2 marked too early"});
  EXPECT_FALSE(judge(ch, scores_of("treasure_hunt", 180, {Score{}}))->met()) << "a scenario without treasures";

  ch.kind = config::ChallengeKind::obstacle_run;
  ch.seconds = 120;
  Score run6;
  run6.crossings = 6;
  run6.touches = 1;
  Score touchy = run6;
  touchy.touches = 2;
  EXPECT_TRUE(judge(ch, scores_of("obstacle_run", 120, {run6, run6}))->met()) << "1 touch per run on average";
  v = judge(ch, scores_of("obstacle_run", 120, {run6, touchy}));
  EXPECT_EQ(v->shortfalls, std::vector<std::string>{"1.50 obstacle touches per run on average"});

  ch.kind = config::ChallengeKind::goal_scoring;
  ch.seconds = 300;
  Score four;
  four.goals = 4;
  EXPECT_EQ(judge(ch, scores_of("goal_scoring", 300, {four}))->shortfalls,
            std::vector<std::string>{"seed 1: 4 goals"});
  ch.static_robots.emplace_back();
  v = judge(ch, scores_of("goal_scoring", 300, {four}));
  EXPECT_TRUE(v->met()) << "3 goals past a static goalkeeper";
  EXPECT_EQ(v->rule, "at least 3 goals in 300 s past the static goalkeeper");

  ch.kind = config::ChallengeKind::passing;
  Score five;
  five.passes = 5;
  EXPECT_EQ(judge(ch, scores_of("passing", 300, {five}))->shortfalls, std::vector<std::string>{"seed 1: 5 passes"});
}

// `archangel sim --svg`: a well-formed picture of the run: the robot's path in stretches named by
// the behaviour (and state) that drove them, the ball's path, what the behaviours drew.
TEST(RunPicture, DrawsThePathsByBehaviourAndWhatTheBehavioursDrew) {
  const auto l = load("racetrack");
  SvgPlot plot(l.cfg, l.table);
  RunOptions options;
  options.seconds = 20;
  options.on_cycle = [&](double t, const shm::WorldFrame&, const rt::Controller& c, const Simulator& w) {
    plot.cycle(t, c, w);
  };
  const auto score = run(l, 2, options);
  const std::string svg = plot.finish(score.summary() + " (seed 2)");
  config::Diagnostics d;
  const auto doc = config::parse_xml(svg, d.add_file("run.svg"), d);
  ASSERT_TRUE(doc) << (d.sorted().empty() ? std::string() : config::format_gcc(d.sorted().front()));
  EXPECT_EQ(doc->root().name, "svg");
  std::size_t polylines = 0;
  std::size_t primitives = 0;
  std::vector<std::string> texts;
  for (const auto& e : doc->elements) {
    if (e.name == "text") texts.push_back(e.text);
    if (e.name == "polyline") {
      ++polylines;
      // Every point on the field (with the goals' depth), in mm.
      std::istringstream points(std::string(e.attribute("points")->value));
      float x = 0;
      float y = 0;
      char comma = 0;
      while (points >> x >> comma >> y) {
        EXPECT_GE(x, -200.0F);
        EXPECT_LE(x, l.cfg.field.length + 200);
        EXPECT_GE(y, 0.0F);
        EXPECT_LE(y, l.cfg.field.width);
      }
    }
    if (e.name == "rect" && e.attribute("stroke-dasharray") != nullptr) ++primitives;
  }
  EXPECT_GE(polylines, 3U) << "the ball's path and the robot's in stretches of its states";
  EXPECT_GE(primitives, 1U) << "the racetrack's behaviours draw their gates";
  ASSERT_FALSE(texts.empty());
  EXPECT_EQ(texts.front(), score.summary() + " (seed 2)");
  EXPECT_TRUE(std::any_of(texts.begin(), texts.end(), [](const std::string& t) { return t.starts_with("raceTrack / "); }))
      << "a stretch named by behaviour and state";
}

// `archangel replay FILE --svg`: a recording of the same run, drawn from what vision saw and what
// was recorded to run, names the same behaviours in the same order, and the same robots.
TEST(RunPicture, ARecordingIsDrawnAsItWasRecorded) {
  const auto l = load("passing");
  const std::string path = (fs::temp_directory_path() / ("archangel-picture-" + std::to_string(::getpid()) + ".rec")).string();
  std::vector<std::string> names;
  for (const auto& r : l.cfg.robots) names.push_back(r.name);
  SvgPlot truth(l.cfg, l.table);
  {
    RecordingWriter writer(path, names, RecordingOrigin::of(l.cfg, l.table, "challenge_test"));
    RunOptions options;
    options.seconds = 20;
    options.record = &writer;
    options.on_cycle = [&](double t, const shm::WorldFrame&, const rt::Controller& c, const Simulator& w) {
      truth.cycle(t, c, w);
    };
    (void)run(l, 1, options);
    ASSERT_TRUE(writer.close()) << writer.error();
  }
  SvgPlot recorded(l.cfg, l.table);
  {
    RecordingReader reader(path);
    recorded.recording(reader);
    EXPECT_EQ(reader.error(), "");
    EXPECT_GT(reader.records(), 0U);
  }
  fs::remove(path);
  const auto texts_and_paths = [](const std::string& svg) {
    config::Diagnostics d;
    const auto doc = config::parse_xml(svg, d.add_file("run.svg"), d);
    EXPECT_TRUE(doc);
    std::vector<std::string> texts;
    std::size_t polylines = 0;
    if (doc) {
      for (const auto& e : doc->elements) {
        if (e.name == "text") texts.push_back(e.text);
        if (e.name == "polyline") ++polylines;
      }
    }
    return std::make_pair(texts, polylines);
  };
  const auto [truth_texts, truth_lines] = texts_and_paths(truth.finish("truth"));
  const auto [rec_texts, rec_lines] = texts_and_paths(recorded.finish("recorded"));
  ASSERT_GE(truth_texts.size(), 4U);
  EXPECT_EQ(std::vector<std::string>(rec_texts.begin() + 1, rec_texts.end()),
            std::vector<std::string>(truth_texts.begin() + 1, truth_texts.end()))
      << "the same behaviours, in the same order, and the same robots";
  EXPECT_GE(rec_lines, 3U);
  EXPECT_GE(truth_lines, 3U);
}

// `archangel replay FILE --svg` on world frames (`archangel record`): the replay's decisions drawn
// on what vision saw. Over the frames of a simulated run the robot's path is the frames' (not the
// simulator's truth), and its stretches are named by the behaviours the replay ran.
TEST(RunPicture, WorldFramesAreDrawnAsTheReplayDecidesOnThem) {
  const auto l = load("goal_scoring");
  Recording rec;
  rec.version = kRecordingVersion;
  RunOptions options;
  options.seconds = 20;
  options.on_cycle = [&](double, const shm::WorldFrame& f, const rt::Controller&, const Simulator&) {
    if (rec.frames.empty() || rec.frames.back().frame_number != f.frame_number) rec.frames.push_back(f);
  };
  (void)run(l, 3, options);
  ASSERT_GT(rec.frames.size(), 500U) << "60 Hz for 20 s";
  SvgPlot plot(l.cfg, l.table);
  std::vector<std::string> ran;  // the leaf behaviours the replay ran, in order of appearance
  std::uint64_t cycles = 0;
  const auto r = replay(l.cfg, l.table, rec, [&](const CycleInput& in, const rt::Controller& c) {
    ++cycles;
    plot.replayed(static_cast<double>(in.now_ns - rec.frames.front().capture_time_ns) * 1e-9, c, in.frame);
    const auto& d = c.robot(0).decision;
    if (c.robot(0).stopped != 0 || d.path_length == 0) return;
    std::string leaf(l.table.behaviour_name(d.path[d.path_length - 1U]));
    if (d.state[d.path_length - 1U] != behaviours::kNoIndex) {
      leaf += " / " + std::string(l.table.state_name(d.state[d.path_length - 1U]));
    }
    if (std::find(ran.begin(), ran.end(), leaf) == ran.end()) ran.push_back(leaf);
  });
  EXPECT_EQ(cycles, rec.frames.size()) << "one call for each replayed cycle";
  EXPECT_EQ(r.frames, rec.frames.size());
  EXPECT_EQ(r.hash, replay(l.cfg, l.table, rec).hash) << "watching the replay does not change it";
  const std::string svg = plot.finish("frames");
  config::Diagnostics d;
  const auto doc = config::parse_xml(svg, d.add_file("run.svg"), d);
  ASSERT_TRUE(doc);
  std::vector<std::string> texts;
  std::vector<std::string> robot_points;  // the points of the robot's stretches
  for (const auto& e : doc->elements) {
    if (e.name == "text") texts.push_back(e.text);
    const auto* width = e.attribute("stroke-width");
    if (e.name == "polyline" && width != nullptr && width->value == "14") {  // a robot's, not the ball's
      robot_points.emplace_back(e.attribute("points")->value);
    }
  }
  ASSERT_GE(ran.size(), 2U);
  for (const auto& leaf : ran) {
    EXPECT_NE(std::find(texts.begin(), texts.end(), leaf), texts.end()) << leaf << " is in the legend";
  }
  // The first point drawn is where vision first saw the robot.
  const auto first_seen = std::find_if(rec.frames.begin(), rec.frames.end(), [](const shm::WorldFrame& f) {
    return f.blue[0].found != 0;
  });
  ASSERT_NE(first_seen, rec.frames.end());
  char first[64];
  std::snprintf(first, sizeof first, "%.0f,%.0f", static_cast<double>(first_seen->blue[0].x),
                static_cast<double>(first_seen->blue[0].y));
  ASSERT_FALSE(robot_points.empty());
  EXPECT_TRUE(std::any_of(robot_points.begin(), robot_points.end(),
                          [&](const std::string& p) { return p.starts_with(first); }))
      << first;
}

// docs/authoring.md's example as written there: kicking only within 150 mm of the ball instead of
// 200 mm, the goal scoring set scores no goal (the shipped one 47 at seed 1), and over a recording
// of the shipped set's first 60 s the first cycle decided otherwise is cycle 108, where the shipped
// set kicks (kickForward applicability 0.45) and the changed one does not (0).
TEST(AuthoringGuide, TheExampleChangeDoesWhatTheGuideSays) {
  const auto shipped = load("goal_scoring");
  const auto changed = load("goal_scoring", {{"kickForward.xml", replace_all(library_file("goal_scoring/kickForward.xml"),
                                                                             "<robot within=\"200\">",
                                                                             "<robot within=\"150\">")}});
  EXPECT_EQ(run(shipped, 1).goals, 47U);
  EXPECT_EQ(run(changed, 1).goals, 0U);

  const std::string path = (fs::temp_directory_path() / ("archangel-guide-" + std::to_string(::getpid()) + ".rec")).string();
  {
    RecordingWriter writer(path, {"striker"}, RecordingOrigin::of(shipped.cfg, shipped.table, "challenge_test"));
    RunOptions options;
    options.seconds = 60;
    options.record = &writer;
    (void)run(shipped, 1, options);
    ASSERT_TRUE(writer.close()) << writer.error();
  }
  const Recording rec = read_recording(path);
  ASSERT_EQ(rec.error, "");
  const ReplayDifference d = first_difference(shipped.cfg, shipped.table, changed.table, cycle_inputs(rec));
  ASSERT_TRUE(d.differs);
  ASSERT_LT(d.cycle, rec.cycles.size());
  EXPECT_EQ(rec.cycles[d.cycle].header.cycle, 108U);
  {
    RecordingReader reader(path);  // streamed, as `replay --against` reads it: the same cycle
    const ReplayDifference streamed = first_difference(shipped.cfg, shipped.table, changed.table, reader);
    EXPECT_TRUE(streamed.differs);
    EXPECT_EQ(streamed.cycle, d.cycle);
    EXPECT_EQ(streamed.recorded_cycle, 108U);
    EXPECT_EQ(streamed.robot, d.robot);
    EXPECT_EQ(streamed.a.path, d.a.path);
    EXPECT_EQ(streamed.b.path, d.b.path);
  }
  fs::remove(path);
  const auto kick = [](const DecisionView& v) {
    for (const auto& c : v.candidates) {
      if (c.behaviour == "kickForward") return c.applicability;
    }
    return -1.0F;
  };
  EXPECT_FLOAT_EQ(kick(d.a), 0.45F);
  EXPECT_FLOAT_EQ(kick(d.b), 0.0F);
  ASSERT_FALSE(d.a.path.empty());
  EXPECT_EQ(d.a.path.back().substr(0, 11), "kickForward");
}

TEST(ChallengeAcceptance, HoldsAtSixtyFramesPerSecondToo) {
  RunOptions fast;
  fast.vision_hz = 60;
  for (int s = 1; s <= 3; ++s) {
    EXPECT_GE(run(load("racetrack"), s, fast).laps, 3u);
    EXPECT_EQ(run(load("treasure_hunt"), s, fast).marked_after_dwell, 5u);
    EXPECT_GE(run(load("obstacle_run"), s, fast).crossings, 6u);
    EXPECT_GE(run(load("goal_scoring"), s, fast).goals, 5u);
    EXPECT_GE(run(load("passing"), s, fast).passes, 6u);
  }
}

// Four overhead cameras in a grid, as SSL-Vision and grSim see a field, their calibrations 30 mm
// apart (per axis, standard deviation): every robot and the ball are seen twice or four times
// near the middle lines, and each camera's views are off the others' by a few cm. Synchronised
// (as grSim's), or each camera capturing `skew_us` after the one before (as ssl-vision's may).
Loaded four_cameras(Loaded l, float calibration_mm, bool align, std::uint32_t skew_us = 0) {
  l.cfg.simulation.cameras = 4;
  l.cfg.simulation.camera_calibration_mm = calibration_mm;
  l.cfg.simulation.camera_skew_us = skew_us;
  l.cfg.perception.align_cameras = align;
  return l;
}

TEST(ChallengeAcceptance, HoldsWithFourOverlappingCamerasWhoseCalibrationsDisagree) {
  for (const std::uint32_t skew : {0U, 4000U}) {
    for (int s = 1; s <= 3; ++s) {
      const auto cams = [&](const char* challenge) { return four_cameras(load(challenge), 30, true, skew); };
      EXPECT_GE(run(cams("racetrack"), s).laps, 3u) << skew;
      EXPECT_EQ(run(cams("racetrack"), s).corner_cuts, 0u) << skew;
      EXPECT_EQ(run(cams("treasure_hunt"), s).marked_after_dwell, 5u) << skew;
      EXPECT_GE(run(cams("obstacle_run"), s).crossings, 6u) << skew;
      EXPECT_GE(run(cams("goal_scoring"), s).goals, 5u) << skew;
      EXPECT_GE(run(cams("goal_scoring_keeper"), s).goals, 3u) << skew;
      EXPECT_GE(run(cams("passing"), s).passes, 6u) << skew;
    }
  }
}

// The cameras' offsets learnt by the perceptual filter (<perception align_cameras>): without
// them, a robot or the ball crossing from one camera's part of the field to another's steps by
// the cameras' disagreement, and its velocity with it. Passing suffers most (measured over 15
// seeds: 398 passes unaligned against 539 aligned, and 540 with cameras that agree).
TEST(ChallengeAcceptance, CamerasThatDisagreeAreAlignedByTheFilter) {
  std::uint32_t agree = 0;
  std::uint32_t aligned = 0;
  std::uint32_t unaligned = 0;
  for (int s = 1; s <= 8; ++s) {
    agree += run(four_cameras(load("passing"), 0, true), s).passes;
    aligned += run(four_cameras(load("passing"), 30, true), s).passes;
    unaligned += run(four_cameras(load("passing"), 30, false), s).passes;
  }
  EXPECT_GE(aligned * 10, agree * 9) << "aligned " << aligned << ", cameras that agree " << agree;
  EXPECT_GT(aligned * 10, unaligned * 12) << "aligned " << aligned << ", unaligned " << unaligned;
}

// ---- determinism ----

TEST(ChallengeDeterminism, SameSeedSameCommandStreamBitForBit) {
  for (const char* c : {"goal_scoring", "passing", "obstacle_run"}) {
    const auto l = load(c);
    RunOptions shortened;
    shortened.seconds = 60;
    const auto a = run(l, 7, shortened);
    const auto b = run(l, 7, shortened);
    EXPECT_EQ(a.command_hash, b.command_hash) << c;
    EXPECT_EQ(a.events, b.events) << c;
    EXPECT_EQ(a.cycles, 6000u) << c;
    const auto other = run(l, 8, shortened);
    EXPECT_NE(a.command_hash, other.command_hash) << c;
  }
}

// The decisions themselves, pinned: every challenge's command stream (a hash of every command of
// every cycle) for two seeds, against tests/drivers/golden/command_streams.txt. A change that
// alters any decision anywhere (an engine optimisation that is not exact, a motion tweak, a
// compiler flag) fails here even when the scores hold. After an intended change, regenerate with
// ARCHANGEL_UPDATE_GOLDEN=1 and review the diff (the scores beside the hashes say what it did).
// The ctest ChallengeDeterminism.WithLibmOneUlpOff runs this under tests/support/perturbed_libm.cpp,
// which moves every result of libm's sin, cos, log, hypot, ... one ulp: the streams must hold there
// too, so nothing on the way from a seed to the commands may use them (a CPU's or a libm build's
// last bit would then decide).
TEST(ChallengeDeterminism, EveryChallengeCommandsAsItsGoldenRecordSays) {
  if (std::getenv("ARCHANGEL_EXPECT_PERTURBED_LIBM") != nullptr) {  // else that would prove nothing
    volatile double x = 0.5;  // not folded by the compiler: libm is called
    volatile float y = 0.5F;
    ASSERT_NE(std::sin(x), behaviours::portable::sin(0.5)) << "libm is not one ulp off: the preload is not there";
    ASSERT_NE(std::cos(y), behaviours::portable::cos(0.5F));
    ASSERT_NE(std::log(x), behaviours::portable::log(0.5));
  }
  std::ostringstream got;
  got << "# challenge seed seconds cycles command_hash headline (tests/drivers/challenge_test.cpp)\n";
  for (const char* c : {"racetrack", "treasure_hunt", "treasure_hunt_tank", "obstacle_run", "goal_scoring",
                        "goal_scoring_keeper", "goal_scoring_ssl", "passing"}) {
    const auto l = load(c);
    for (const std::uint64_t seed : {1U, 2U}) {
      RunOptions options;
      options.seconds = 60;
      const Score score = run(l, seed, options);
      got << c << " " << seed << " " << options.seconds << " " << score.cycles << " "
          << behaviours::hex64(score.command_hash) << " "
          << score.headline() << "\n";
    }
  }
  const std::string expected = test::source_dir() + "/tests/drivers/golden/command_streams.txt";
  if (std::getenv("ARCHANGEL_UPDATE_GOLDEN") != nullptr) {
    fs::create_directories(fs::path(expected).parent_path());
    std::ofstream(expected, std::ios::binary) << got.str();
  }
  ASSERT_TRUE(fs::exists(expected)) << "no golden file " << expected;
  EXPECT_EQ(got.str(), read_text(expected)) << "a decision changed: if that is intended, regenerate with "
                                          "ARCHANGEL_UPDATE_GOLDEN=1 and review the diff";
}

// A lockstep run's flight recorder (`archangel sim --record`): every cycle of every robot, which
// replay reproduces bit for bit; a run with another behaviour set is named as such and found out.
TEST(ChallengeDeterminism, ALockstepRunRecordsEveryCycleAndReplayReproducesIt) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-sim-record-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* c : {"treasure_hunt", "passing"}) {
    const auto l = load(c);
    const std::string path = (dir / (std::string(c) + ".rec")).string();
    std::vector<std::string> names;
    for (const auto& r : l.cfg.robots) names.push_back(r.name);
    Score score;
    {
      RecordingWriter writer(path, names, RecordingOrigin::of(l.cfg, l.table, "challenge_test"));
      RunOptions options;
      options.seconds = 40;
      options.record = &writer;
      score = run(l, 3, options);
      ASSERT_TRUE(writer.close()) << writer.error();
      EXPECT_EQ(writer.cycles(), score.cycles) << c;
      EXPECT_EQ(writer.missing_cycles(), 0U) << c;
    }
    const Recording rec = read_recording(path);
    ASSERT_EQ(rec.error, "") << c;
    EXPECT_EQ(rec.robots, names) << c;
    EXPECT_EQ(rec.origin.behaviours_hash, l.table.source_hash) << c;
    EXPECT_EQ(rec.origin.configuration_hash, l.cfg.source_hash) << c;
    ASSERT_EQ(rec.cycles.size(), 4000U) << c << ": 100 Hz for 40 s";
    EXPECT_GT(rec.frames.size(), 1000U) << c << ": 30 Hz vision, each frame once";
    EXPECT_LT(rec.frames.size(), 1300U) << c;
    const ReplayResult r = replay(l.cfg, l.table, rec);
    EXPECT_FALSE(r.mismatch) << c << ": cycle " << r.first_mismatch.cycle << " robot " << r.first_mismatch.robot
                             << ": " << r.first_mismatch.what;
    EXPECT_EQ(r.verified, rec.cycles.size()) << c;
    EXPECT_EQ(r.stale_cycles, score.stale_cycles) << c;
    // The run's command hash (sim --json) is the one replay gives its recording.
    EXPECT_EQ(behaviours::hex64(r.hash), behaviours::hex64(score.command_hash)) << c;
    std::uint64_t marks = 0;
    std::vector<rt::RobotReport> robots;
    for (const auto& cycle : rec.cycles) {
      rec.robots_of(cycle, robots);
      for (const auto& robot : robots) marks += robot.decision.marked_count;
    }
    if (std::string(c) == "treasure_hunt") {
      EXPECT_GE(marks, 1U) << "a treasure marked on the way";
    }
  }
  // The treasure hunt replayed with its dwell shortened: another behaviour set, which differs.
  const auto changed = load("treasure_hunt", {{"treasureHuntTurn.xml",
                                               replace_all(library_file("treasure_hunt/treasureHuntTurn.xml"),
                                                           "minExecMicroSecs=\"5000000\"", "minExecMicroSecs=\"2000000\"")}});
  ASSERT_NE(changed.table.source_hash, load("treasure_hunt").table.source_hash);
  const Recording rec = read_recording((dir / "treasure_hunt.rec").string());
  const ReplayResult r = replay(changed.cfg, changed.table, rec);
  EXPECT_TRUE(r.mismatch);
  EXPECT_LT(r.verified, rec.cycles.size());
  fs::remove_all(dir);
}

// ---- the thesis's changes ----

// Obstacle Run change No. 2 (Figure 4.20): the robot stays five seconds in each end zone.
TEST(ThesisChanges, ObstacleRunChange2PausesFiveSecondsInTheZone) {
  // Before the change: reaching a zone leads straight to the run back.
  std::string before = library_file("obstacle_run/obstacleRun.xml");
  before = replace_all(before, "<next_state name=\"AfterZone1Pause\">", "<next_state name=\"RunToZone2\">");
  before = replace_all(before, "<trigger_next_state targetName=\"AfterZone1Pause\">", "<trigger_next_state targetName=\"RunToZone2\">");
  before = replace_all(before, "<next_state name=\"AfterZone2Pause\">", "<next_state name=\"RunToZone1\">");
  before = replace_all(before, "<trigger_next_state targetName=\"AfterZone2Pause\">", "<trigger_next_state targetName=\"RunToZone1\">");
  before = std::regex_replace(before, std::regex(R"(    <state name="AfterZone\dPause"[\s\S]*?    </state>\n)"), "");
  ASSERT_EQ(before.find("Pause\""), std::string::npos);

  // For each visit of an end zone after the start: how long the robot was in it, and how long of
  // that it stood still (slower than 30 mm/s; it needs about 0.15 s to brake after entering).
  struct Visit {
    double inside;
    double still;
  };
  const auto dwell = [](const Loaded& l) {
    std::vector<Visit> stays;
    bool in_zone = false;
    bool started = false;  // the first zone is the start: the robot leaves it at once
    double still = 0;
    double inside = 0;
    RunOptions o;
    o.seconds = 60;
    o.on_cycle = [&](double, const shm::WorldFrame&, const rt::Controller&, const Simulator& sim) {
      const auto& body = sim.robots()[0].body;
      bool zone = false;
      for (const auto& z : l.cfg.challenge->zones) zone = zone || z.contains(body.p.x, body.p.y);
      if (zone) inside += 0.01;  // one 10 ms control period
      if (zone && behaviours::norm(body.v) < 30.0F) still += 0.01;
      if (!zone && in_zone) {
        if (started) stays.push_back({inside, still});
        started = true;
        still = inside = 0;
      }
      in_zone = zone;
    };
    (void)run(l, 3, o);
    return stays;
  };
  const auto after_stays = dwell(load("obstacle_run"));
  const auto before_stays = dwell(load("obstacle_run", {{"obstacleRun.xml", before}}));
  ASSERT_GE(after_stays.size(), 3u);
  ASSERT_GE(before_stays.size(), 3u);
  for (const auto& v : after_stays) {
    EXPECT_GE(v.inside, 5.0) << "the robot left the zone after " << v.inside << " s";
    EXPECT_GE(v.still, 4.5) << "it moved while pausing";
  }
  for (const auto& v : before_stays) EXPECT_LT(v.inside, 2.0) << "without the change the robot does not wait";
}

// Obstacle Run change No. 1 (Figures 4.18, 4.19): when obstacles keep the robot from zone 1's
// target point (here one stands on it), the robot never gets within 50 mm of the point; the trigger
// on the whole end zone still takes it on, where before it stayed there trying.
TEST(ThesisChanges, ObstacleRunChange1TheWholeEndZoneCountsWhenItsPointCannotBeReached) {
  std::string before = library_file("obstacle_run/obstacleRun.xml");
  before = std::regex_replace(before, std::regex(R"(      <!-- trigger if reach end zone \d -->\n      <trigger_set>)"
                                                 R"([\s\S]*?</trigger_set>\n)"),
                              "");
  ASSERT_EQ(before.find("<trigger_set>"), std::string::npos);
  // Crossings over three seeds with an obstacle standing on zone 1's target point (no random ones).
  const auto crossings = [](Loaded l) {
    auto& ch = *l.cfg.challenge;
    ch.random_obstacles.count = 0;
    ch.obstacles = {{2640, 760}};
    std::uint32_t total = 0;
    for (int s = 1; s <= 3; ++s) total += run(l, s).crossings;
    return total;
  };
  const auto with = crossings(load("obstacle_run"));
  const auto without = crossings(load("obstacle_run", {{"obstacleRun.xml", before}}));
  EXPECT_GE(with, 3U * 6U) << "the challenge's 6 crossings in each run";
  EXPECT_LE(without, 3U) << "before the change: into zone 1 once, then stuck there trying to reach the point";
}

// Treasure Hunt change No. 1: with only TreasureHuntTurn running (the thesis's test), no treasure
// is marked before the robot is on it.
TEST(ThesisChanges, TreasureHuntChange1NoMarkBeforeTheRobotIsThere) {
  const std::string force = R"(<behaviour name="onlyTurn">
  <init><target_list ofType="obstacle" src="World::videoObjects" updatable="true"/></init>
  <behaviour_list><behaviour_ref name="treasureHuntTurn"/></behaviour_list>
  <applicability value="1"/>
  <execute initialState="s"><state name="s"><next_state name="s"><condition met="true"/></next_state>
    <trigger_set><trigger_child_behaviour targetName="treasureHuntTurn"><condition met="true"/></trigger_child_behaviour></trigger_set>
  </state></execute>
</behaviour>)";
  std::string before = library_file("treasure_hunt/treasureHuntTurn.xml");
  before = replace_all(before, "initialState=\"stateTurn1\"", "initialState=\"stateMark\"");
  const auto marks_far_away = [&](const std::string& turn) {
    config::Diagnostics d;
    const std::vector<behaviours::SourceText> src{{"force.xml", force}, {"turn.xml", turn}};
    auto table = behaviours::compile(behaviours::parse_behaviour_set(src, d), d);
    EXPECT_TRUE(table);
    behaviours::RobotContext ctx;
    behaviours::set_field(config::FieldConfig{}, ctx);
    behaviours::set_kind(config::RobotKindConfig{}, ctx);
    ctx.root = table->find_behaviour("onlyTurn");
    behaviours::EngineState state(*table);
    behaviours::Decision decision;
    shm::WorldFrame f;
    f.blue[0] = {1, 0, 0, 0, 200, 760, 0, 0, 0, 0};  // the robot far from every treasure
    for (std::uint32_t i = 0; i < 5; ++i) f.obstacles[i] = {1, 0, 0, i, 600.0F + 400.0F * static_cast<float>(i), 400, 0, 0, 0, 0};
    int marks = 0;
    for (int cycle = 1; cycle <= 1000; ++cycle) {  // 10 s
      behaviours::step(*table, ctx, f, cycle * 10'000'000LL, state, decision);
      marks += decision.marked_count;
    }
    return marks;
  };
  EXPECT_EQ(marks_far_away(library_file("treasure_hunt/treasureHuntTurn.xml")), 0);
  EXPECT_GT(marks_far_away(before), 0) << "before change No. 1 the robot marks treasures it never visited";
}

// Goal Scoring change No. 4: no kick farther than 200 mm from the ball.
TEST(ThesisChanges, GoalScoringChange4NoKickFartherThan200mmFromTheBall) {
  // Before the change the applicability came from the shot alone (its add carried the whole 0.45).
  std::string before = library_file("goal_scoring/kickForward.xml");
  before = std::regex_replace(before, std::regex(R"(      <robot within="200">[\s\S]*?      </robot>\n)"), "");
  before = replace_all(before, "<add value=\"0.25\"/>", "<add value=\"0.45\"/>");
  ASSERT_EQ(before.find("within=\"200\""), std::string::npos);
  // The largest distance to the ball (as the robot sees it) at which kickForward was selected.
  const auto farthest_kick = [](const Loaded& l) {
    float farthest = 0;
    const auto kick = l.table.find_behaviour("kickForward");
    std::uint32_t last_leaf = behaviours::kNoIndex;
    RunOptions o;
    o.seconds = 120;
    o.on_cycle = [&](double, const shm::WorldFrame& f, const rt::Controller& c, const Simulator&) {
      const auto& d = c.robot(0).decision;
      const auto leaf = d.path_length ? d.path[d.path_length - 1] : behaviours::kNoIndex;
      if (leaf == kick && last_leaf != kick && f.ball.found) {
        farthest = std::max(farthest, std::hypot(f.ball.x - f.blue[0].x, f.ball.y - f.blue[0].y));
      }
      last_leaf = leaf;
    };
    for (int s = 1; s <= 3; ++s) (void)run(l, s, o);
    return farthest;
  };
  EXPECT_LE(farthest_kick(load("goal_scoring")), 200.0F);
  EXPECT_GT(farthest_kick(load("goal_scoring", {{"kickForward.xml", before}})), 200.0F)
      << "without change No. 4 the robot kicks from farther away";
}

// Passing change No. 4: avoiding the ball while getting behind it keeps the robot off the ball.
TEST(ThesisChanges, PassingChange4AvoidBallKeepsTheRobotOffTheBall) {
  // Before: the set-up states do not avoid the ball and set up "behind" instead of "farBehind".
  const auto undo = [](std::string s) {
    s = std::regex_replace(s, std::regex(R"re((<state name="goBehindBallFor(?:Dribble|Pass)">\n        <goto>\n)          <control_command avoidBall="true"/>\n)re"), "$1");
    return replace_all(s, "offsetPos=\"farBehind\" reference=\"World::ball\" focusPoint.x",
                       "offsetPos=\"behind\" reference=\"World::ball\" focusPoint.x");
  };
  const std::string r1 = undo(library_file("passing/robot1.xml"));
  const std::string r2 = undo(library_file("passing/robot2.xml"));
  ASSERT_EQ(r1.find("<state name=\"goBehindBallForDribble\">\n        <goto>\n          <control_command avoidBall"),
            std::string::npos);
  // Contacts with the ball while a robot is getting behind it.
  const auto setup_contacts = [](const Loaded& l) {
    std::uint32_t contacts = 0;
    std::vector<std::uint32_t> seen(2, 0);
    RunOptions o;
    o.seconds = 120;
    o.on_cycle = [&](double, const shm::WorldFrame&, const rt::Controller& c, const Simulator& sim) {
      for (std::size_t i = 0; i < c.robot_count(); ++i) {
        const auto& d = c.robot(i).decision;
        const auto s = d.path_length ? d.state[d.path_length - 1] : behaviours::kNoIndex;
        const std::string state = s == behaviours::kNoIndex ? "" : std::string(l.table.state_name(s));
        const auto touches = sim.robots()[i].ball_touches;
        if (state.rfind("goBehindBallFor", 0) == 0) contacts += touches - seen[i];
        seen[i] = touches;
      }
    };
    for (int s = 1; s <= 3; ++s) {
      seen.assign(2, 0);
      (void)run(l, s, o);
    }
    return contacts;
  };
  const auto with = setup_contacts(load("passing"));
  const auto without = setup_contacts(load("passing", {{"robot1.xml", r1}, {"robot2.xml", r2}}));
  EXPECT_LT(with * 4, without) << "contacts while setting up: " << with << " with avoidBall, " << without << " without";
}

// Passing change No. 2: the drill's own headHome state (a copy of robot<N>PassingGoBackHome) keeps
// a robot on its half after its pass, so the drill works when it is tested on its own (each robot's
// root the drill, the go-back-home behaviour not loaded); before, the robot went straight after
// the ball it had passed, into the other robot's half.
TEST(ThesisChanges, PassingChange2TheDrillOnItsOwnStaysOnItsHalf) {
  const auto undo = [](std::string s) {
    s = std::regex_replace(s, std::regex(R"(      <!-- Passing change No. 2[\s\S]*?      </state>\n)"), "");
    s = replace_all(s, "<next_state name=\"headHome\">", "<next_state name=\"goBehindBallForDribble\">");
    return replace_all(s, "targetName=\"headHome\"", "targetName=\"goBehindBallForDribble\"");
  };
  const std::string r1 = undo(library_file("passing/robot1.xml"));
  const std::string r2 = undo(library_file("passing/robot2.xml"));
  ASSERT_EQ(r1.find("\"headHome\""), std::string::npos);
  ASSERT_EQ(r2.find("\"headHome\""), std::string::npos);
  // Seconds each robot spent wholly in the other robot's half, and the passes, over twelve seeds.
  // Without headHome, whether the robots jam each other is a matter of the seed (1 pass in 120 s
  // in some, 25 in others), so a few seeds say little; with it, each seed makes 13 or 14.
  struct Outcome {
    double trespass = 0;
    std::uint32_t passes = 0;
  };
  const auto drills_alone = [](Loaded l) {
    l.cfg.robots[0].root = "robot1PassingDrill";
    l.cfg.robots[1].root = "robot2PassingDrill";
    Outcome out;
    RunOptions o;
    o.seconds = 120;
    o.on_cycle = [&](double, const shm::WorldFrame&, const rt::Controller&, const Simulator& sim) {
      const auto& robots = sim.robots();
      if (robots[0].body.p.x > 1370 + robots[0].body.radius) out.trespass += 0.01;
      if (robots[1].body.p.x < 1370 - robots[1].body.radius) out.trespass += 0.01;
    };
    for (int s = 1; s <= 12; ++s) out.passes += run(l, s, o).passes;
    return out;
  };
  const auto with = drills_alone(load("passing"));
  const auto without = drills_alone(load("passing", {{"robot1.xml", r1}, {"robot2.xml", r2}}));
  EXPECT_LT(with.trespass * 5, without.trespass) << "seconds in the other half: " << with.trespass << " with headHome, "
                                                 << without.trespass << " without";
  EXPECT_GT(with.passes, without.passes) << "and the robots get in each other's way";
}

// The first robot of a challenge, decided by the engine alone, frame after frame (10 ms cycles).
class Deciding {
 public:
  explicit Deciding(const Loaded& l) : l_(l), state_(l.table) {
    std::string why;
    EXPECT_TRUE(behaviours::make_context(l.table, l.cfg, l.cfg.robots[0], ctx_, why)) << why;
  }
  const behaviours::Decision& on(const shm::WorldFrame& f, int cycles = 1) {
    for (int c = 0; c < cycles; ++c) behaviours::step(l_.table, ctx_, f, ++cycle_ * 10'000'000LL, state_, d_);
    return d_;
  }
  [[nodiscard]] std::string leaf() const {
    return d_.path_length < 2 ? "" : std::string(l_.table.behaviour_name(d_.path[d_.path_length - 1]));
  }
  [[nodiscard]] std::string state() const {
    const auto s = d_.path_length == 0 ? behaviours::kNoIndex : d_.state[d_.path_length - 1];
    return s == behaviours::kNoIndex ? "" : std::string(l_.table.state_name(s));
  }
  [[nodiscard]] float applicability(std::string_view name) const {
    for (std::uint32_t k = 0; k < d_.candidate_count; ++k) {
      if (l_.table.behaviour_name(d_.candidates[k].behaviour) == name) return d_.candidates[k].applicability;
    }
    return -1;
  }

 private:
  const Loaded& l_;
  behaviours::RobotContext ctx_;
  behaviours::EngineState state_;
  behaviours::Decision d_;
  std::int64_t cycle_ = 0;
};

// Goal Scoring changes No. 1 and No. 2 (thesis 4.3.4), on the situations they were made for: the
// ball found but off the field, and the ball not found. Change No. 1 keeps MoveBehindBall from
// running there (it cannot get behind a ball whose place on the field is not known); change No. 2
// sends the robot home instead, where before no behaviour ran and the robot stood wherever it was.
TEST(ThesisChanges, GoalScoringChanges1And2SendTheRobotHomeWhenTheBallIsOffTheFieldOrLost) {
  // Before change No. 1: MoveBehindBall's one condition, the ball not in the goal.
  std::string before1 = library_file("goal_scoring/moveBehindBallAndAim.xml");
  before1 = std::regex_replace(before1, std::regex(R"(      <ball isFound="true">\n        <within_rect[^\n]*\n)"
                                                   R"(        <add value="0.3"/>\n      </ball>\n      <ball>\n)"
                                                   R"(        (<not_within_rect[^\n]*\n))"),
                               "      <ball>\n        $1        <add value=\"0.3\"/>\n");
  ASSERT_EQ(before1.find("<within_rect"), std::string::npos);
  // Before change No. 2: GoBackHome only when the ball is in the goal.
  std::string before2 = library_file("goal_scoring/goBackHome.xml");
  before2 = std::regex_replace(before2, std::regex(R"(    <!-- change No. 2[\s\S]*?    </condition>\n)"), "");
  ASSERT_EQ(before2.find("isFound"), std::string::npos);

  const auto shipped = load("goal_scoring");
  const auto neither = load("goal_scoring", {{"moveBehindBallAndAim.xml", before1}, {"goBackHome.xml", before2}});
  const auto only1 = load("goal_scoring", {{"goBackHome.xml", before2}});
  shm::WorldFrame off_field;
  off_field.blue[0] = {1, 0, 0, 0, 2000, 400, 0, 0, 0, 0};
  off_field.ball = {1, 0, 0, 0, 1400, -150, 0, 0, 0, 0};  // over the wall: found, not on the field
  shm::WorldFrame lost = off_field;
  lost.ball = {};
  for (const auto* f : {&off_field, &lost}) {
    const char* what = f == &lost ? "ball not found" : "ball off the field";
    Deciding robot(shipped);
    const auto& d = robot.on(*f, 100);
    EXPECT_EQ(robot.leaf(), "goBackHome") << what;
    EXPECT_EQ(d.intent.motion, behaviours::Intent::Motion::go_to) << what;
    EXPECT_FLOAT_EQ(d.intent.x, 1000);
    EXPECT_FLOAT_EQ(d.intent.y, 760);
    EXPECT_FLOAT_EQ(robot.applicability("moveBehindBallAndAim"), 0) << what;
    // With change No. 1 but not No. 2, nothing runs: the robot waits where it is.
    Deciding before(only1);
    EXPECT_EQ(before.on(*f, 100).intent.motion, behaviours::Intent::Motion::hold) << what;
    EXPECT_EQ(before.leaf(), "") << what;
  }
  // Before either change, MoveBehindBall runs on a ball off the field and drives the robot to a
  // "behind the ball" point by the wall.
  Deciding robot(neither);
  const auto& d = robot.on(off_field, 100);
  EXPECT_GT(robot.applicability("moveBehindBallAndAim"), 0);
  EXPECT_EQ(robot.leaf(), "moveBehindBallAndAim");
  EXPECT_EQ(d.intent.motion, behaviours::Intent::Motion::go_to);
  EXPECT_LT(d.intent.y, 400) << "towards the ball over the wall";
}

// Goal Scoring change No. 5 (Figure 4.24): once the kick has put the ball in the goal, the robot
// backs up (drives in reverse) out of the net, where the camera loses it; before, it drove on.
TEST(ThesisChanges, GoalScoringChange5BacksUpOnceTheBallIsInTheGoal) {
  std::string before = library_file("goal_scoring/kickForward.xml");
  before = std::regex_replace(before, std::regex(R"(      <next_state name="backup">[\s\S]*?      </trigger_set>\n)"),
                              "      <next_state name=\"kick\">\n        <condition met=\"1\"/>\n"
                              "      </next_state>\n");
  before = std::regex_replace(before, std::regex(R"(    <state name="backup"[\s\S]*?    </state>\n)"), "");
  ASSERT_EQ(before.find("backup"), std::string::npos);
  shm::WorldFrame lined_up;  // 160 mm behind the ball, facing the goal's centre
  lined_up.blue[0] = {1, 0, 0, 0, 2400, 760, 0, 0, 0, 0};
  lined_up.ball = {1, 0, 0, 0, 2560, 760, 0, 0, 0, 0};
  shm::WorldFrame scored = lined_up;  // 100 ms later: the ball is in the goal
  scored.blue[0].x = 2600;
  scored.ball.x = 2800;
  shm::WorldFrame hidden = lined_up;  // or the robot hides the ball from the camera
  hidden.ball = {};
  for (const auto* after_kick : {&scored, &hidden}) {
    const char* what = after_kick == &scored ? "ball in the goal" : "ball not found";
    const auto shipped = load("goal_scoring");
    Deciding robot(shipped);
    EXPECT_EQ(robot.on(lined_up, 10).intent.kick, behaviours::KickType::forward);
    EXPECT_EQ(robot.leaf(), "kickForward");
    EXPECT_EQ(robot.on(*after_kick).intent.kick, behaviours::KickType::reverse) << what;
    EXPECT_EQ(robot.state(), "backup") << what;
    const auto undone = load("goal_scoring", {{"kickForward.xml", before}});
    Deciding old(undone);
    (void)old.on(lined_up, 10);
    EXPECT_EQ(old.on(*after_kick).intent.kick, behaviours::KickType::forward) << what << ": before, it drove on";
  }
}

}  // namespace
}  // namespace archangel::drivers::sim
