#include "ui/panel/tf2d_mode.h"

namespace ctvdb::panel {

const char* toString(Tf2dMode mode) {
  switch (mode) {
    case Tf2dMode::GradientMagnitude: return "gm";
    case Tf2dMode::LhValues: return "lh";
    case Tf2dMode::FeatureSize: return "fs";
  }
  return "?";
}

bool parseTf2dMode(const std::string& name, Tf2dMode* mode) {
  if (name == "gm" || name == "gradient-magnitude") *mode = Tf2dMode::GradientMagnitude;
  else if (name == "lh" || name == "lh-values") *mode = Tf2dMode::LhValues;
  else if (name == "fs" || name == "feature-size") *mode = Tf2dMode::FeatureSize;
  else return false;
  return true;
}

const char* label(Tf2dMode mode) {
  switch (mode) {
    case Tf2dMode::GradientMagnitude: return "Gradient Magnitude";
    case Tf2dMode::LhValues: return "LH Values";
    case Tf2dMode::FeatureSize: return "Feature Size";
  }
  return "?";
}

gpu::RenderMode renderModeFor(Tf2dMode mode, bool shaded) {
  switch (mode) {
    case Tf2dMode::GradientMagnitude: return shaded ? gpu::RenderMode::Gm2dShaded : gpu::RenderMode::Gm2d;
    case Tf2dMode::LhValues: return shaded ? gpu::RenderMode::LhShaded : gpu::RenderMode::Lh;
    case Tf2dMode::FeatureSize: return shaded ? gpu::RenderMode::FsShaded : gpu::RenderMode::Fs;
  }
  return gpu::RenderMode::Gm2d;
}

bool tf2dModeOf(gpu::RenderMode renderMode, Tf2dMode* mode) {
  if (gpu::isGm2d(renderMode)) *mode = Tf2dMode::GradientMagnitude;
  else if (gpu::isLh(renderMode)) *mode = Tf2dMode::LhValues;
  else if (gpu::isFs(renderMode)) *mode = Tf2dMode::FeatureSize;
  else return false;
  return true;
}

}  // namespace ctvdb::panel
