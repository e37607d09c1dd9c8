#include "archangel/drivers/sim/challenge.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/sequencer.hpp>
#include <nlohmann/json.hpp>

#include "../assembly.hpp"
#include "../text.hpp"
#include "scorer.hpp"

namespace archangel::drivers::sim {

using detail::at;
using drivers::detail::count;
using detail::kind_name;
using detail::Scorer;

double Score::headline() const {
  if (challenge == "racetrack") return laps;
  if (challenge == "treasure_hunt") return marked_after_dwell;
  if (challenge == "obstacle_run") return crossings;
  if (challenge == "goal_scoring") return goals;
  if (challenge == "passing") return passes;
  return 0;
}

const char* Score::headline_name() const {
  if (challenge == "racetrack") return "laps";
  if (challenge == "treasure_hunt") return "treasures marked after the dwell";
  if (challenge == "obstacle_run") return "crossings";
  if (challenge == "goal_scoring") return "goals";
  if (challenge == "passing") return "passes";
  return "score";
}

std::string Score::summary() const {
  char buf[512];
  if (challenge == "racetrack") {
    double best = 0;
    for (double l : lap_seconds) best = best == 0 ? l : std::min(best, l);
    char lap[32] = "no lap done";
    if (best > 0) std::snprintf(lap, sizeof lap, "best lap %.1f s", best);
    std::snprintf(buf, sizeof buf, "racetrack: %s in %.0f s, %s, %s", count(laps, "lap", "laps").c_str(), seconds, lap,
                  count(corner_cuts, "corner cut", "corner cuts").c_str());
  } else if (challenge == "treasure_hunt") {
    std::snprintf(buf, sizeof buf,
                  "treasure hunt: %u of %u treasures marked, %u after the dwell, %u too early, all marked %s", treasures_marked,
                  treasures, marked_after_dwell, premature_marks,
                  all_marked_at < 0 ? "never" : (std::to_string(all_marked_at).substr(0, 5) + " s").c_str());
  } else if (challenge == "obstacle_run") {
    std::snprintf(buf, sizeof buf, "obstacle run: %s in %.0f s, %s", count(crossings, "crossing", "crossings").c_str(),
                  seconds, count(touches, "obstacle touch", "obstacle touches").c_str());
  } else if (challenge == "goal_scoring") {
    std::snprintf(buf, sizeof buf, "goal scoring: %s in %.0f s (%s, %s freed by hand)", count(goals, "goal", "goals").c_str(),
                  seconds, count(own_goals, "own goal", "own goals").c_str(),
                  count(balls_freed, "stuck ball", "stuck balls").c_str());
  } else {
    std::snprintf(buf, sizeof buf, "passing: %s in %.0f s (%s without a dribble)", count(passes, "pass", "passes").c_str(),
                  seconds, count(illegal_passes, "crossing", "crossings").c_str());
  }
  return buf;
}

std::string Score::json() const {
  nlohmann::json j{{"challenge", challenge},
                   {"seed", seed},
                   {"seconds", seconds},
                   {"headline", headline()},
                   {"cycles", cycles},
                   {"stale_cycles", stale_cycles},
                   {"command_hash", behaviours::hex64(command_hash)},
                   {"events", events}};
  if (stopped) j["stopped"] = true;
  if (challenge == "racetrack") j.update({{"laps", laps}, {"corner_cuts", corner_cuts}, {"lap_seconds", lap_seconds}});
  if (challenge == "treasure_hunt") {
    j.update({{"treasures", treasures},
              {"treasures_marked", treasures_marked},
              {"marked_after_dwell", marked_after_dwell},
              {"premature_marks", premature_marks},
              {"all_marked_at", all_marked_at}});
  }
  if (challenge == "obstacle_run") j.update({{"crossings", crossings}, {"touches", touches}});
  if (challenge == "goal_scoring") j.update({{"goals", goals}, {"own_goals", own_goals}, {"balls_freed", balls_freed}});
  if (challenge == "passing") j.update({{"passes", passes}, {"illegal_passes", illegal_passes}});
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

namespace {

// The lockstep run's flight recorder: each cycle as the daemon's control thread reports it
// (rt::Runtime with attach_frames), the frame carried by the first cycle that uses it.
class CycleRecorder {
 public:
  explicit CycleRecorder(RecordingWriter* writer)
      : writer_(writer),
        report_(writer != nullptr ? std::make_unique<rt::CycleReport>() : nullptr),
        attacher_(writer != nullptr ? std::make_unique<rt::FrameAttacher>() : nullptr) {}

  void write(const rt::Controller& c, const rt::CycleOutcome& outcome, const shm::WorldFrame* frame,
             std::int64_t now) {
    if (writer_ == nullptr || !writer_->error().empty()) return;
    rt::CycleReport& r = *report_;
    rt::report_cycle(c, outcome, frame, now, now, r);
    r.header.step_end_ns = now;  // simulated time stands still while the controller runs
    const bool attach = attacher_->wants(frame);
    r.header.frame_attached = attach ? 1 : 0;
    if (writer_->write(r, attach ? frame : nullptr) && attach) attacher_->carried(*frame);
  }

 private:
  RecordingWriter* writer_;
  std::unique_ptr<rt::CycleReport> report_;
  std::unique_ptr<rt::FrameAttacher> attacher_;
};

}  // namespace

Score run_challenge(const config::SystemConfig& cfg, const behaviours::Table& table, const RunOptions& options) {
  if (!cfg.challenge) throw std::runtime_error("the configuration has no <challenge>");
  if (cfg.robots.empty()) throw std::runtime_error("the challenge has no <robot> to control");
  const auto& ch = *cfg.challenge;
  Score score;
  score.challenge = kind_name(ch.kind);
  score.seed = cfg.simulation.seed;
  score.seconds = options.seconds > 0 ? options.seconds : ch.seconds;
  CommandHash commands;  // the hash `replay` gives the recording of this run

  config::SystemConfig run_cfg = cfg;
  if (options.vision_hz != 0) run_cfg.simulation.vision_hz = options.vision_hz;
  Simulator sim(run_cfg);
  PerceptualFilter filter(cfg.perception);
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  const auto made = make_controller(cfg, table, generators);
  rt::Controller& controller = *made;
  std::vector<rt::CommandSequencer> sequencers;
  std::vector<std::int64_t> next_send;
  std::vector<std::int64_t> send_interval;
  for (const auto& rc : cfg.robots) {
    sequencers.emplace_back(rt::SequencerConfig{rc.link.sequencing, static_cast<std::int64_t>(rc.link.keep_alive_us) * 1000,
                                                static_cast<std::int64_t>(rc.link.stop_after_us) * 1000});
    next_send.push_back(0);
    send_interval.push_back(static_cast<std::int64_t>(rc.link.interval_us) * 1000);
  }
  Scorer scorer(cfg, sim, score);
  CycleRecorder recorder(options.record);

  if (options.trace != nullptr) {
    *options.trace << "t,robot,x,y,theta,ball_found,ball_x,ball_y,seen_ball_x,seen_ball_y,path,state,intent,goal_x,goal_y,kick,vx,vy,omega,aim_x,aim_y,planned\n";
  }
  const auto trace = [&](double t, const shm::WorldFrame& frame) {
    auto& out = *options.trace;
    const auto& ball = sim.ball();
    for (std::size_t i = 0; i < controller.robot_count(); ++i) {
      const auto& r = controller.robot(i);
      const auto& body = sim.robots()[i].body;
      const auto& d = r.decision;
      std::string path;
      for (std::uint8_t k = 0; k < d.path_length; ++k) path += (k ? ">" : "") + std::string(table.behaviour_name(d.path[k]));
      const auto s = d.path_length ? d.state[d.path_length - 1] : behaviours::kNoIndex;
      char buf[600];
      std::snprintf(buf, sizeof buf, "%.3f,%s,%.0f,%.0f,%.2f,%d,%.0f,%.0f,%.0f,%.0f,%s,%s,%s,%.0f,%.0f,%s,%.0f,%.0f,%.2f,%.0f,%.0f,%d\n", t,
                    r.name.c_str(), static_cast<double>(body.p.x), static_cast<double>(body.p.y),
                    static_cast<double>(body.theta), frame.ball.found, static_cast<double>(ball.p.x),
                    static_cast<double>(ball.p.y), static_cast<double>(frame.ball.x), static_cast<double>(frame.ball.y),
                    r.stopped ? "STOP" : path.c_str(),
                    s == behaviours::kNoIndex ? "-" : std::string(table.state_name(s)).c_str(),
                    d.intent.motion == behaviours::Intent::Motion::go_to ? "goto" : "hold",
                    static_cast<double>(d.intent.x), static_cast<double>(d.intent.y),
                    std::string(behaviours::to_string(d.intent.kick)).c_str(), static_cast<double>(r.command.vx),
                    static_cast<double>(r.command.vy), static_cast<double>(r.command.omega),
                    static_cast<double>(r.motion.aim_x), static_cast<double>(r.motion.aim_y), r.motion.planned);
      out << buf;
    }
  };

  const std::int64_t period = static_cast<std::int64_t>(cfg.control.period_us) * 1000;
  const auto end = static_cast<std::int64_t>(score.seconds * 1e9);
  std::int64_t next_cycle = 0;
  std::int64_t next_progress = 10'000'000'000LL;
  std::int64_t next_stop_check = 1'000'000'000LL;
  bool have_frame = false;
  RawDetection detection;
  while (sim.now_ns() < end) {
    const std::int64_t now = sim.now_ns();
    if (options.should_stop && now >= next_stop_check) {
      next_stop_check += 1'000'000'000LL;
      if (options.should_stop()) {
        score.stopped = true;
        score.seconds = static_cast<double>(now) * 1e-9;
        break;
      }
    }
    while (sim.poll_vision(detection)) {
      filter.add(detection);
      have_frame = true;
    }
    if (now >= next_cycle) {
      next_cycle += period;
      const shm::WorldFrame frame = filter.frame(now);
      const rt::CycleOutcome outcome = controller.cycle(have_frame ? &frame : nullptr, now);
      if (options.record != nullptr) recorder.write(controller, outcome, have_frame ? &frame : nullptr, now);
      if (options.trace != nullptr) trace(static_cast<double>(now) * 1e-9, frame);
      if (options.on_cycle) options.on_cycle(static_cast<double>(now) * 1e-9, frame, controller, sim);
      for (std::size_t i = 0; i < controller.robot_count(); ++i) {
        const auto& r = controller.robot(i);
        commands.add(r.command);
        sequencers[i].push(r.command, now);
        for (std::uint8_t m = 0; m < r.decision.marked_count; ++m) {
          scorer.marked(r.decision.marked[m], static_cast<double>(now) * 1e-9);
        }
      }
    }
    for (std::size_t i = 0; i < sequencers.size(); ++i) {
      if (now < next_send[i]) continue;
      next_send[i] = now + send_interval[i];
      shm::Command out;
      if (sequencers[i].next(now, out)) sim.command(i, out);
    }
    sim.step();
    scorer.tick();
    if (options.progress && sim.now_ns() >= next_progress) {
      next_progress += 10'000'000'000LL;
      // The score so far: its duration reads as the time simulated until now.
      const double total = score.seconds;
      score.seconds = static_cast<double>(sim.now_ns()) * 1e-9;
      score.command_hash = commands.value();
      options.progress(score.seconds, score);
      score.seconds = total;
    }
  }
  score.cycles = controller.cycles();
  score.stale_cycles = controller.stale_cycles();
  score.command_hash = commands.value();
  return score;
}

std::optional<Acceptance> judge(const config::ChallengeConfig& ch, std::span<const Score> scores) {
  if (scores.empty()) return std::nullopt;
  for (const auto& s : scores) {
    if (s.seconds != ch.seconds) return std::nullopt;
  }
  Acceptance a;
  char limit[32];
  std::snprintf(limit, sizeof limit, " in %.0f s", ch.seconds);
  const auto fall_short = [&](const Score& s, const std::string& what) {  // one line per seed
    const std::string seed = "seed " + std::to_string(s.seed) + ": ";
    if (!a.shortfalls.empty() && a.shortfalls.back().starts_with(seed)) {
      a.shortfalls.back() += ", " + what;
    } else {
      a.shortfalls.push_back(seed + what);
    }
  };
  switch (ch.kind) {
    case config::ChallengeKind::racetrack:
      a.rule = std::string("at least 3 laps") + limit + " without a corner cut";
      for (const auto& s : scores) {
        if (s.laps < 3) fall_short(s, count(s.laps, "lap", "laps"));
        if (s.corner_cuts > 0) fall_short(s, count(s.corner_cuts, "corner cut", "corner cuts"));
      }
      break;
    case config::ChallengeKind::treasure_hunt:
      a.rule = std::string("every treasure marked") + limit + ", each after the dwell on it, none too early";
      for (const auto& s : scores) {
        if (s.treasures == 0 || s.marked_after_dwell != s.treasures) {
          fall_short(s, std::to_string(s.marked_after_dwell) + " of " + std::to_string(s.treasures) +
                            " treasures marked after the dwell");
        }
        if (s.premature_marks > 0) fall_short(s, std::to_string(s.premature_marks) + " marked too early");
      }
      break;
    case config::ChallengeKind::obstacle_run: {
      a.rule = std::string("at least 6 crossings") + limit + ", at most 1 obstacle touch per run on average";
      double touches = 0;
      for (const auto& s : scores) {
        if (s.crossings < 6) fall_short(s, count(s.crossings, "crossing", "crossings"));
        touches += s.touches;
      }
      const double mean = touches / static_cast<double>(scores.size());
      if (mean > 1.0) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.2f obstacle touches per run on average", mean);
        a.shortfalls.emplace_back(buf);
      }
      break;
    }
    case config::ChallengeKind::goal_scoring: {
      const bool keeper = !ch.static_robots.empty();
      const std::uint32_t need = keeper ? 3 : 5;
      a.rule = "at least " + std::to_string(need) + " goals" + limit + (keeper ? " past the static goalkeeper" : "");
      for (const auto& s : scores) {
        if (s.goals < need) fall_short(s, count(s.goals, "goal", "goals"));
      }
      break;
    }
    case config::ChallengeKind::passing:
      a.rule = std::string("at least 6 passes") + limit;
      for (const auto& s : scores) {
        if (s.passes < 6) fall_short(s, count(s.passes, "pass", "passes"));
      }
      break;
  }
  return a;
}

}  // namespace archangel::drivers::sim
