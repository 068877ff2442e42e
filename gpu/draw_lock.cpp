#include "gpu/draw_lock.h"

namespace ctvdb::gpu {

void DrawLock::lock() {
  std::unique_lock<std::mutex> guard(mutex_);
  const std::uint64_t ticket = next_++;
  turn_.wait(guard, [&] { return serving_ == ticket; });
  holder_ = std::this_thread::get_id();
  lockedAt_ = std::chrono::steady_clock::now();
}

void DrawLock::unlock() {
  {
    std::lock_guard<std::mutex> guard(mutex_);
    holder_ = std::thread::id();
    ++serving_;
  }
  turn_.notify_all();
}

int DrawLock::waiting() const {
  std::lock_guard<std::mutex> guard(mutex_);
  const std::uint64_t queued = next_ - serving_;  // the holder's ticket counts too
  return queued > 0 ? static_cast<int>(queued - 1) : 0;
}

bool DrawLock::yieldIfWaiting(std::chrono::microseconds held) {
  {
    std::lock_guard<std::mutex> guard(mutex_);
    if (holder_ != std::this_thread::get_id() || next_ - serving_ < 2) return false;
    if (std::chrono::steady_clock::now() - lockedAt_ < held) return false;
  }
  unlock();
  lock();
  return true;
}

DrawLock& drawLock() {
  static DrawLock lock;
  return lock;
}

}  // namespace ctvdb::gpu
