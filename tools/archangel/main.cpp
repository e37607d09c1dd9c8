// archangel: the command line of Archangel RT. The subcommands live in their own files; this file
// only builds the parser and maps CLI11's outcomes to the documented exit codes.
#include <CLI/CLI.hpp>

#include <cctype>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include <string>
#include <string_view>
#include <vector>

#include <archangel/config/diagnostics.hpp>

#include "commands.hpp"

namespace {

// The option of `app` a mistyped `name` (with its dashes) most likely meant: the nearest by edit
// distance, else the only one it begins; "" for none.
std::string nearest_option(const CLI::App& app, std::string_view name) {
  std::vector<std::string> full;
  std::vector<std::string_view> bare;  // without their dashes: "-j" is not near "-h"
  for (const auto* opt : app.get_options()) {
    for (const auto& n : opt->get_lnames()) full.push_back("--" + n);
    for (const auto& n : opt->get_snames()) full.push_back("-" + n);
  }
  for (const auto& f : full) bare.push_back(std::string_view(f).substr(f.find_first_not_of('-')));
  const std::string_view typed = name.substr(std::min(name.size(), name.find_first_not_of('-')));
  std::size_t budget = 1'000'000;  // letter pairs: a command has a few dozen short option names
  const std::string near = archangel::config::nearest_name(typed, bare, budget);
  std::string begun;
  int begins = 0;
  for (std::size_t i = 0; i < bare.size(); ++i) {
    if (!near.empty() && bare[i] == near) return full[i];
    if (typed.size() >= 2 && bare[i].size() > typed.size() && bare[i].substr(0, typed.size()) == typed) {
      begun = full[i];
      ++begins;
    }
  }
  return begins == 1 ? begun : std::string();
}

// What a usage error says: the command it is in, the nearest command or option to a mistyped one,
// and where to read more.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
  // The command is the first word that is not an option (the top level takes no option values).
  int at = 1;
  for (; at < argc && argv[at][0] == '-'; ++at) {
    const std::string name(std::string_view(argv[at]).substr(0, std::string_view(argv[at]).find('=')));
    if (app.get_option_no_throw(name) == nullptr) {
      const std::string near = nearest_option(app, name);
      return "archangel: unknown option '" + name + "'" +
             (near.empty() ? std::string(": a command's options follow its name (archangel COMMAND --option)")
                           : archangel::config::did_you_mean_text(near)) +
             "\nRun 'archangel --help' for usage.\n";
    }
  }
  const CLI::App* command = nullptr;
  if (at < argc) {
    std::vector<std::string_view> names;
    std::string known;
    for (const auto* sub : subcommands) {
      if (sub->get_name() == argv[at]) command = sub;
      known += (names.empty() ? "" : names.size() + 1 == subcommands.size() ? " or " : ", ") + sub->get_name();
      names.emplace_back(sub->get_name());
    }
    if (command == nullptr) {
      std::size_t budget = 1'000'000;  // letter pairs: the names are a few short words
      return "archangel: unknown command '" + std::string(argv[at]) + "': expected " + known +
             archangel::config::did_you_mean_text(archangel::config::nearest_name(argv[at], names, budget)) +
             "\nRun 'archangel --help' for usage.\n";
    }
  }
  if (command == nullptr) return "archangel: " + std::string(e.what()) + "\nRun 'archangel --help' for usage.\n";
  const std::string prefix = "archangel " + command->get_name();
  const std::string help = "\nRun '" + prefix + " --help' for its options.\n";
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    for (int i = at + 1; i < argc; ++i) {
      const std::string_view word = argv[i];
      if (word == "--") break;
      const bool number = word.size() > 1 && (std::isdigit(static_cast<unsigned char>(word[1])) != 0 || word[1] == '.');
      if (word.size() < 2 || word[0] != '-' || number) continue;
      const std::string name(word.substr(0, word.find('=')));
      if (command->get_option_no_throw(name) != nullptr) continue;
      return prefix + ": unknown option '" + name + "'" +
             archangel::config::did_you_mean_text(nearest_option(*command, name)) + help;
    }
  }
  return prefix + ": " + e.what() + help;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace archangel::cli;
  // A file size limit (ulimit -f, a service's LimitFSIZE=) fails the write that passes it (EFBIG),
  // said as any failed write is (a recording ends, whole, and the robots run on), instead of ending
  // the process, the daemon's robots with it, by SIGXFSZ.
  (void)std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "Archangel RT: real-time behaviour-based control for globally seen mobile robots.\n"
      "Behaviours are XML (thesis appendix A); see docs/behaviour-language.md.",
      "archangel"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_line());
  app.footer("Exit status: 0 success, 1 the input has errors, 2 usage error.\n"
             "Run 'archangel COMMAND --help' for one command's options.");
  Runner run;
  add_check(app, run);
  add_flatten(app, run);
  add_sim(app, run);
  add_bench_loop(app, run);
  add_daemon(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << usage_error(app, e, argc, argv);
    return kExitUsage;
  }
  int status = kExitUsage;
  try {
    if (run) status = run();
  } catch (const std::bad_alloc&) {
    // Not a fault of the input or of the code: the process may not have the memory it asked for.
    std::cerr << "archangel: out of memory: the command needed more memory than this process may use "
                 "(see ulimit -v, or the service's MemoryMax)\n";
    return 70;
  } catch (const std::exception& e) {
    // Our code is wrong, not the user's input: say so plainly.
    std::cerr << "archangel: internal error: " << e.what() << "\n";
    return 70;  // EX_SOFTWARE
  }
  // What was printed must have reached its file: a full disk or a closed device is an error, not
  // a silently cut report or table dump.
  errno = 0;
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    std::cerr << "archangel: cannot write the standard output" << (errno != 0 ? std::string(": ") + std::strerror(errno) : "")
              << "\n";
    if (status == kExitOk) status = kExitInput;
  }
  return status;
}
