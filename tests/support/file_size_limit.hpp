#pragma once
// A file size limit on this process (RLIMIT_FSIZE: what `ulimit -f` or a service's LimitFSIZE= set),
// as a full disk: a write that passes it fails, having written what fits (EFBIG; SIGXFSZ ignored,
// as `archangel` does), and so does an ftruncate beyond it. Restored at the end of the scope.
#include <signal.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdint>

namespace archangel::test {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(std::uint64_t bytes) : old_signal_(std::signal(SIGXFSZ, SIG_IGN)) {
    ok_ = ::getrlimit(RLIMIT_FSIZE, &old_) == 0;
    rlimit limit = old_;
    limit.rlim_cur = static_cast<rlim_t>(bytes);
    ok_ = ok_ && ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  ~FileSizeLimit() {
    (void)::setrlimit(RLIMIT_FSIZE, &old_);
    (void)std::signal(SIGXFSZ, old_signal_);
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_signal_)(int);
  bool ok_ = false;
};

}  // namespace archangel::test
