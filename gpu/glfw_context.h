// A GL 4.5 core context with a GLFW window, for the viewer. The raycaster renders into its own
// framebuffer object either way; the viewer blits or draws the result into the window.
#pragma once
#include <string>

#include "gpu/gl_context.h"

struct GLFWwindow;

namespace ctvdb::gpu {

class GlfwContext : public GlContext {
 public:
  // Throws GlUnavailable when GLFW cannot start or no GL 4.5 core window can be made.
  GlfwContext(int width, int height, const std::string& title, bool visible = true);
  ~GlfwContext() override;
  GlfwContext(const GlfwContext&) = delete;
  GlfwContext& operator=(const GlfwContext&) = delete;
  void makeCurrent() override;
  GLFWwindow* window() const { return window_; }
  bool shouldClose() const;
  void swapBuffers();

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace ctvdb::gpu
