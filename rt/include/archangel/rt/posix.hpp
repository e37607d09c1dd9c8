#pragma once
// The one helper every POSIX call of rt/ goes through (STYLE 3): retries EINTR and keeps errno so
// a start-up error can say which call failed and why (strerror). Hot-path callers only look at the
// result; start-up callers turn it into a message.
#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>

namespace archangel::rt {

// `call()` again while it fails with EINTR. Returns its last result; errno is as it left it.
template <typename F>
auto retry_eintr(F&& call) noexcept(noexcept(call())) -> decltype(call()) {
  while (true) {
    const auto r = call();
    if (!(r == -1 && errno == EINTR)) return r;
  }
}

// "what: strerror(err)" for start-up messages.
inline std::string errno_message(std::string_view what, int err) {
  return std::string(what) + ": " + std::strerror(err);
}

}  // namespace archangel::rt
