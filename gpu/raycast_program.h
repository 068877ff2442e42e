// Which shader units a frame needs: only those its mode (render/render_params.h's table) and
// features use (no lighting unit when unshaded, no clip unit without an illuminated clip box,
// no jitter unit without jitter, no skipping unit with skipping off), each with its C++ part
// (gpu/raycast_units.h). The program cache keys on the recipe.
#pragma once
#include <vector>

#include "gpu/raycast_units.h"
#include "gpu/shader_composer.h"
#include "render/render_params.h"

namespace ctvdb::gpu {

struct RaycastUnitUse {
  const RaycastUnit* unit;
  bool fillsHooks = true;  // false: lends its functions only (ShaderUnitUse::fillsHooks)
};

// How the frame's brick atlas is laid out (gpu/brick_atlas.h): paged through the page table, or
// the identity layout, where the shader finds a brick's slot without it.
enum class AtlasLayout { Paged, Identity };

// The units of a frame, in composition order, the main template last.
std::vector<RaycastUnitUse> raycastUnits(const render::RenderParams& params, AtlasLayout layout = AtlasLayout::Paged);
// The recipe of those units: their files, their defines, their samplers in order.
ShaderRecipe raycastRecipe(const std::vector<RaycastUnitUse>& units, const render::RenderParams& params);

ShaderRecipe raycastVertexRecipe();
ShaderRecipe raycastFragmentRecipe(const render::RenderParams& params, AtlasLayout layout = AtlasLayout::Paged);

}  // namespace ctvdb::gpu
