#include "archangel/rt/signals.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>

#include "archangel/rt/clock.hpp"

namespace archangel::rt {

namespace {
sigset_t shutdown_set() noexcept {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

// The process's name (/proc/PID/comm), or "" when it has gone.
std::string command_of(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}
}  // namespace

void ShutdownSignals::block() noexcept {
  const sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ReceivedSignal ShutdownSignals::receive(std::int64_t timeout_ns) noexcept {
  const sigset_t set = shutdown_set();
  const timespec ts = to_timespec(timeout_ns < 0 ? 0 : timeout_ns);
  siginfo_t info{};
  const int sig = sigtimedwait(&set, &info, &ts);
  if (sig <= 0) return {};  // EAGAIN (timeout) or EINTR: none
  // A signal a process sent (kill, sigqueue, tgkill) has si_code <= 0 and names its sender.
  return {sig, info.si_code <= 0 ? static_cast<int>(info.si_pid) : 0};
}

int ShutdownSignals::wait(std::int64_t timeout_ns) noexcept { return receive(timeout_ns).number; }

const char* ShutdownSignals::name(int sig) noexcept {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

std::string ShutdownSignals::describe(const ReceivedSignal& s) {
  std::string text = name(s.number);
  if (s.pid <= 0) return text;
  if (s.pid == ::getpid()) return text + " from this process";
  text += " from pid " + std::to_string(s.pid);
  if (const std::string command = command_of(s.pid); !command.empty()) text += " (" + command + ")";
  return text;
}

bool ShutdownSignals::from_roudi(const ReceivedSignal& s) {
  if (s.pid <= 0 || s.pid == ::getpid()) return false;
  std::string command = command_of(s.pid);
  std::transform(command.begin(), command.end(), command.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return command.find("roudi") != std::string::npos;
}

}  // namespace archangel::rt
