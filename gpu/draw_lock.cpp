#include "gpu/draw_lock.h"

namespace ctvdb::gpu {

void DrawLock::lock() {
  std::unique_lock<std::mutex> guard(mutex_);
  const std::uint64_t ticket = next_++;
  turn_.wait(guard, [&] { return serving_ == ticket; });
}

void DrawLock::unlock() {
  {
    std::lock_guard<std::mutex> guard(mutex_);
    ++serving_;
  }
  turn_.notify_all();
}

int DrawLock::waiting() const {
  std::lock_guard<std::mutex> guard(mutex_);
  const std::uint64_t queued = next_ - serving_;  // the holder's ticket counts too
  return queued > 0 ? static_cast<int>(queued - 1) : 0;
}

DrawLock& drawLock() {
  static DrawLock lock;
  return lock;
}

}  // namespace ctvdb::gpu
