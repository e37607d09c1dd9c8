#include "run_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

extern char** environ;

namespace archangel::test {

namespace {

ProcessResult run(const std::vector<std::string>& argv, const std::string& stdin_data, std::vector<WhileRunning> events) {
  int out_pipe[2];
  int err_pipe[2];
  int in_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0 || pipe2(in_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  close(in_pipe[0]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    close(in_pipe[1]);
    throw std::runtime_error("posix_spawn failed for " + argv[0]);
  }
  if (!stdin_data.empty()) {
    const ssize_t n = write(in_pipe[1], stdin_data.data(), stdin_data.size());
    (void)n;
  }
  close(in_pipe[1]);
  ProcessResult r;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  timespec started{};
  clock_gettime(CLOCK_MONOTONIC, &started);
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.after_ms < b.after_ms; });
  std::size_t next = 0;
  while (open_fds > 0) {
    int timeout = -1;
    while (next < events.size()) {
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const long elapsed = (now.tv_sec - started.tv_sec) * 1000 + (now.tv_nsec - started.tv_nsec) / 1'000'000;
      if (elapsed < events[next].after_ms) {
        timeout = static_cast<int>(events[next].after_ms - elapsed);
        break;
      }
      events[next++].act(static_cast<int>(pid));
    }
    const int ready = poll(fds, 2, timeout);
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (ready == 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
        continue;
      }
      (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
    }
  }
  int status = 0;
  struct rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.max_rss_kb = usage.ru_maxrss;
  return r;
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& stdin_data, int signal,
                          int signal_after_ms) {
  std::vector<WhileRunning> events;
  if (signal != 0) events.push_back({signal_after_ms, [signal](int pid) { kill(pid, signal); }});
  return run(argv, stdin_data, std::move(events));
}

ProcessResult run_process(const std::vector<std::string>& argv, std::vector<WhileRunning> events) {
  return run(argv, {}, std::move(events));
}

}  // namespace archangel::test
