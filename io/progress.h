// Progress and cancellation for long work, in the style of OpenVDB's util::NullInterrupter:
// algorithms call start(), then wasInterrupted(percent) now and then, then end().
#pragma once
#include <atomic>
#include <chrono>
#include <string>

namespace ctvdb::io {

class Interrupter {
 public:
  virtual ~Interrupter() = default;
  virtual void start(const char* /*name*/) {}
  virtual void end() {}
  // percent in [0, 100], or -1 when unknown. Returns true when the work should stop.
  virtual bool wasInterrupted(int /*percent*/ = -1) { return false; }
};

// Thrown by algorithms whose Interrupter asked them to stop.
struct Cancelled : std::exception {
  const char* what() const noexcept override { return "cancelled"; }
};

// Ctrl-C on the command line (ui/cli/main.cpp): requestCancel(), async-signal-safe, makes every
// ProgressBar's wasInterrupted say stop from then on, so the work ends at its next check with
// io::Cancelled and its outputs are never half-written (io/atomic_file.h).
void requestCancel() noexcept;
bool cancelRequested() noexcept;

// A progress bar on stderr, shown only for work that runs longer than a second; it says stop once
// requestCancel() was called. Thread-safe: wasInterrupted may be called from TBB workers.
class ProgressBar : public Interrupter {
 public:
  explicit ProgressBar(bool enabled = true) : enabled_(enabled) {}
  void start(const char* name) override;
  void end() override;
  bool wasInterrupted(int percent = -1) override;

 private:
  bool enabled_;
  std::string name_;
  std::chrono::steady_clock::time_point begin_;
  std::atomic<int> shown_{-1};
  std::atomic<bool> drawn_{false};
};

// Whether progress bars are drawn: stderr is a terminal and CTVDB_QUIET is unset or "0" (quiet
// mode for tests and scripts).
bool progressEnabled();

// Reports percent complete of `done` out of `total` steps.
inline int percentOf(long long done, long long total) {
  return total <= 0 ? 100 : static_cast<int>(done * 100 / total);
}

}  // namespace ctvdb::io
