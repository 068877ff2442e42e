// One way to cancel long parallel work (issue 14), as OpenVDB's tools do it: every piece of a
// parallel loop asks the io::Interrupter (with the loop's percent done); the first piece told to
// stop cancels the loop's TBB group (tbb::task_group_context::cancel_group_execution, what
// openvdb::thread::cancelGroupExecution does), so the pieces not started yet are skipped; and
// once the loop has returned, with no task running any more, one io::Cancelled is thrown. The
// loop's body writes only into storage its caller discards when the throw unwinds it, so nothing
// half-done escapes. Interrupters are asked from TBB workers and must be thread-safe
// (io::ProgressBar, the viewer's JobProgress are).
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "io/progress.h"

namespace ctvdb::sparse {

// Between the steps of long work: throws io::Cancelled when `progress` (may be null) asks to stop.
inline void throwIfInterrupted(io::Interrupter* progress, int percent = -1) {
  if (progress && progress->wasInterrupted(percent)) throw io::Cancelled();
}

// The cancellation of one parallel loop over `total` units of work.
class LoopCancel {
 public:
  LoopCancel(io::Interrupter* progress, std::int64_t total) : progress_(progress), total_(total) {}
  LoopCancel(const LoopCancel&) = delete;
  LoopCancel& operator=(const LoopCancel&) = delete;

  tbb::task_group_context& context() { return context_; }
  bool stopped() const { return stopped_.load(std::memory_order_relaxed); }
  // After `units` more units are done: tells the interrupter the percent; when it asks to stop,
  // cancels the group (the pieces not started are skipped) and returns true.
  bool done(std::int64_t units) {
    if (!progress_) return false;
    const std::int64_t d = done_.fetch_add(units, std::memory_order_relaxed) + units;
    if (progress_->wasInterrupted(io::percentOf(d, total_))) {
      stopped_.store(true, std::memory_order_relaxed);
      context_.cancel_group_execution();
    }
    return stopped();
  }
  // After the loop: io::Cancelled when it was stopped.
  void throwIfStopped() const {
    if (stopped()) throw io::Cancelled();
  }

 private:
  io::Interrupter* progress_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::atomic<bool> stopped_{false};
  tbb::task_group_context context_;
};

// tbb::parallel_for over [begin, end): body(tbb::blocked_range<Index>) on pieces of at most
// `grain` indices (whatever the partitioner hands a task), the interrupter asked after every
// piece, io::Cancelled thrown after the loop when it asked to stop. With no interrupter, a plain
// parallel_for. The latency of a cancel is one piece per thread.
template <typename Index, typename Body>
void cancellableFor(Index begin, Index end, Index grain, io::Interrupter* progress, Body&& body) {
  using Range = tbb::blocked_range<Index>;
  if (!progress) {
    tbb::parallel_for(Range(begin, end, grain), body);
    return;
  }
  LoopCancel cancel(progress, static_cast<std::int64_t>(end - begin));
  tbb::parallel_for(
      Range(begin, end, grain),
      [&](const Range& r) {
        for (Index b = r.begin(); b < r.end() && !cancel.stopped();) {
          const Index e = static_cast<Index>(std::min<std::int64_t>(r.end(), static_cast<std::int64_t>(b) + grain));
          body(Range(b, e, grain));
          if (cancel.done(static_cast<std::int64_t>(e - b))) return;
          b = e;
        }
      },
      cancel.context());
  cancel.throwIfStopped();
}

}  // namespace ctvdb::sparse
