#include "gpu/raycast_program.h"

namespace ctvdb::gpu {

std::vector<RaycastUnitUse> raycastUnits(const render::RenderParams& params, AtlasLayout layout) {
  const render::RenderModeInfo& m = render::modeInfo(params.mode);
  const ClassifyUnit classify = classifyUnit(m.classification, params.preintegrated && m.preintegrable);
  const bool normal = m.shaded || m.gmModulated;  // lit, or modulated by |gradient| (not in the clip layer)
  const bool gradient = normal || classify.usesGradient;
  const bool illuminatedClip = params.clip.enabled && params.clip.illuminated && m.shaded;
  const bool loopShading = !classify.shadesAfterLoop;
  std::vector<RaycastUnitUse> u = {
      {&rayGeometryUnit()}, {layout == AtlasLayout::Identity ? &volumeAtlasIdentityUnit() : &volumeAtlasUnit()}};
  if (params.skipping) u.push_back({&occupancySkipUnit()});
  if (params.jitter) u.push_back({&jitterUnit()});
  u.push_back({&classify.unit});
  if (gradient) {
    u.push_back({&gradientUnit(params.gradient)});
    u.push_back({&safeLengthUnit()});
  }
  if (illuminatedClip) u.push_back({&clipBoxUnit()});  // before shading_normal, whose hook it fills
  if (normal) u.push_back({&shadingNormalUnit(), loopShading});
  if (m.gmModulated) u.push_back({&gmModulationUnit()});
  if (m.shaded) u.push_back({&shadePhongUnit(), loopShading});
  if (!classify.composites) u.push_back({&compositeUnit()});
  u.push_back({&mainTemplateUnit()});
  return u;
}

ShaderRecipe raycastRecipe(const std::vector<RaycastUnitUse>& units, const render::RenderParams& params) {
  ShaderRecipe r;
  // The mode's label first (the main template's), then each unit's in order.
  mainTemplateUnit().defines(params, &r.defines);
  for (const auto& use : units) {
    if (use.unit->defines && use.unit != &mainTemplateUnit()) use.unit->defines(params, &r.defines);
    r.units.push_back({use.unit->file, use.fillsHooks});
    for (const char* s : use.unit->samplers)
      if (r.textureUnit(s) < 0) r.samplers.push_back(s);
  }
  return r;
}

ShaderRecipe raycastVertexRecipe() { return {{}, {{"fullscreen.vert.glsl"}}, {}}; }

ShaderRecipe raycastFragmentRecipe(const render::RenderParams& params, AtlasLayout layout) {
  return raycastRecipe(raycastUnits(params, layout), params);
}

}  // namespace ctvdb::gpu
