// The lock that threads drawing in GL contexts which share objects take around their GL work: the
// viewer's UI thread for a frame, its render worker for an upload or one band (drawn and
// finished, gpu/banded_render.h), so no thread's scene is being built while another draws.
//
// Mesa's llvmpipe (22.3, Debian 12) needs it: mapping a resource (every buffer or texture upload)
// scans the queued scenes of every context of the screen, holding only the screen's context-list
// lock (llvmpipe_flush_resource), so a scan that meets a scene another thread is binning walks a
// list being rewritten. CI saw the SIGSEGV in swrast_dri.so: the UI thread in ImGui's vertex
// upload while the worker drew a band.
//
// The viewer on llvmpipe avoids it: its render thread draws in a headless EGL context, which Mesa
// puts on a screen of its own (ui/viewer/render_worker.h); the lock is for contexts that share a
// screen (a GPU driver's shared contexts, or CTVDB_RENDER_CONTEXT=shared).
//
// First come, first served: a thread that unlocks and locks again at once (the worker between
// two bands) queues behind one already waiting (the UI's next frame). std::mutex promises no
// order, and with it the worker kept the lock for many bands in a row (UI frames of 90-320 ms).
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace ctvdb::gpu {

class DrawLock {
 public:
  DrawLock() = default;
  DrawLock(const DrawLock&) = delete;
  DrawLock& operator=(const DrawLock&) = delete;

  void lock();
  void unlock();
  int waiting() const;  // the threads queued for it now
  // Held by the calling thread for at least `held`, and another thread waiting: unlock and lock
  // again, so the waiter has its turn (a long upload gives the UI a frame every `held` or so,
  // not one between every two pieces). Otherwise nothing. Returns whether it yielded.
  bool yieldIfWaiting(std::chrono::microseconds held = std::chrono::milliseconds(8));

 private:
  mutable std::mutex mutex_;
  std::condition_variable turn_;
  std::thread::id holder_;
  std::chrono::steady_clock::time_point lockedAt_;
  std::uint64_t next_ = 0;     // the ticket the next lock() takes
  std::uint64_t serving_ = 0;  // the ticket that holds the lock (or takes it next)
};

// The process's one, shared by every thread drawing in the window's context or one sharing it.
DrawLock& drawLock();

}  // namespace ctvdb::gpu
