// A headless GL 4.5 core context through EGL on Mesa's surfaceless platform: no window, no
// display server; the raycaster renders into a framebuffer object. Throws GlUnavailable (never
// crashes) when EGL, the platform or GL 4.5 core is missing.
#pragma once
#include <memory>

#include "gpu/gl_context.h"

namespace ctvdb::gpu {

class EglContext : public GlContext {
 public:
  EglContext();  // made current on the calling thread
  ~EglContext() override;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  void makeCurrent() override;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace ctvdb::gpu
