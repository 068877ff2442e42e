#include "render/render_params.h"

#include <stdexcept>

namespace ctvdb::render {

const std::vector<RenderModeInfo>& renderModes() {
  using C = Classification;
  using M = RenderMode;
  static const std::vector<RenderModeInfo> modes = {
      {M::Iso, "iso", C::IsoSurface, true, false, false, nullptr, "the first hit at --iso, refined, Phong-lit"},
      {M::Dvr, "dvr", C::Tf1d, false, false, true, nullptr, "1D TF, unshaded"},
      {M::DvrShaded, "dvr-shaded", C::Tf1d, true, false, true, nullptr, "1D TF, Phong-shaded (the default)"},
      {M::GmModulated, "gm-modulated", C::Tf1d, true, true, false, nullptr,
       "1D TF, opacity x gradient magnitude, shaded"},
      {M::Gm2d, "gm2d", C::DensityGradient, false, false, false, "gm2d-shaded",
       "2D TF (--tf2d) of density x gradient magnitude"},
      {M::Gm2dShaded, "gm2d-shaded", C::DensityGradient, true, false, false, "gm2d-shaded", "gm2d, shaded"},
      {M::Lh, "lh", C::LhPair, false, true, false, "lh-shaded", "2D TF (--tf2d) of the LH values, x gradient magnitude"},
      {M::LhShaded, "lh-shaded", C::LhPair, true, true, false, "lh-shaded", "lh, shaded"},
      {M::Fs, "fs", C::FeatureSize, false, true, false, "fs-shaded",
       "pores by the 2D TF (--tf2d) of density x size, the rest by the 1D TF"},
      {M::FsShaded, "fs-shaded", C::FeatureSize, true, true, false, "fs-shaded", "fs, shaded"},
  };
  return modes;
}

const RenderModeInfo& modeInfo(RenderMode mode) {
  // The table lists the modes in the enum's order.
  const auto i = static_cast<std::size_t>(mode);
  const auto& modes = renderModes();
  if (i >= modes.size() || modes[i].mode != mode) throw std::logic_error("the render mode table is out of order");
  return modes[i];
}

std::string renderModeNames(const char* separator) {
  std::string s;
  for (const auto& m : renderModes()) s += (s.empty() ? "" : separator) + std::string(m.name);
  return s;
}

const char* toString(RenderMode mode) { return modeInfo(mode).name; }

bool parseRenderMode(const std::string& name, RenderMode* mode) {
  for (const auto& m : renderModes())
    if (name == m.name) {
      *mode = m.mode;
      return true;
    }
  return false;
}

const char* toString(GradientOperator op) {
  switch (op) {
    case GradientOperator::Central: return "central";
    case GradientOperator::Sobel: return "sobel";
    case GradientOperator::Precomputed: return "precomputed";
  }
  return "central";
}

bool parseGradientOperator(const std::string& name, GradientOperator* op) {
  if (name == "central") *op = GradientOperator::Central;
  else if (name == "sobel") *op = GradientOperator::Sobel;
  else if (name == "precomputed") *op = GradientOperator::Precomputed;
  else return false;
  return true;
}

}  // namespace ctvdb::render
