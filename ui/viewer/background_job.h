// Preprocessing off the UI thread (issue 6, part 4): one job runs one piece of work (loading a
// scan, its histograms, LH values, feature size, pores) on its own std::thread, inside a TBB arena
// that leaves a core to the UI thread. The UI thread polls it once a frame and never waits on it:
// progress() and the result are read without blocking; cancel() asks the work's Interrupter to
// stop (the algorithms throw io::Cancelled at their next check). No ImGui, no GL here.
#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "io/progress.h"

namespace ctvdb::viewer {

// The Interrupter a job's work reports to: the percent for the progress bar, the stage name the
// algorithm gave to start(), and the Cancel button's flag. Thread-safe (TBB workers call it).
class JobProgress : public io::Interrupter {
 public:
  void start(const char* name) override;
  void end() override {}
  bool wasInterrupted(int percent = -1) override;
  void cancel() { cancelled_ = true; }
  bool cancelled() const { return cancelled_; }
  int percent() const { return percent_; }
  std::string stage() const;

 private:
  std::atomic<bool> cancelled_{false};
  std::atomic<int> percent_{0};
  mutable std::mutex mutex_;
  std::string stage_;
};

class BackgroundJob {
 public:
  enum class State { Running, Done, Failed, Cancelled };
  // Starts `work` at once on a new thread. `work` returns nothing: it stores its result where its
  // owner can read it after state() is Done (the state is released after the work's writes).
  BackgroundJob(std::string name, std::function<void(io::Interrupter&)> work);
  ~BackgroundJob();  // cancels and joins
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;

  const std::string& name() const { return name_; }
  State state() const { return state_.load(std::memory_order_acquire); }
  bool running() const { return state() == State::Running; }
  int percent() const { return progress_.percent(); }
  std::string stage() const { return progress_.stage(); }
  void cancel() { progress_.cancel(); }
  // The exception's message when Failed.
  std::string error() const;
  double seconds() const;  // since the start, or the whole run once finished

 private:
  std::string name_;
  JobProgress progress_;
  std::atomic<State> state_{State::Running};
  mutable std::mutex mutex_;
  std::string error_;
  std::chrono::steady_clock::time_point begin_;
  std::atomic<double> seconds_{-1.0};
  std::thread thread_;
};

// The TBB concurrency a background job gets: all cores but one, at least one.
int backgroundConcurrency();

}  // namespace ctvdb::viewer
