// A GL 4.5 core context for a worker thread that shares its objects (textures, buffers, programs,
// sync objects) with a window's context: a hidden GLFW window created with the window as its share
// partner. GLFW creates windows on the main thread only, so it is made there; the worker makes it
// current on its own thread (and releases it before it is destroyed, on the main thread again).
#pragma once
#include "gpu/gl_context.h"
#include "gpu/glfw_context.h"

namespace ctvdb::gpu {

class WorkerGlContext : public GlContext {
 public:
  // On the main thread, with `share` alive; the current context stays current. Throws
  // GlUnavailable when no shared GL 4.5 core context can be made.
  explicit WorkerGlContext(GlfwContext& share);
  ~WorkerGlContext() override;  // on the main thread, after the worker released it
  WorkerGlContext(const WorkerGlContext&) = delete;
  WorkerGlContext& operator=(const WorkerGlContext&) = delete;

  void makeCurrent() override;  // on the worker thread
  void release();               // on the worker thread: no context current there any more

 private:
  ::GLFWwindow* window_ = nullptr;
};

}  // namespace ctvdb::gpu
