#pragma once
// Runs a program with arguments (no shell), capturing stdout and stderr and the exit status.
#include <functional>
#include <string>
#include <vector>

namespace archangel::test {

struct ProcessResult {
  int status = -1;  // exit code, or 128 + signal
  std::string out;
  std::string err;
  long max_rss_kb = 0;  // its peak resident memory (getrusage's ru_maxrss)
};

// With `signal` != 0 the process is sent that signal once, `signal_after_ms` after it started.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& stdin_data = {}, int signal = 0,
                          int signal_after_ms = 0);

// Things to do while it runs, each once, `after_ms` after it started (in order of after_ms), given
// its pid: send it a signal, change a file it reads.
struct WhileRunning {
  int after_ms = 0;
  std::function<void(int pid)> act;
};
ProcessResult run_process(const std::vector<std::string>& argv, std::vector<WhileRunning> events);

}  // namespace archangel::test
