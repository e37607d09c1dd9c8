// `archangel sim`: run a thesis challenge in the simulator and print its score.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/challenge.hpp>

#include "commands.hpp"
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
  std::uint32_t vision_hz = 0;
};

int run_sim(const SimArgs& a) {
  const std::string file = find_challenge(a.challenge, a.config_dir);
  if (file.empty()) {
    std::cerr << "archangel sim: no challenge '" << a.challenge << "'; expected one of: " << list_challenges(a.config_dir)
              << " (or a path to a challenge file)\n";
    return kExitUsage;
  }
  config::Diagnostics diags;
  auto cfg = config::load_config(file, diags);
  if (!cfg) {
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    return kExitInput;
  }
  if (!cfg->challenge) {
    std::cerr << file << ": error: not a challenge: expected a <challenge> element\n";
    return kExitInput;
  }
  if (a.seed_given) cfg->simulation.seed = a.seed;
  if (!a.behaviours.empty()) cfg->behaviour_paths = a.behaviours;
  behaviours::CheckOptions options;
  for (const auto& r : cfg->robots) {
    if (!r.root.empty()) options.roots.push_back(r.root);
  }
  const auto set = behaviours::load_behaviour_set(cfg->behaviour_paths, diags);
  const auto table = behaviours::compile(set, diags, options);
  if (!table) {
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    return kExitInput;
  }
  drivers::sim::RunOptions run;
  run.seconds = a.seconds;
  run.vision_hz = a.vision_hz;
  // On a terminal the progress line rewrites itself; into a file or pipe it is one line each.
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (a.progress || (!a.json && terminal)) {
    run.progress = [terminal](double t, const drivers::sim::Score& s) {
      std::fprintf(stderr, terminal ? "\r[%6.0f s] %s\033[K" : "[%6.0f s] %s\n", t, s.summary().c_str());
      std::fflush(stderr);
    };
  }
  std::ofstream trace;
  if (!a.trace.empty()) {
    trace.open(a.trace);
    if (!trace) {
      std::cerr << "archangel sim: cannot write " << a.trace << "\n";
      return kExitInput;
    }
    run.trace = &trace;
  }
  drivers::sim::Score score;
  try {
    score = drivers::sim::run_challenge(*cfg, *table, run);
  } catch (const std::runtime_error& e) {
    std::cerr << "\narchangel sim: " << file << ": " << e.what() << "\n";
    return kExitInput;
  }
  if (run.progress && terminal) std::fprintf(stderr, "\n");
  if (a.json) {
    std::cout << score.json() << "\n";
  } else {
    std::cout << score.summary() << "  (seed " << score.seed << ")\n";
  }
  return kExitOk;
}

}  // namespace

void add_sim(CLI::App& app, Runner& run) {
  auto a = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim", "run a thesis challenge in the simulator (lockstep) and print its score");
  cmd->add_option("--challenge", a->challenge,
                  "racetrack, treasure_hunt, treasure_hunt_tank, obstacle_run, goal_scoring, goal_scoring_keeper, "
                  "passing, or a challenge file")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed (placements, vision noise)")->each([a](const std::string&) {
    a->seed_given = true;
  });
  cmd->add_option("--seconds", a->seconds, "simulated seconds (default: the challenge's)")->check(CLI::PositiveNumber);
  cmd->add_option("--behaviours", a->behaviours, "behaviour files or directories to run instead of the shipped ones");
  cmd->add_option("--config-dir", a->config_dir, "where config/challenges lives (default: found from the binary)");
  cmd->add_option("--vision-hz", a->vision_hz, "camera frame rate (default: the configuration's, 30)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--json", a->json, "print the score as JSON");
  cmd->add_option("--trace", a->trace, "write a CSV line per robot per control cycle (pose, ball, path, state, intent)");
  cmd->add_flag("--progress", a->progress, "print a progress line every 10 simulated seconds");
  cmd->callback([a, &run] { run = [a] { return run_sim(*a); }; });
}

}  // namespace archangel::cli
