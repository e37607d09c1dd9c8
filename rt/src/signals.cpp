#include "archangel/rt/signals.hpp"

#include <pthread.h>
#include <signal.h>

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
}  // namespace

void ShutdownSignals::block() noexcept {
  const sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int ShutdownSignals::wait(std::int64_t timeout_ns) noexcept {
  const sigset_t set = shutdown_set();
  const timespec ts = to_timespec(timeout_ns < 0 ? 0 : timeout_ns);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;  // EAGAIN (timeout) or EINTR: none
}

const char* ShutdownSignals::name(int sig) noexcept {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

}  // namespace archangel::rt
