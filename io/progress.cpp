#include "io/progress.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace ctvdb::io {
namespace {
std::mutex gDrawMutex;
std::atomic<bool> gCancelRequested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");
}  // namespace

void requestCancel() noexcept { gCancelRequested.store(true, std::memory_order_relaxed); }
bool cancelRequested() noexcept { return gCancelRequested.load(std::memory_order_relaxed); }

bool progressEnabled() {
  const char* quiet = std::getenv("CTVDB_QUIET");
  return !(quiet && *quiet && std::string(quiet) != "0") && ::isatty(2);
}

void ProgressBar::start(const char* name) {
  name_ = name ? name : "";
  begin_ = std::chrono::steady_clock::now();
  shown_ = -1;
  drawn_ = false;
}

bool ProgressBar::wasInterrupted(int percent) {
  if (cancelRequested()) return true;
  if (!enabled_ || percent < 0) return false;
  if (percent > 100) percent = 100;
  if (percent <= shown_.load(std::memory_order_relaxed)) return false;
  const auto elapsed = std::chrono::steady_clock::now() - begin_;
  if (elapsed < std::chrono::seconds(1)) return false;
  std::lock_guard<std::mutex> lock(gDrawMutex);
  if (percent <= shown_) return false;
  shown_ = percent;
  drawn_ = true;
  const int width = 30, filled = percent * width / 100;
  std::fprintf(stderr, "\r%-28s [%.*s%*s] %3d%%", name_.c_str(), filled, "##############################",
               width - filled, "", percent);
  std::fflush(stderr);
  return false;
}

void ProgressBar::end() {
  if (enabled_ && drawn_) {
    std::lock_guard<std::mutex> lock(gDrawMutex);
    std::fprintf(stderr, "\r%-28s [##############################] 100%%\n", name_.c_str());
  }
  drawn_ = false;
}

}  // namespace ctvdb::io
