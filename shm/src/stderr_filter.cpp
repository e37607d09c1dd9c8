#include "archangel/shm/stderr_filter.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace archangel::shm {

namespace {

constexpr std::string_view kPosixCall = " }  :::  [ ";         // iceoryx's posix_call.inl error line
constexpr std::string_view kLogicError = "internal logic error in ";  // its IPC channels' (unix_domain_socket.cpp ...)

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// A line begun but not ended that may still turn out to be one of iceoryx's: held until its
// newline. posix_call writes the file name first (an iceoryx source path), the channels their
// `internal logic error in` first.
bool may_be_iceoryx(std::string_view partial) noexcept {
  if (partial.find("iceoryx") != std::string_view::npos) return true;
  const std::size_t n = std::min(partial.size(), kLogicError.size());
  return partial.substr(0, n) == kLogicError.substr(0, n);
}

}  // namespace

RepeatedErrorFilter::RepeatedErrorFilter(std::streambuf* out, std::int64_t window_ns, Clock clock, bool plain)
    : out_(out), window_ns_(window_ns), clock_(clock != nullptr ? clock : &monotonic_ns), plain_(plain) {}

bool RepeatedErrorFilter::is_iceoryx_error(std::string_view line) noexcept {
  return line.find(kPosixCall) != std::string_view::npos || line.substr(0, kLogicError.size()) == kLogicError;
}

std::string RepeatedErrorFilter::without_colours(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\033' && i + 1 < text.size() && text[i + 1] == '[') {
      std::size_t j = i + 2;
      while (j < text.size() && ((text[j] >= '0' && text[j] <= '9') || text[j] == ';')) ++j;
      if (j < text.size() && text[j] == 'm') {
        i = j;
        continue;
      }
    }
    out.push_back(text[i]);
  }
  return out;
}

std::int64_t RepeatedErrorFilter::now() const { return clock_(); }

RepeatedErrorFilter::Pending& RepeatedErrorFilter::pending_of_this_thread() {
  const auto me = std::this_thread::get_id();
  for (auto& p : pending_) {
    if (p.thread == me) return p;
  }
  // An entry with nothing pending (its thread may have ended) is taken over: the list stays as long
  // as the number of threads part-way through a line at once.
  for (auto& p : pending_) {
    if (p.text.empty() && !p.passing) {
      p.thread = me;
      return p;
    }
  }
  pending_.push_back({me, {}, false});
  return pending_.back();
}

void RepeatedErrorFilter::emit(std::string_view s) {
  if (s.empty()) return;
  if (plain_ && s.find('\033') != std::string_view::npos) {
    const std::string text = without_colours(s);
    out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
    return;
  }
  out_->sputn(s.data(), static_cast<std::streamsize>(s.size()));
}

void RepeatedErrorFilter::say_suppressed(std::thread::id by, std::int64_t at) {
  if (suppressed_ == 0) return;
  const double seconds = static_cast<double>(std::max<std::int64_t>(at - window_start_, 0)) / 1e9;
  char text[200];
  const int n = std::snprintf(text, sizeof text,
                              "iceoryx: %llu more error lines in the last %.0f s, each a repeat of one above (not "
                              "shown)\n",
                              static_cast<unsigned long long>(suppressed_), std::max(seconds, 1.0));
  if (n > 0) write_line(by, {text, static_cast<std::size_t>(std::min<int>(n, sizeof text - 1))});
  suppressed_ = 0;
}

void RepeatedErrorFilter::write_line(std::thread::id by, std::string_view line) {
  if (passer_ != std::thread::id{} && passer_ != by && queued_.size() < kQueueBytes) {
    queued_.append(line);  // another thread is part-way through a line: after it
    return;
  }
  emit(line);
  out_->pubsync();
}

void RepeatedErrorFilter::release_queued() {
  passer_ = std::thread::id{};
  emit(queued_);
  queued_.clear();
  out_->pubsync();
}

void RepeatedErrorFilter::end_line(Pending& p) {
  const std::string_view line(p.text);  // with its newline
  const std::string_view bare = line.substr(0, line.size() - 1);
  if (is_iceoryx_error(bare)) {
    if (std::find(shown_.begin(), shown_.end(), bare) != shown_.end()) {
      const std::int64_t at = now();
      if (suppressed_ == 0) window_start_ = at;
      ++suppressed_;
      ++suppressed_total_;
      if (at - window_start_ >= window_ns_) say_suppressed(p.thread, at);
      p.text.clear();
      return;
    }
    if (shown_.size() < kRemembered) shown_.emplace_back(bare);
  }
  write_line(p.thread, line);
  p.text.clear();
}

void RepeatedErrorFilter::put(std::string_view s) {
  std::lock_guard<std::mutex> lock(mutex_);
  Pending& p = pending_of_this_thread();
  while (!s.empty()) {
    const std::size_t nl = s.find('\n');
    const std::string_view piece = s.substr(0, nl == std::string_view::npos ? s.size() : nl + 1);
    s.remove_prefix(piece.size());
    if (p.passing) {
      emit(piece);
      if (piece.back() == '\n') {
        p.passing = false;
        release_queued();
      }
      continue;
    }
    p.text.append(piece);
    if (piece.back() == '\n') end_line(p);
  }
}

std::streamsize RepeatedErrorFilter::xsputn(const char* s, std::streamsize n) {
  if (n > 0) put({s, static_cast<std::size_t>(n)});
  return n;
}

RepeatedErrorFilter::int_type RepeatedErrorFilter::overflow(int_type c) {
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  const char ch = traits_type::to_char_type(c);
  put({&ch, 1});
  return c;
}

// std::cerr flushes after every insertion: a partial line that cannot be iceoryx's goes out now
// (a prompt, a progress line), the rest of it as it comes, and the other threads' lines after it
// (as long as no other thread is part-way through one: then at its newline).
int RepeatedErrorFilter::sync() {
  std::lock_guard<std::mutex> lock(mutex_);
  Pending& p = pending_of_this_thread();
  if (!p.passing && !p.text.empty() && passer_ == std::thread::id{} && !may_be_iceoryx(p.text)) {
    emit(p.text);
    p.text.clear();
    p.passing = true;
    passer_ = p.thread;
  }
  return out_->pubsync();
}

void RepeatedErrorFilter::summarise() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& p : pending_) {
    if (p.passing) {  // its line is ended here
      emit("\n");
      p.passing = false;
    }
  }
  release_queued();
  for (auto& p : pending_) {
    if (!p.text.empty()) {
      p.text.push_back('\n');
      end_line(p);
    }
  }
  say_suppressed(std::this_thread::get_id(), now());
  out_->pubsync();
}

std::uint64_t RepeatedErrorFilter::suppressed_total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return suppressed_total_;
}

RepeatedErrorFilter& filter_iceoryx_output() {
  // Never destroyed: iceoryx's threads and static destructors may write to the streams to the end.
  static RepeatedErrorFilter* const filter = [] {
    auto* f = new RepeatedErrorFilter(std::cerr.rdbuf());
    std::cerr.rdbuf(f);
    if (::isatty(STDERR_FILENO) == 0) {
      std::clog.rdbuf(new RepeatedErrorFilter(std::clog.rdbuf(), RepeatedErrorFilter::kWindowNs, nullptr, true));
    }
    return f;
  }();
  return *filter;
}

}  // namespace archangel::shm
