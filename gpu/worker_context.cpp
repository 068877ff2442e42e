#include "gpu/worker_context.h"

#include <GLFW/glfw3.h>

namespace ctvdb::gpu {

WorkerGlContext::WorkerGlContext(GlfwContext& share) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  // glfwCreateWindow leaves the calling thread's current context as it was.
  window_ = glfwCreateWindow(1, 1, "ctvdb worker", nullptr, share.window());
  glfwDefaultWindowHints();
  if (!window_) throw GlUnavailable("glfwCreateWindow of a hidden context shared with the window failed");
}

WorkerGlContext::~WorkerGlContext() {
  if (window_) glfwDestroyWindow(window_);
}

void WorkerGlContext::makeCurrent() { glfwMakeContextCurrent(window_); }
void WorkerGlContext::release() { glfwMakeContextCurrent(nullptr); }

}  // namespace ctvdb::gpu
