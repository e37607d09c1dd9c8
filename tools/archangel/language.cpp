// `archangel check` and `archangel flatten`: the offline tools of behaviour authors (and `check --config`,
// of whoever deploys a configuration).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <archangel/behaviours/check.hpp>
#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/control_pc.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/shm/middleware.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "paths.hpp"

namespace archangel::cli {

namespace {

using behaviours::CheckOptions;
using behaviours::SetStats;
using config::DiagnosticFormat;
using config::Diagnostics;

std::string path_text(const std::vector<std::string>& p) {
  std::string s;
  for (const auto& x : p) s += (s.empty() ? "" : " > ") + x;
  return s;
}

void print_stats(std::ostream& out, const SetStats& s) {
  out << "files " << s.files << ", behaviours " << s.behaviours << ", states " << s.states << ", conditions "
      << s.conditions << ", tests " << s.tests << " (" << s.distinct_tests << " distinct), positions "
      << s.distinct_positions << " distinct, actions " << s.actions << ", transitions " << s.transitions
      << ", draw primitives " << s.draw_items << "\n";
  out << "roots:";
  for (const auto& r : s.roots) out << " " << r;
  out << "\n";
  if (!s.worst.not_computed.empty()) {
    out << "worst case per robot per cycle: not computed: " << s.worst.not_computed << "\n";
    return;
  }
  out << "worst case per robot per cycle: " << s.worst.tests << " tests, " << s.worst.positions << " positions, "
      << s.worst.actions << " actions, " << s.worst.candidates << " candidates (path " << path_text(s.worst.path)
      << ")\n";
}

nlohmann::json stats_json(const SetStats& s) {
  nlohmann::json worst = {{"tests", s.worst.tests},
                          {"positions", s.worst.positions},
                          {"actions", s.worst.actions},
                          {"candidates", s.worst.candidates},
                          {"path", s.worst.path}};
  if (!s.worst.not_computed.empty()) worst = {{"not_computed", s.worst.not_computed}};
  return {{"files", s.files},
          {"behaviours", s.behaviours},
          {"states", s.states},
          {"conditions", s.conditions},
          {"tests", s.tests},
          {"distinct_tests", s.distinct_tests},
          {"distinct_positions", s.distinct_positions},
          {"actions", s.actions},
          {"transitions", s.transitions},
          {"draw_primitives", s.draw_items},
          {"roots", s.roots},
          {"worst_case", worst}};
}

struct CheckArgs {
  std::vector<std::string> paths;
  std::string config;  // check: a daemon configuration, with its behaviours (or `paths` instead)
  std::vector<std::string> roots;
  bool werror = false;
  bool stats = false;
  bool machine = false;  // check --config: judge this machine as the configuration's control PC
  std::string format = "gcc";  // gcc or json (checked by the option)
};

int report(const Diagnostics& diags, const CheckArgs& a, const SetStats* stats) {
  if (a.format == "json") {
    std::ostringstream s;
    config::write_diagnostics(s, diags, DiagnosticFormat::json);
    auto doc = nlohmann::json::parse(s.str());
    if (stats != nullptr) doc["stats"] = stats_json(*stats);
    std::cout << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    config::write_diagnostics(std::cerr, diags, DiagnosticFormat::gcc);
    if (diags.errors() + diags.warnings() != 0) {
      std::cerr << diags.errors() << " error(s), " << diags.warnings() << " warning(s)\n";
    }
    if (stats != nullptr) print_stats(std::cout, *stats);
  }
  if (diags.has_errors()) return kExitInput;
  if (a.werror && diags.warnings() != 0) return kExitInput;
  return kExitOk;
}

void add_common(CLI::App* cmd, CheckArgs& a) {
  cmd->add_option("--root", a.roots,
                  "behaviour a robot starts from (repeatable; default: every behaviour no list refers to)");
  cmd->add_flag("--werror", a.werror, "treat warnings as errors (exit 1)");
  // A string checked against its names: CLI11 would print an enum's values as raw bytes in the help
  // and in the error for a wrong name.
  cmd->add_option("--format", a.format, "diagnostics format: gcc (file:line:col: ..., on stderr) or json (stdout)")
      ->transform(CLI::IsMember({"gcc", "json"}, CLI::ignore_case));
}

// check --config: the configuration (and what it includes), its behaviours (or `paths` instead)
// for its robots, and what the daemon would refuse at start-up, all as diagnostics; nothing is
// started or opened.
int check_configuration(const CheckArgs& a) {
  Diagnostics diags;
  // The configuration file: the first file load_config registers (the reader reads it first).
  const config::Location top{static_cast<std::uint32_t>(diags.file_count()), 0, 0};
  const auto cfg = config::load_config(a.config, diags, {.behaviours = a.paths.empty()});
  if (!cfg) return report(diags, a, nullptr);
  std::optional<behaviours::Table> table;
  behaviours::CheckResult checked;
  bool from_xml = false;  // the checker ran: its statistics are there for --stats
  if (a.paths.empty() && !cfg->table_file.empty()) {
    std::string why;
    table = behaviours::read_table_file(cfg->table_file, why);
    if (!table) {
      const std::string prefix = cfg->table_file + ": ";
      if (why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
      diags.error({diags.add_file(cfg->table_file), 0, 0}, "table-file", why);
    } else if (a.stats) {
      // The statistics and the work bound are the checker's, of the XML a table was made from.
      diags.note({diags.add_file(cfg->table_file), 0, 0}, "no-stats",
                 "--stats: a table file has no statistics of its own: check the behaviours it was flattened from "
                 "(archangel check --stats DIR), or give them as PATH");
    }
  } else if (a.paths.empty() && cfg->behaviour_paths.empty()) {
    diags.error(top, "no-behaviours", "no behaviours: expected <behaviours path=\"...\"/> or <table file=\"...\"/>");
  } else {
    const auto set = behaviours::load_behaviour_set(a.paths.empty() ? cfg->behaviour_paths : a.paths, diags);
    // A robot's root that is not in the set is said at its <robot> (below), not as the checker's
    // unlocated root: the checker gets the roots that are there.
    CheckOptions options = check_options(*cfg);
    std::erase_if(options.roots, [&](const std::string& root) {
      return std::none_of(set.behaviours.begin(), set.behaviours.end(), [&](const auto& b) { return b.name == root; });
    });
    options.roots.insert(options.roots.end(), a.roots.begin(), a.roots.end());
    table = behaviours::compile(set, diags, options, &checked);
    from_xml = true;
  }
  if (table) {
    for (const auto& p : drivers::configuration_problems(*cfg, *table)) {
      diags.error(p.where.value_or(top), "daemon-refuses", p.message);
    }
  }
  for (const auto& w : drivers::configuration_warnings(*cfg)) {
    if (w.warning == drivers::ConfigurationProblem::Warning::status_port_shared) {
      diags.warning(w.where.value_or(top), "status-port-shared", w.message);
    } else {
      diags.warning(w.where.value_or(top), "link-time", w.message);
    }
  }
  // A fact of the machine the check runs on (the control PC, before a restart): a CPU it does not
  // have, where the daemon would run the thread unpinned.
  const auto no_such_cpu = [&](const char* attribute, int cpu, const char* threads) {
    const auto problem = cpu < 0 ? std::nullopt : rt::cpu_unusable(cpu);
    if (!problem) return;
    diags.warning(top, "no-such-cpu",
                  std::string("<control ") + attribute + "=\"" + std::to_string(cpu) + "\">: " + problem->text +
                      ": the daemon would run its " + threads + " unpinned, on any CPU");
  };
  no_such_cpu("cpu", cfg->control.cpu, "control thread");
  no_such_cpu("sender_cpu", cfg->control.sender_cpu, "sender threads");
  if (a.machine) {
    // The machine the check runs on, judged as this configuration's control PC: what the daemon's
    // start-up summary would say, before the robots (docs/deployment.md section 2).
    const rt::MachineFacts m = rt::read_machine(cfg->control.cpu);
    diags.note(top, "machine", "this machine: " + rt::describe_facts(m));
    for (const auto& s : rt::machine_shortfalls(m, cfg->control.cpu)) {
      diags.warning(top, "machine", "unlike a control PC (docs/deployment.md section 2): " + s);
    }
    // What `run` would refuse at start on this machine: its own RouDi without room (/dev/shm, a
    // file size limit).
    if (cfg->shm.roudi == config::RouDiMode::in_process) {
      if (const std::string room = shm::Middleware::in_process_room(shm::MiddlewareConfig{}); !room.empty()) {
        diags.warning(top, "machine", "<shm roudi=\"in_process\">: " + room);
      }
    }
  }
  return report(diags, a, a.stats && from_xml ? &checked.stats : nullptr);
}

}  // namespace

void add_check(CLI::App& app, Runner& run) {
  auto a = std::make_shared<CheckArgs>();
  auto* cmd = app.add_subcommand("check", "check behaviour XML files and directories (all *.xml below), or a "
                                          "daemon configuration with its behaviours (--config)");
  auto* paths = cmd->add_option("PATH", a->paths, "behaviour files or directories; together they form one set");
  auto* config = cmd->add_option("--config", a->config,
                                 "a system configuration: checked with what it includes and its behaviours (PATH "
                                 "instead, when given) as `archangel run` would load them, and what the daemon "
                                 "would refuse at start-up; no device, network or shared memory is touched");
  add_common(cmd, *a);
  cmd->add_flag("--stats", a->stats, "print the set's size and the bound on the work one cycle can do");
  cmd->add_flag("--machine", a->machine,
                "with --config: judge the machine the check runs on as the configuration's control PC "
                "(docs/deployment.md section 2): each way it differs is a warning")
      ->needs(config);
  cmd->callback([a, &run, paths, config] {
    if (paths->count() == 0 && config->count() == 0) throw CLI::RequiredError("PATH or --config");
    run = [a] {
      if (!a->config.empty()) return check_configuration(*a);
      Diagnostics diags;
      const auto set = behaviours::load_behaviour_set(a->paths, diags);
      CheckOptions options;
      options.roots = a->roots;
      // Flattened as well (and the table dropped): a set can pass every rule and still not fit
      // one table, which flatten and run would refuse.
      behaviours::CheckResult result;
      (void)behaviours::compile(set, diags, options, &result);
      return report(diags, *a, a->stats ? &result.stats : nullptr);
    };
  });
}

void add_flatten(CLI::App& app, Runner& run) {
  struct Args : CheckArgs {
    std::string output;
    std::string dump;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "flatten",
      "flatten a behaviour set into a table file (-o), or print a readable dump (--dump) of a set or a table file");
  cmd->add_option("PATH", a->paths, "behaviour files or directories, or one table file with --dump")->required();
  cmd->add_option("-o,--output", a->output, "table file to write");
  cmd->add_option("--dump", a->dump, "print the table as text (stable, diffable) or json")
      ->check(CLI::IsMember({"text", "json"}));
  add_common(cmd, *a);
  cmd->callback([a, &run] {
    if (a->output.empty() && a->dump.empty()) {
      throw CLI::RequiredError("flatten: -o FILE or --dump text|json");  // "... is required"
    }
    run = [a] {
      std::optional<behaviours::Table> table;
      // One table file with --dump: load it (checked like any untrusted input) instead of compiling.
      if (a->paths.size() == 1 && !a->dump.empty() && behaviours::is_table_file(a->paths[0])) {
        std::string why;
        table = behaviours::read_table_file(a->paths[0], why);
        if (!table) {
          std::cerr << why << "\n";
          return kExitInput;
        }
      }
      if (!table) {
        Diagnostics diags;
        const auto set = behaviours::load_behaviour_set(a->paths, diags);
        CheckOptions options;
        options.roots = a->roots;
        table = behaviours::compile(set, diags, options);
        CheckArgs quiet = *a;
        quiet.stats = false;
        const int status = report(diags, quiet, nullptr);
        if (status != kExitOk || !table) return status == kExitOk ? kExitInput : status;
      }
      if (!a->output.empty()) {
        std::string why;
        if (!behaviours::write_table_file(a->output, *table, why)) {
          std::cerr << why << "\n";
          return kExitInput;
        }
      }
      if (a->dump == "text") behaviours::dump_text(std::cout, *table);
      if (a->dump == "json") std::cout << behaviours::dump_json(*table) << "\n";
      return kExitOk;
    };
  });
}

}  // namespace archangel::cli
