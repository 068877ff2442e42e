#include "gpu/render_params.h"

namespace ctvdb::gpu {

const char* toString(RenderMode mode) {
  switch (mode) {
    case RenderMode::Iso: return "iso";
    case RenderMode::Dvr: return "dvr";
    case RenderMode::DvrShaded: return "dvr-shaded";
    case RenderMode::GmModulated: return "gm-modulated";
  }
  return "?";
}

bool parseRenderMode(const std::string& name, RenderMode* mode) {
  for (RenderMode m : {RenderMode::Iso, RenderMode::Dvr, RenderMode::DvrShaded, RenderMode::GmModulated})
    if (name == toString(m)) {
      *mode = m;
      return true;
    }
  return false;
}

}  // namespace ctvdb::gpu
