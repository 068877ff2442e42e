#include "gpu/gl_context.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

namespace ctvdb::gpu {

std::string GlContext::description() const {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " / " + (renderer ? renderer : "?");
}

}  // namespace ctvdb::gpu
