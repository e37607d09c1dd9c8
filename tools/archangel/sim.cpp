// `archangel sim`: run a thesis challenge in the simulator and print its score: lockstep (as fast
// as the CPU allows, deterministic) or, with --realtime, at real speed with the real threads.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/drivers/sim/realtime.hpp>
#include <archangel/drivers/sim/wire.hpp>
#include <archangel/drivers/sim/svg.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/signals.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "paths.hpp"

namespace archangel::cli {

namespace {

struct SimArgs {
  std::string challenge = "goal_scoring";
  std::uint64_t seed = 1;
  bool seed_given = false;
  double seconds = 0;
  bool json = false;
  bool progress = false;
  std::vector<std::string> behaviours;
  std::string config_dir;
  std::string trace;
  std::string svg;
  std::string record;
  std::uint32_t vision_hz = 0;
  std::uint32_t cameras = 0;  // 0: the configuration's
  bool realtime = false;
  std::uint32_t seeds = 0;  // --seeds: that many runs, from --seed on
  bool serve = false;       // --serve: behind grSim's and the SSL simulation protocol
  std::string vision_to = "127.0.0.1:10020";
  std::uint16_t commands_port = 20011;
  std::uint16_t status_port = 30011;
  std::uint16_t ssl_port = 10301;
  std::uint16_t control_port = 10300;
  bool flip = false;
};

// --record: the writer of a recording of control cycles for the challenge's robots (null without
// the option); false when it cannot be made (said on stderr).
bool open_recording(const SimArgs& a, const config::SystemConfig& cfg, const behaviours::Table& table,
                    std::unique_ptr<drivers::RecordingWriter>& out, std::string& path) {
  if (a.record.empty()) return true;
  std::vector<std::string> names;
  for (const auto& r : cfg.robots) names.push_back(r.name);
  path = drivers::recording_path(a.record, std::time(nullptr), ::getpid());
  // The recorder is the command that makes the same run again; a lockstep run has no wall time,
  // so the same command writes the same file, byte for byte.
  std::string recorder = "archangel sim --challenge " + a.challenge + " --seed " + std::to_string(cfg.simulation.seed);
  if (a.seconds > 0) {
    std::ostringstream seconds;
    seconds << a.seconds;
    recorder += " --seconds " + seconds.str();
  }
  if (a.vision_hz != 0) recorder += " --vision-hz " + std::to_string(a.vision_hz);
  if (a.cameras != 0) recorder += " --cameras " + std::to_string(a.cameras);
  if (!a.behaviours.empty()) {
    recorder += " --behaviours";
    for (const auto& b : a.behaviours) recorder += " " + b;
  }
  if (a.realtime) recorder += " --realtime";
  drivers::RecordingOrigin origin = drivers::RecordingOrigin::of(cfg, table, recorder);
  if (a.realtime) origin.stamp_wall_clock();
  try {
    out = std::make_unique<drivers::RecordingWriter>(path, names, origin);
  } catch (const std::exception& e) {
    std::cerr << "archangel sim: --record: " << e.what() << "\n";
    return false;
  }
  return true;
}

// After the run: what the recording holds and how to check it, or why it stopped; false when it
// is not whole.
bool close_recording(drivers::RecordingWriter* w, const std::string& path, const SimArgs& a,
                     const std::string& challenge_file) {
  if (w == nullptr) return true;
  const bool ok = w->close();
  std::cerr << "archangel sim: recording: " << w->kept();
  if (w->missing_cycles() > 0) {
    std::cerr << ", " << w->missing_cycles() << " cycles missing (the telemetry ring was full)";
  }
  if (!ok) {
    std::cerr << "; stopped: " << w->error() << "\n";
    return false;
  }
  std::cerr << "; check it with: archangel replay " << path << " --config " << challenge_file;
  if (!a.behaviours.empty()) {
    std::cerr << " --behaviours";
    for (const auto& b : a.behaviours) std::cerr << " " << b;
  }
  std::cerr << "\n";
  return true;
}

// One run's score as --json prints it, with the challenge file it ran (which copy of the shipped
// files, or which file given: a score is only comparable with the same scenario).
std::string with_file(const drivers::sim::Score& score, const std::string& file) {
  nlohmann::json j = nlohmann::json::parse(score.json());
  j["challenge_file"] = file;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The real threads at real speed: the runtime against the simulated world. Signals end it cleanly.
int run_realtime(const SimArgs& a, const std::string& file, config::SystemConfig& cfg, const behaviours::Table& table,
                 drivers::sim::RealtimeOptions& run) {
  rt::ShutdownSignals::block();  // before any thread exists, so every thread inherits the mask
  const rt::RealtimeReport rt_report = rt::prepare_process({});
  for (const auto& w : rt_report.warnings) std::cerr << "archangel sim: warning: " << w << "\n";
  if (a.vision_hz != 0) cfg.simulation.vision_hz = a.vision_hz;
  run.fifo_allowed = rt_report.fifo_allowed;
  int signal = 0;
  run.should_stop = [&signal] {
    signal = rt::ShutdownSignals::wait(5'000'000);
    return signal != 0;
  };
  std::string statistics;
  std::string thread_warnings;
  run.statistics = &statistics;
  run.thread_warnings = &thread_warnings;
  std::unique_ptr<drivers::RecordingWriter> recording;
  std::string recording_path;
  if (!open_recording(a, cfg, table, recording, recording_path)) return kExitInput;
  run.record = recording.get();
  drivers::sim::Score score;
  try {
    score = drivers::sim::run_challenge_realtime(cfg, table, run);
  } catch (const std::runtime_error& e) {
    std::cerr << "\narchangel sim: " << file << ": " << e.what() << "\n";
    return kExitInput;
  }
  if (isatty(STDERR_FILENO) != 0 && run.progress) std::fprintf(stderr, "\n");
  if (signal != 0) std::cerr << "archangel sim: " << rt::ShutdownSignals::name(signal) << ": stopped every robot\n";
  // What the statistics were measured on, as `run` and `bench-loop` say it.
  std::cerr << "machine: " << rt::describe_machine(rt::read_machine(cfg.control.cpu), cfg.control.cpu) << "\n"
            << thread_warnings << statistics;
  const bool recorded = close_recording(recording.get(), recording_path, a, file);
  if (a.json) {
    std::cout << with_file(score, file) << "\n";
  } else {
    std::cout << score.summary() << "  (seed " << score.seed << ", real time)\n";
  }
  return recorded ? kExitOk : kExitInput;
}

// A lockstep run ends at the next simulated second after SIGINT, SIGTERM or SIGHUP, with the score
// so far and its recording whole; `signal` says which came (0: none).
std::function<bool()> stop_on_signal(int& signal) {
  rt::ShutdownSignals::block();  // no thread runs: the lockstep run is this one
  return [&signal] {
    if (signal == 0) signal = rt::ShutdownSignals::wait(0);
    return signal != 0;
  };
}

// What a run that a signal ended says, and its exit status (128 + the signal, as a shell's).
int stopped_by(int signal, double seconds, double of) {
  std::fprintf(stderr, "archangel sim: %s: stopped after %.0f of %.0f simulated seconds; the score is of those\n",
               rt::ShutdownSignals::name(signal), seconds, of);
  return 128 + signal;
}

// The progress line (--progress, or on a terminal without --json), none otherwise: on a terminal it
// rewrites itself; into a file or pipe it is one line each.
std::function<void(double, const drivers::sim::Score&)> progress_line(const SimArgs& a, bool terminal) {
  if (!a.progress && (a.json || !terminal)) return {};
  return [terminal](double t, const drivers::sim::Score& s) {
    std::fprintf(stderr, terminal ? "\r[%6.0f s] %s\033[K" : "[%6.0f s] %s\n", t, s.summary().c_str());
    std::fflush(stderr);
  };
}

// --serve: the challenge's world in real time behind grSim's and the SSL simulation protocol, for a
// control PC's own configuration to drive over UDP; its score, and what came and went, at the end.
// Signals end it.
int run_served(const SimArgs& a, const std::string& file, config::SystemConfig cfg) {
  if (a.vision_hz != 0) cfg.simulation.vision_hz = a.vision_hz;
  drivers::sim::WireOptions o;
  const auto colon = a.vision_to.rfind(':');
  unsigned long port = 0;
  if (colon != std::string::npos && colon > 0) {
    const std::string digits = a.vision_to.substr(colon + 1);
    if (!digits.empty() && digits.size() <= 5 && std::all_of(digits.begin(), digits.end(), [](char c) {
          return c >= '0' && c <= '9';
        })) {
      port = std::stoul(digits);
    }
  }
  if (port == 0 || port > 65535) {
    std::cerr << "archangel sim: --vision-to: '" << a.vision_to << "' is not ADDRESS:PORT (e.g. 127.0.0.1:10020)\n";
    return kExitUsage;
  }
  o.vision = drivers::UdpEndpoint{a.vision_to.substr(0, colon), static_cast<std::uint16_t>(port), "0.0.0.0"};
  o.commands_port = a.commands_port;
  o.status_port = a.status_port;
  o.ssl_port = a.ssl_port;
  o.control_port = a.control_port;
  o.flip = a.flip;
  o.seconds = a.seconds;
  rt::ShutdownSignals::block();
  int signal = 0;
  o.should_stop = [&signal] {
    if (signal == 0) signal = rt::ShutdownSignals::wait(0);
    return signal != 0;
  };
  o.listening = [&](std::uint16_t commands) {
    std::cerr << "archangel sim: serving " << a.challenge << ": SSL-Vision to UDP "
              << o.vision.address << ":" << o.vision.port << ", grSim_Packet commands on UDP port " << commands
              << " (" << cfg.field.length << " x " << cfg.field.width << " mm field, origin at its centre"
              << (o.flip ? ", turned half round: the challenge attacks towards -x" : "") << ")";
    if (o.status_port != 0) {
      std::cerr << "; robot status to the commands' sender at UDP port " << o.status_port << " (blue), "
                << o.status_port + 1 << " (yellow)";
    }
    if (o.ssl_port != 0) {
      std::cerr << "; SSL simulation protocol on UDP ports " << o.ssl_port << " (blue), " << o.ssl_port + 1
                << " (yellow)";
    }
    if (o.control_port != 0) std::cerr << "; its simulator control on UDP port " << o.control_port;
    std::cerr << "\n";
  };
  const bool terminal = isatty(STDERR_FILENO) != 0;
  o.progress = progress_line(a, terminal);
  drivers::sim::WireStats stats;
  drivers::sim::Score score;
  try {
    score = drivers::sim::serve_challenge(cfg, o, stats);
  } catch (const std::exception& e) {
    std::cerr << "archangel sim: --serve: " << e.what() << "\n";
    return kExitInput;
  }
  if (o.progress && terminal) std::fprintf(stderr, "\n");
  std::cerr << "archangel sim: " << stats.summary() << "\n";
  if (a.json) {
    std::cout << with_file(score, file) << "\n";
  } else {
    std::cout << score.summary() << "  (seed " << score.seed << ", served)\n";
  }
  if (score.stopped) return stopped_by(signal, score.seconds, a.seconds > 0 ? a.seconds : cfg.challenge->seconds);
  return kExitOk;
}

// --seeds: the challenge over seeds first..first+n-1, lockstep; each seed's score, the headline's
// spread and whether the runs meet the challenge's acceptance. Exit 1 when they do not.
int run_seeds(const SimArgs& a, const LoadedChallenge& loaded) {
  const std::uint64_t first = a.seed_given ? a.seed : 1;
  std::vector<drivers::sim::Score> scores;
  drivers::sim::RunOptions run;
  run.seconds = a.seconds;
  run.vision_hz = a.vision_hz;
  int signal = 0;
  run.should_stop = stop_on_signal(signal);
  const auto scores_json = [&scores] {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& s : scores) j.push_back(nlohmann::json::parse(s.json()));
    return j;
  };
  config::SystemConfig cfg = loaded.cfg;
  for (std::uint32_t k = 0; k < a.seeds; ++k) {
    const std::uint64_t seed = first + k;  // wraps past the largest seed, as seeds do
    cfg.simulation.seed = seed;
    try {
      scores.push_back(drivers::sim::run_challenge(cfg, loaded.table, run));
    } catch (const std::runtime_error& e) {
      std::cerr << "archangel sim: " << loaded.file << ": " << e.what() << "\n";
      return kExitInput;
    }
    if (!a.json) std::cout << "seed " << seed << ": " << scores.back().summary() << "\n" << std::flush;
    if (scores.back().stopped) {
      // The seeds run so far, not judged: the last one did not run its time.
      if (a.json) {
        std::cout << nlohmann::json{{"stopped", true}, {"scores", scores_json()}}.dump(
                         2, ' ', false, nlohmann::json::error_handler_t::replace)
                  << "\n";
      }
      std::fprintf(stderr, "archangel sim: %s: stopped in seed %llu, %u of %u seeds run; not judged\n",
                   rt::ShutdownSignals::name(signal), static_cast<unsigned long long>(seed), k + 1, a.seeds);
      return 128 + signal;
    }
  }
  double low = scores.front().headline();
  double high = low;
  double sum = 0;
  for (const auto& s : scores) {
    low = std::min(low, s.headline());
    high = std::max(high, s.headline());
    sum += s.headline();
  }
  const double mean = sum / static_cast<double>(scores.size());
  const auto& ch = *loaded.cfg.challenge;
  const auto verdict = drivers::sim::judge(ch, scores);
  char limit[96];
  std::snprintf(limit, sizeof limit, "the runs' time limit is not the challenge's %.0f s", ch.seconds);
  const std::string not_judged = limit;  // the one reason judge() gives none
  const std::string& name = scores.front().challenge;
  const std::string what = scores.front().headline_name();
  if (a.json) {
    nlohmann::json j;
    j["challenge"] = name;
    j["challenge_file"] = loaded.file;
    j["first_seed"] = first;
    j["seeds"] = a.seeds;
    j["scores"] = scores_json();
    j["headline"] = {{"what", what}, {"min", low}, {"mean", mean}, {"max", high}};
    if (verdict) {
      j["acceptance"] = {
          {"judged", true}, {"rule", verdict->rule}, {"met", verdict->met()}, {"shortfalls", verdict->shortfalls}};
    } else {
      j["acceptance"] = {{"judged", false}, {"why", not_judged}};
    }
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::printf("%s over %u seeds (%llu to %llu): %s min %g, mean %.2f, max %g\n", name.c_str(), a.seeds,
                static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + a.seeds - 1),
                what.c_str(), low, mean, high);
    if (!verdict) {
      std::printf("acceptance: not judged (%s)\n", not_judged.c_str());
    } else if (verdict->met()) {
      std::printf("acceptance (%s): met in all %u seeds\n", verdict->rule.c_str(), a.seeds);
    } else {
      std::printf("acceptance (%s): NOT met\n", verdict->rule.c_str());
      for (const auto& why : verdict->shortfalls) std::printf("  %s\n", why.c_str());
    }
  }
  return verdict && !verdict->met() ? kExitInput : kExitOk;
}

// Closes an output file; false (and says why) when any of it could not be written (a full disk).
bool closed_whole(std::ofstream& out, const std::string& path) {
  errno = 0;
  out.close();
  if (out) return true;
  std::cerr << "archangel sim: cannot write " << path << (errno != 0 ? std::string(": ") + std::strerror(errno) : "")
            << "\n";
  return false;
}

int run_sim(const SimArgs& a) {
  LoadedChallenge loaded;
  if (const int rc = load_challenge("archangel sim", a.challenge, a.config_dir, a.behaviours,
                                    a.seed_given ? std::optional<std::uint64_t>(a.seed) : std::nullopt, loaded);
      rc != kExitOk) {
    return rc;
  }
  if (a.cameras != 0) loaded.cfg.simulation.cameras = a.cameras;
  if (a.seeds > 0) {
    if (a.realtime || a.serve || !a.record.empty() || !a.trace.empty() || !a.svg.empty()) {
      std::cerr << "archangel sim: --seeds runs lockstep without --realtime, --serve, --record, --trace or --svg\n";
      return kExitUsage;
    }
    return run_seeds(a, loaded);
  }
  if (a.serve) {
    if (a.realtime || !a.record.empty() || !a.trace.empty() || !a.svg.empty() || !a.behaviours.empty()) {
      std::cerr << "archangel sim: --serve runs the world only (the control PC that drives it runs the behaviours): "
                   "without --realtime, --record, --trace, --svg or --behaviours\n";
      return kExitUsage;
    }
    return run_served(a, loaded.file, loaded.cfg);
  }
  const std::string& file = loaded.file;
  config::SystemConfig* cfg = &loaded.cfg;
  const behaviours::Table* table = &loaded.table;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  const auto progress = progress_line(a, terminal);
  if (a.realtime) {
    if (!a.trace.empty() || !a.svg.empty()) {
      std::cerr << "archangel sim: " << (a.trace.empty() ? "--svg" : "--trace")
                << " needs the lockstep run (without --realtime)\n";
      return kExitUsage;
    }
    drivers::sim::RealtimeOptions run;
    run.seconds = a.seconds;
    run.progress = progress;
    return run_realtime(a, file, *cfg, *table, run);
  }
  drivers::sim::RunOptions run;
  run.seconds = a.seconds;
  run.vision_hz = a.vision_hz;
  run.progress = progress;
  int signal = 0;
  run.should_stop = stop_on_signal(signal);
  std::ofstream trace;
  if (!a.trace.empty()) {
    trace.open(a.trace);
    if (!trace) {
      std::cerr << "archangel sim: cannot write " << a.trace << "\n";
      return kExitInput;
    }
    run.trace = &trace;
  }
  std::ofstream svg;
  std::unique_ptr<drivers::sim::SvgPlot> plot;
  if (!a.svg.empty()) {
    svg.open(a.svg);
    if (!svg) {
      std::cerr << "archangel sim: cannot write " << a.svg << "\n";
      return kExitInput;
    }
    plot = std::make_unique<drivers::sim::SvgPlot>(*cfg, *table);
    run.on_cycle = [&plot](double t, const shm::WorldFrame&, const rt::Controller& c, const drivers::sim::Simulator& w) {
      plot->cycle(t, c, w);
    };
  }
  std::unique_ptr<drivers::RecordingWriter> recording;
  std::string recording_path;
  if (!open_recording(a, *cfg, *table, recording, recording_path)) return kExitInput;
  run.record = recording.get();
  drivers::sim::Score score;
  try {
    score = drivers::sim::run_challenge(*cfg, *table, run);
  } catch (const std::runtime_error& e) {
    std::cerr << "\narchangel sim: " << file << ": " << e.what() << "\n";
    return kExitInput;
  }
  if (run.progress && terminal) std::fprintf(stderr, "\n");
  bool written = true;
  if (!a.trace.empty() && !closed_whole(trace, a.trace)) written = false;
  if (plot) {
    svg << plot->finish(score.summary() + " (seed " + std::to_string(score.seed) + ")");
    if (closed_whole(svg, a.svg)) {
      std::cerr << "archangel sim: the run's picture is in " << a.svg << " (open it in a browser)\n";
    } else {
      written = false;
    }
  }
  const bool recorded = close_recording(recording.get(), recording_path, a, file);
  if (a.json) {
    std::cout << with_file(score, file) << "\n";
  } else {
    std::cout << score.summary() << "  (seed " << score.seed << ")\n";
  }
  if (score.stopped) {
    return stopped_by(signal, score.seconds, a.seconds > 0 ? a.seconds : cfg->challenge->seconds);
  }
  return recorded && written ? kExitOk : kExitInput;
}

}  // namespace

void add_sim(CLI::App& app, Runner& run) {
  auto a = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim", "run a thesis challenge in the simulator and print its score");
  cmd->add_option("--challenge", a->challenge,
                  "racetrack, treasure_hunt, treasure_hunt_tank, obstacle_run, goal_scoring, goal_scoring_keeper, "
                  "goal_scoring_ssl, passing, or a challenge file")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed (placements, vision noise)")->check(whole_number())->each([a](const std::string&) {
    a->seed_given = true;
  });
  cmd->add_option("--seconds", a->seconds, "simulated seconds (default: the challenge's; at most a day, as in a challenge file)")
      ->check(positive_seconds(86400));
  cmd->add_option("--seeds", a->seeds,
                  "run that many seeds (from --seed, default 1) and say whether they meet the challenge's acceptance "
                  "(exit 1 when they do not)")
      ->check(CLI::Range(1U, 10000U));
  cmd->add_option("--behaviours", a->behaviours, "behaviour files or directories to run instead of the shipped ones");
  cmd->add_option("--config-dir", a->config_dir, "where config/challenges lives (default: found from the binary)")
      ->check(existing_directory());
  cmd->add_option("--vision-hz", a->vision_hz, "camera frame rate (default: the configuration's, 30)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--cameras", a->cameras,
                  "1: the one angled camera; 2, 4, 6 or 8: overhead cameras in a grid over the field, each seeing "
                  "into its neighbours' cells, their views merged as SSL-Vision's are (default: the configuration's, 1)")
      ->check(CLI::IsMember({1U, 2U, 4U, 6U, 8U}));
  cmd->add_flag("--json", a->json, "print the score as JSON");
  cmd->add_option("--trace", a->trace, "write a CSV line per robot per control cycle (pose, ball, path, state, intent)");
  cmd->add_option("--svg", a->svg,
                  "draw the run into this SVG file: the field, the ball's path, each robot's path coloured by the "
                  "behaviour that drove it, and what the behaviours drew (draw_env)");
  cmd->add_option("--record", a->record,
                  "write every control cycle (its time, the frame it used, each robot's command and decision) into "
                  "this recording (a directory: a new file in it, archangel-YYYYMMDD-HHMMSS-PID.rec); it prints the "
                  "`archangel replay` command that checks it bit for bit");
  cmd->add_flag("--progress", a->progress, "print a progress line every 10 simulated seconds");
  cmd->add_flag("--realtime", a->realtime,
                "run at real speed with the real threads (control and sender threads, SCHED_FIFO when allowed); "
                "SIGINT/SIGTERM stop every robot and print the statistics");
  CLI::Option* serve = cmd->add_flag("--serve", a->serve,
                "run the challenge's world in real time behind grSim's protocol and the SSL simulation protocol: "
                "SSL-Vision datagrams out, grSim_Packet or RobotControl commands in, for a control PC's "
                "configuration (config/control-pc.xml) to drive");
  cmd->add_option("--vision-to", a->vision_to, "--serve: where the SSL-Vision datagrams go (default 127.0.0.1:10020)")
      ->needs(serve);
  cmd->add_option("--commands-port", a->commands_port,
                  "--serve: the UDP port grSim_Packet commands come to (default 20011; 0: a free one, said)")
      ->needs(serve);
  cmd->add_option("--status-port", a->status_port,
                  "--serve: grSim's robot status goes to the commands' sender at this port for blue, the next for "
                  "yellow (default 30011; 0: not sent)")
      ->check(CLI::Range(0, 65534))
      ->needs(serve);
  cmd->add_option("--ssl-port", a->ssl_port,
                  "--serve: the SSL simulation protocol's RobotControl comes to this UDP port for blue, the next "
                  "for yellow, each answered (default 10301; 0: none)")
      ->check(CLI::Range(0, 65534))
      ->needs(serve);
  cmd->add_flag("--flip", a->flip,
                "--serve: the vision frame turned half round, the challenge attacking towards SSL-Vision's -x "
                "(for a configuration with <vision flip=\"true\">)")
      ->needs(serve);
  cmd->add_option("--control-port", a->control_port,
                  "--serve: the SSL simulation protocol's SimulatorCommand (teleports of the ball and the robots) "
                  "comes to this UDP port, each answered (default 10300; 0: none)")
      ->needs(serve);
  cmd->callback([a, &run] { run = [a] { return run_sim(*a); }; });
}

}  // namespace archangel::cli
