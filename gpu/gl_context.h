// A GL 4.5 core context the raycaster renders with: headless EGL (gpu/egl_context.h) for the
// command line and the tests, a GLFW window (gpu/glfw_context.h) for the viewer. The renderer
// only needs the context to be current; it draws into its own framebuffer object.
#pragma once
#include <stdexcept>
#include <string>

namespace ctvdb::gpu {

// No context could be made (no EGL, no GL 4.5 core, no display): callers may skip GL work.
class GlUnavailable : public std::runtime_error {
 public:
  explicit GlUnavailable(const std::string& what) : std::runtime_error("OpenGL 4.5 unavailable: " + what) {}
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  // "OpenGL 4.5 (Core Profile) Mesa ... / llvmpipe ...", for reports.
  std::string description() const;
};

}  // namespace ctvdb::gpu
