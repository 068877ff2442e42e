#include "ui/viewer/background_job.h"

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <exception>

namespace ctvdb::viewer {

void JobProgress::start(const char* name) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = name ? name : "";
  percent_ = 0;
}

bool JobProgress::wasInterrupted(int percent) {
  if (percent >= 0) percent_ = std::min(percent, 100);
  return cancelled_;
}

std::string JobProgress::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

int backgroundConcurrency() { return std::max(1, tbb::info::default_concurrency() - 1); }

BackgroundJob::BackgroundJob(std::string name, std::function<void(io::Interrupter&)> work)
    : name_(std::move(name)), begin_(std::chrono::steady_clock::now()) {
  thread_ = std::thread([this, work = std::move(work)] {
    State result = State::Done;
    try {
      tbb::task_arena arena(backgroundConcurrency());
      arena.execute([&] { work(progress_); });
      if (progress_.cancelled()) result = State::Cancelled;
    } catch (const io::Cancelled&) {
      result = State::Cancelled;
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      result = State::Failed;
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = "unknown error";
      result = State::Failed;
    }
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
    state_.store(result, std::memory_order_release);
  });
}

BackgroundJob::~BackgroundJob() {
  progress_.cancel();
  if (thread_.joinable()) thread_.join();
}

std::string BackgroundJob::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

double BackgroundJob::seconds() const {
  const double s = seconds_;
  return s >= 0 ? s : std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
}

}  // namespace ctvdb::viewer
