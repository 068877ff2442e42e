// The C++ parts of the main template and of the units every frame (or one feature) uses.
#include <cctype>

#include "gpu/brick_atlas.h"
#include "gpu/leaf_size.h"
#include "gpu/raycast_units.h"

namespace ctvdb::gpu {

const RaycastUnit& mainTemplateUnit() {
  static const RaycastUnit unit{
      "raycast_main.frag.glsl", {},
      [](const render::RenderParams& p, std::vector<std::string>* out) {
        std::string name = std::string("MODE_") + render::toString(p.mode);  // the mode it was composed for
        for (char& c : name) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        out->push_back(name);
      },
      [](const RaycastFrame& f, UniformWriter& w) {
        w.set("uOrigin", f.volume.scan().origin);
        w.set("uSpacing", f.volume.scan().spacing);
        w.set("uStep", float(f.step()));
        w.set("uEarlyTermination", float(f.params.earlyTermination));
        const auto& bg = f.params.background;
        w.set("uBackground", bg[0], bg[1], bg[2], bg[3]);
      }};
  return unit;
}

const RaycastUnit& rayGeometryUnit() {
  static const RaycastUnit unit{
      "ray_geometry.glsl", {},
      [](const render::RenderParams& p, std::vector<std::string>* out) {
        if (p.clip.enabled) out->push_back("USE_CLIP_BOX");
      },
      [](const RaycastFrame& f, UniformWriter& w) {
        const render::FrameGeometry& g = f.geometry;
        w.set("uEye", g.eye);
        w.set("uForward", g.forward);
        w.set("uRight", g.right);
        w.set("uUp", g.up);
        w.set("uTanHalfFovY", float(g.tanHalfFovY));
        w.set("uAspect", float(g.aspect));
        w.set("uViewport", g.width, g.height);
        w.set("uBoxMin", f.box.lo);
        w.set("uBoxMax", f.box.hi);
        w.set("uOccupiedMin", f.occupied.lo);
        w.set("uOccupiedMax", f.occupied.hi);
      }};
  return unit;
}

namespace {

void bindVolumeAtlas(const RaycastFrame& f, UniformWriter& w) {
  const auto atlasSize = f.atlas.atlasSize();
  const auto& dims = f.volume.scan().dims;
  w.set("uAtlasSize", float(atlasSize[0]), float(atlasSize[1]), float(atlasSize[2]));
  w.set("uDims", float(dims[0]), float(dims[1]), float(dims[2]));
  w.set("uBrickVoxels", float(f.atlas.brickVoxels()));
  w.set("uSlotStride", float(f.atlas.slotStride()));
  w.texture("uAtlas", f.atlas.atlasTexture());
  w.texture("uPageTable", f.atlas.pageTableTexture());
}

}  // namespace

const RaycastUnit& volumeAtlasUnit() {
  static const RaycastUnit unit{
      "volume_atlas.glsl", {"uAtlas", "uPageTable"},
      [](const render::RenderParams&, std::vector<std::string>* out) {
        out->push_back("APRON " + std::to_string(BrickAtlas::kApron));
      },
      bindVolumeAtlas};
  return unit;
}

const RaycastUnit& volumeAtlasIdentityUnit() {
  static const RaycastUnit unit{
      "volume_atlas.glsl", {"uAtlas", "uPageTable"},
      [](const render::RenderParams&, std::vector<std::string>* out) {
        out->push_back("APRON " + std::to_string(BrickAtlas::kApron));
        out->push_back("ATLAS_IDENTITY");
      },
      bindVolumeAtlas};
  return unit;
}

const RaycastUnit& occupancySkipUnit() {
  static const RaycastUnit unit{
      "occupancy_skip.glsl", {"uOccupancy"},
      [](const render::RenderParams&, std::vector<std::string>* out) {
        out->push_back("USE_SKIPPING");
        out->push_back("LEAF_LOG2 " + std::to_string(kLeafLog2));
      },
      [](const RaycastFrame& f, UniformWriter& w) { w.texture("uOccupancy", f.atlas.occupancyTexture()); }};
  return unit;
}

const RaycastUnit& jitterUnit() {
  static const RaycastUnit unit{
      "jitter.glsl", {},
      [](const render::RenderParams&, std::vector<std::string>* out) { out->push_back("USE_JITTER"); },
      [](const RaycastFrame& f, UniformWriter& w) { w.set("uJitterSeed", unsigned(f.params.jitterSeed)); }};
  return unit;
}

const RaycastUnit& compositeUnit() {
  static const RaycastUnit unit{"composite.glsl", {}, nullptr, [](const RaycastFrame& f, UniformWriter& w) {
                                  w.set("uStepVoxels", float(f.params.stepVoxels));
                                }};
  return unit;
}

}  // namespace ctvdb::gpu
