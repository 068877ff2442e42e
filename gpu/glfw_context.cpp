#include "gpu/glfw_context.h"

#include <GLFW/glfw3.h>

namespace ctvdb::gpu {

GlfwContext::GlfwContext(int width, int height, const std::string& title, bool visible) {
  if (!glfwInit()) throw GlUnavailable("glfwInit failed (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw GlUnavailable("glfwCreateWindow with a GL 4.5 core context failed");
  }
  makeCurrent();
}

GlfwContext::~GlfwContext() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwContext::makeCurrent() { glfwMakeContextCurrent(window_); }
bool GlfwContext::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }
void GlfwContext::swapBuffers() { glfwSwapBuffers(window_); }

}  // namespace ctvdb::gpu
