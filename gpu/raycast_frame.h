// What the C++ parts of the raycaster's shader units (gpu/raycast_units.h) read when a frame is
// drawn, and the writer they set their uniforms and bind their textures through. The writer
// binds a texture to the unit the composer gave its sampler (ShaderRecipe::samplers) and checks
// that the units together set every active uniform of the program.
#pragma once
#include <array>
#include <set>
#include <string>

#include "gpu/aux_texture.h"
#include "render/frame_geometry.h"
#include "render/render_params.h"
#include "sparse/volume.h"

namespace ctvdb::gpu {

class BrickAtlas;
struct LinkedProgram;
struct ShaderRecipe;

// The box rays are cut to (world): the volume's, or its intersection with the clip box (index
// space, voxel centres inclusive, so +- half a voxel like the volume's box). clipFaces: bit
// 2 * axis + (high face) where a face of the clip box lies strictly inside the volume's box. An
// empty intersection: a box behind the camera, which every ray misses.
struct RayBox {
  render::Vec3 lo, hi;
  int clipFaces = 0;
};
RayBox rayBox(const io::ScanInfo& scan, const render::RenderParams& params, const render::FrameGeometry& g);

// The textures of the frame (0: none): the lookup tables and the aux texture of the mode.
struct RaycastTextures {
  unsigned transfer1d = 0, transfer2d = 0, preintegrated = 0, lhPair = 0, sizeBins = 0;
};

struct RaycastFrame {
  const render::RenderParams& params;
  const render::FrameGeometry& geometry;
  const RayBox& box;
  const RayBox& occupied;  // within box: where a visible sample can lie (GlRaycaster::occupiedBox)
  const sparse::Volume& volume;
  const BrickAtlas& atlas;
  double gradientMax;               // the scan's largest gradient magnitude (sparse::LeafStats)
  RaycastTextures textures;
  const AuxTextureInfo& aux;
  std::array<float, 3> isoColour;   // the TF colour at the iso value (white without a TF)

  // The sample step in world units: stepVoxels times the smallest spacing.
  double step() const;
};

class UniformWriter {
 public:
  UniformWriter(const LinkedProgram& program, const ShaderRecipe& recipe);
  void set(const char* name, float v);
  void set(const char* name, int v);
  void set(const char* name, unsigned v);
  void set(const char* name, float x, float y);
  void set(const char* name, int x, int y);
  void set(const char* name, float x, float y, float z);
  void set(const char* name, const std::array<double, 3>& v);  // as floats
  void set(const char* name, float x, float y, float z, float w);
  // Binds `texture` to the texture unit of `sampler`; throws std::logic_error where the recipe
  // has no such sampler.
  void texture(const char* sampler, unsigned texture);
  // Throws std::logic_error naming an active uniform that no unit set, or a sampler of the
  // recipe that no unit bound a texture to.
  void checkComplete() const;
  const std::set<std::string>& written() const { return written_; }

 private:
  int location(const char* name);

  const LinkedProgram& program_;
  const ShaderRecipe& recipe_;
  std::set<std::string> written_, bound_;
};

}  // namespace ctvdb::gpu
