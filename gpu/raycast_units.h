// The C++ part of each shader unit of the raycaster (shaders/*.glsl): the unit's file, the
// #defines it owns, the sampler uniforms it declares (the composer gives each a texture unit,
// in unit order) and how it sets its uniforms and binds its textures for a frame. A unit's
// GLSL and its C++ part name the same uniforms; UniformWriter::checkComplete and the program's
// link (ProgramCache) fail on one that either side forgot.
//
// gpu/raycast_program.cpp picks the units of a frame from the mode table (render/render_params.h).
#pragma once
#include <string>
#include <vector>

#include "gpu/raycast_frame.h"
#include "render/render_params.h"

namespace ctvdb::gpu {

struct RaycastUnit {
  const char* file;
  std::vector<const char*> samplers;
  // Adds the unit's #defines ("NAME" or "NAME VALUE"); null: none.
  void (*defines)(const render::RenderParams& params, std::vector<std::string>* out);
  // Sets the unit's uniforms and binds its textures; null: none.
  void (*bind)(const RaycastFrame& frame, UniformWriter& w);
};

// gpu/raycast_core_units.cpp: the main template and the units of every frame, or of a feature.
const RaycastUnit& mainTemplateUnit();   // raycast_main.frag.glsl: step, early termination, background
const RaycastUnit& rayGeometryUnit();    // ray_geometry.glsl: the camera's rays, the ray box
const RaycastUnit& volumeAtlasUnit();    // volume_atlas.glsl: the brick cache
const RaycastUnit& volumeAtlasIdentityUnit();  // the same, ATLAS_IDENTITY: no page-table lookups
const RaycastUnit& occupancySkipUnit();  // occupancy_skip.glsl: empty-space skipping
const RaycastUnit& jitterUnit();         // jitter.glsl
const RaycastUnit& compositeUnit();      // composite.glsl: straight colour, opacity-corrected

// gpu/raycast_shading_units.cpp: the gradient, the normal, modulation and lighting.
// gradient.glsl, gradient_texture.glsl (precomputed), gradient_sobel.glsl
const RaycastUnit& gradientUnit(render::GradientOperator op);
const RaycastUnit& safeLengthUnit();     // safe_length.glsl: |g|, and 1 / the scan's largest
const RaycastUnit& clipBoxUnit();        // clip_box.glsl: the illuminated clip layer's normal
const RaycastUnit& shadingNormalUnit();  // shading_normal.glsl: the sample's normal
const RaycastUnit& gmModulationUnit();   // gm_modulation.glsl
const RaycastUnit& shadePhongUnit();     // shade_phong.glsl

// gpu/raycast_classify_units.cpp: the classification of each mode (one unit a mode).
struct ClassifyUnit {
  const RaycastUnit& unit;
  bool usesGradient;     // classifies by the gradient (gm2d): the gradient units even unshaded
  bool composites;       // fills the composite hook itself, or has nothing to composite (else composite.glsl)
  bool shadesAfterLoop;  // lights its result after the loop (iso): the shading units only lend functions
};
// preintegrated: the frame asks for pre-integration and the mode takes it.
ClassifyUnit classifyUnit(render::Classification c, bool preintegrated);

// The density normalization of the classification units: uDensityScale, uDensityBias.
void setDensityNormalization(const RaycastFrame& f, UniformWriter& w);

}  // namespace ctvdb::gpu
