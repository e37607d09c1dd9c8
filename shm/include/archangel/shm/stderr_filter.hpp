#pragma once
// iceoryx 2.0 writes every failed POSIX call of its own as a line on std::cerr, with no way to turn
// it off. Once RouDi is gone (SIGKILLed, OOM-killed, crashed) each connected process's keep-alive
// fails every 300 ms, two lines each time, for as long as the process runs: seven lines a second
// in the service's journal, hiding what the process itself says. This filter sits on std::cerr and
// shows each distinct iceoryx error line once; a repeat is counted, and the count is said at most
// once a window (and when the process's Middleware ends). Every other line passes as written.
// iceoryx's logger writes to std::clog, in colour whether or not stderr is a terminal: on std::clog
// a second filter takes the colours out when it is not (the journal, a log file).
//
// Threads: any thread may write to std::cerr through it (a mutex; the RT threads write nothing to
// std::cerr). A line is held until its newline (iceoryx writes one line in many pieces, each
// flushed, as std::cerr is unit-buffered); a partial line that cannot be iceoryx's is passed on at
// once, at the flush, and other threads' lines wait for its newline: lines of two threads are
// never mixed (std::cerr alone mixes their pieces).
#include <cstdint>
#include <mutex>
#include <streambuf>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace archangel::shm {

class RepeatedErrorFilter final : public std::streambuf {
 public:
  using Clock = std::int64_t (*)();  // monotonic nanoseconds
  static constexpr std::int64_t kWindowNs = 60'000'000'000;

  // `out`: where the lines go (std::cerr's own buffer, when installed); not owned, not null.
  // `plain`: every line loses its colour (ANSI SGR sequences, ESC [ ... m).
  explicit RepeatedErrorFilter(std::streambuf* out, std::int64_t window_ns = kWindowNs, Clock clock = nullptr,
                               bool plain = false);

  // A whole line (without its newline) that iceoryx writes for a failed call: its POSIX-call
  // wrapper's `FILE:LINE { FUNCTION -> CALL }  :::  [ ERRNO ]  TEXT`, or an `internal logic error
  // in ...` of its IPC channels.
  [[nodiscard]] static bool is_iceoryx_error(std::string_view line) noexcept;
  // `text` without its ANSI SGR sequences.
  [[nodiscard]] static std::string without_colours(std::string_view text);

  // Says how many repeats were not shown since it last said so (nothing when none), and writes out
  // what any thread left without a newline.
  void summarise();

  [[nodiscard]] std::uint64_t suppressed_total() const;

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int sync() override;

 private:
  struct Pending {
    std::thread::id thread;
    std::string text;
    bool passing = false;  // the start of this line is written already: the rest follows as it comes
  };
  Pending& pending_of_this_thread();
  void put(std::string_view s);
  void end_line(Pending& p);
  void write_line(std::thread::id by, std::string_view line);
  void release_queued();
  void emit(std::string_view s);
  void say_suppressed(std::thread::id by, std::int64_t now);
  [[nodiscard]] std::int64_t now() const;

  std::streambuf* out_;
  std::int64_t window_ns_;
  Clock clock_;
  bool plain_;
  mutable std::mutex mutex_;
  std::vector<Pending> pending_;
  std::vector<std::string> shown_;  // iceoryx error lines shown once (at most kRemembered)
  std::uint64_t suppressed_ = 0;    // since last said
  std::uint64_t suppressed_total_ = 0;
  std::int64_t window_start_ = 0;   // of the first repeat not said yet
  std::thread::id passer_;          // the thread part-way through a line written piece by piece
  std::string queued_;              // whole lines of other threads, to follow that line
  static constexpr std::size_t kRemembered = 32;
  static constexpr std::size_t kQueueBytes = 8192;  // past it, written at once (a line never ended)
};

// Puts one RepeatedErrorFilter on std::cerr, and one on std::clog that takes colours out when
// stderr is not a terminal, once per process (later calls return the same std::cerr one). The
// Middleware does it before iceoryx's runtime starts, and summarises at its end.
RepeatedErrorFilter& filter_iceoryx_output();

}  // namespace archangel::shm
