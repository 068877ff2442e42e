// The C++ parts of the gradient, normal, modulation and lighting units.
#include <algorithm>

#include "gpu/brick_atlas.h"
#include "gpu/raycast_units.h"

namespace ctvdb::gpu {
namespace {

// Texel differences -> stored value -> value as read, over 2 * spacing (world units).
void setGradientScale(const RaycastFrame& f, UniformWriter& w) {
  const double texelScale = f.atlas.texelScale();
  const double scale = f.volume.info().scale;
  const auto& s = f.volume.scan().spacing;
  w.set("uGradientScale", float(texelScale * scale / (2 * s[0])), float(texelScale * scale / (2 * s[1])),
        float(texelScale * scale / (2 * s[2])));
}

}  // namespace

const RaycastUnit& gradientUnit(render::GradientOperator op) {
  static const RaycastUnit central{
      "gradient.glsl", {},
      [](const render::RenderParams&, std::vector<std::string>* out) { out->push_back("USE_GRADIENT"); },
      setGradientScale};
  static const RaycastUnit sobel{"gradient_sobel.glsl", {},
                                 [](const render::RenderParams&, std::vector<std::string>* out) {
                                   out->push_back("USE_GRADIENT");
                                   out->push_back("GRADIENT_SOBEL");
                                 },
                                 setGradientScale};
  static const RaycastUnit precomputed{"gradient_texture.glsl", {"uGradientAtlas"},
                                       [](const render::RenderParams&, std::vector<std::string>* out) {
                                         out->push_back("USE_GRADIENT");
                                       },
                                       [](const RaycastFrame& f, UniformWriter& w) {
                                         setGradientScale(f, w);
                                         w.texture("uGradientAtlas", f.atlas.gradientTexture());
                                         w.set("uGradientTexelScale", float(f.atlas.gradientTexelScale()));
                                       }};
  switch (op) {
    case render::GradientOperator::Central: return central;
    case render::GradientOperator::Sobel: return sobel;
    case render::GradientOperator::Precomputed: return precomputed;
  }
  return central;
}

const RaycastUnit& safeLengthUnit() {
  static const RaycastUnit unit{"safe_length.glsl", {}, nullptr, [](const RaycastFrame& f, UniformWriter& w) {
                                  w.set("uGradientMaxInv", f.gradientMax > 0 ? float(1.0 / f.gradientMax) : 0.0f);
                                }};
  return unit;
}

const RaycastUnit& clipBoxUnit() {
  static const RaycastUnit unit{
      "clip_box.glsl", {},
      [](const render::RenderParams&, std::vector<std::string>* out) { out->push_back("USE_ILLUMINATED_CLIP"); },
      [](const RaycastFrame& f, UniformWriter& w) {
        w.set("uClipFaces", f.box.clipFaces);
        w.set("uClipLayer", float(std::max(f.params.clip.layer, f.step())));
      }};
  return unit;
}

const RaycastUnit& shadingNormalUnit() {
  static const RaycastUnit unit{"shading_normal.glsl", {}, nullptr, nullptr};
  return unit;
}

const RaycastUnit& gmModulationUnit() {
  static const RaycastUnit unit{"gm_modulation.glsl", {}, nullptr, nullptr};
  return unit;
}

const RaycastUnit& shadePhongUnit() {
  static const RaycastUnit unit{
      "shade_phong.glsl", {},
      [](const render::RenderParams&, std::vector<std::string>* out) { out->push_back("USE_SHADING"); },
      [](const RaycastFrame& f, UniformWriter& w) {
        const render::Lighting& l = f.params.light;
        w.set("uLight", float(l.ka), float(l.kd), float(l.ks), float(l.shininess));
      }};
  return unit;
}

}  // namespace ctvdb::gpu
