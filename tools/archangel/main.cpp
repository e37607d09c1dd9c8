// archangel: the command line of Archangel RT. The subcommands live in their own files; this file
// only builds the parser and maps CLI11's outcomes to the documented exit codes.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace archangel::cli;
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
    std::cerr << "archangel: " << e.what() << "\nRun 'archangel --help' for usage.\n";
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
