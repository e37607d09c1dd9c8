#pragma once
// Runs a program with arguments (no shell), capturing stdout and stderr and the exit status.
#include <string>
#include <vector>

namespace archangel::test {

struct ProcessResult {
  int status = -1;  // exit code, or 128 + signal
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& stdin_data = {});

}  // namespace archangel::test
