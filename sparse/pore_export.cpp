#include "sparse/pore_export.h"

#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "sparse/vdb_write.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

// Builds a grid block by block: uniform(b, &value) says whether block b is one value (a tile, or
// nothing when it equals the background); otherwise voxel(x, y, z) gives each value.
template <typename GridT, typename UniformFn, typename VoxelFn>
typename GridT::Ptr buildGrid(const FeatureSize& fs, typename GridT::ValueType background, UniformFn uniform, VoxelFn voxel) {
  using LeafT = typename GridT::TreeType::LeafNodeType;
  using ValueT = typename GridT::ValueType;
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  const std::int64_t n = nb[0] * nb[1] * nb[2];
  std::vector<std::unique_ptr<LeafT>> leaves(static_cast<std::size_t>(n));
  std::vector<std::int8_t> tile(static_cast<std::size_t>(n), 0);
  std::vector<ValueT> tileValue(static_cast<std::size_t>(n), background);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 64), [&](const auto& r) {
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
      const bool full = (bx + 1) * 8 <= dims[0] && (by + 1) * 8 <= dims[1] && (bz + 1) * 8 <= dims[2];
      ValueT u{};
      if (uniform(b, &u) && (full || u == background)) {
        if (!(u == background)) {
          tile[b] = 1;
          tileValue[b] = u;
        }
        continue;
      }
      auto leaf = std::make_unique<LeafT>(openvdb::Coord(int(bx * 8), int(by * 8), int(bz * 8)), background, false);
      bool any = false;
      for (std::int64_t x = bx * 8; x < std::min(dims[0], bx * 8 + 8); ++x)
        for (std::int64_t y = by * 8; y < std::min(dims[1], by * 8 + 8); ++y)
          for (std::int64_t z = bz * 8; z < std::min(dims[2], bz * 8 + 8); ++z) {
            const ValueT v = voxel(x, y, z);
            if (!(v == background)) {
              leaf->setValueOn(openvdb::Coord(int(x), int(y), int(z)), v);
              any = true;
            }
          }
      if (any) leaves[b] = std::move(leaf);
    }
  });
  auto grid = GridT::create(background);
  auto acc = grid->getAccessor();
  for (std::int64_t b = 0; b < n; ++b) {
    if (leaves[b]) acc.addLeaf(leaves[b].release());
    else if (tile[b]) {
      const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
      acc.addTile(1, openvdb::Coord(int(bx * 8), int(by * 8), int(bz * 8)), tileValue[b], true);
    }
  }
  return grid;
}

void addMetadata(openvdb::GridBase& grid, const Volume& volume, const PoreSettings& s, std::size_t poreCount) {
  grid.setTransform(volume.impl().grid->transform().copy());
  grid.insertMeta("ctvdb_version", openvdb::StringMetadata(CTVDB_VERSION));
  grid.insertMeta("units", openvdb::StringMetadata(volume.scan().units));
  std::string thresholds;
  for (double t : s.features.thresholds) thresholds += (thresholds.empty() ? "" : " ") + std::to_string(t);
  grid.insertMeta("ctvdb_class_thresholds", openvdb::StringMetadata(thresholds));
  grid.insertMeta("ctvdb_min_pore_voxels", openvdb::Int64Metadata(s.features.minSize));
  grid.insertMeta("ctvdb_max_pore_voxels", openvdb::Int64Metadata(s.features.maxSize));
  grid.insertMeta("ctvdb_connectivity", openvdb::Int32Metadata(s.features.connectivity26 ? 26 : 6));
  grid.insertMeta("ctvdb_air_level", openvdb::DoubleMetadata(s.pores.airLevel));
  grid.insertMeta("ctvdb_pore_count", openvdb::Int64Metadata(static_cast<std::int64_t>(poreCount)));
  grid.insertMeta("ctvdb_feature_size_too_big", openvdb::FloatMetadata(kTooBig));
  grid.insertMeta("ctvdb_source", openvdb::StringMetadata(volume.info().sourcePath));
}

}  // namespace

void writePoresVdb(const Volume& volume, const FeatureSize& fs, const std::vector<Pore>& pores,
                   const PoreSettings& settings, const std::string& path, io::Interrupter* progress) {
  initializeGrids();
  std::vector<float> idOfRegion(fs.regions().size(), 0.0f);
  for (const auto& p : pores) idOfRegion[p.region] = static_cast<float>(p.id);
  auto poreId = buildGrid<openvdb::FloatGrid>(
      fs, 0.0f,
      [&](std::int64_t b, float* v) { return fs.blockIsUniform(b) && (*v = idOfRegion[fs.regionOfBlock(b)], true); },
      [&](std::int64_t x, std::int64_t y, std::int64_t z) { return idOfRegion[fs.regionOf(x, y, z)]; });
  auto featureSize = buildGrid<openvdb::FloatGrid>(
      fs, 0.0f, [&](std::int64_t b, float* v) { return fs.blockIsUniform(b) && (*v = fs.tag(fs.regionOfBlock(b)), true); },
      [&](std::int64_t x, std::int64_t y, std::int64_t z) { return fs.featureSize(x, y, z); });
  auto mask = openvdb::BoolGrid::create(false);
  mask->tree().topologyUnion(poreId->tree());
  mask->tree().voxelizeActiveTiles();
  for (auto it = mask->tree().beginValueOn(); it; ++it) it.setValue(true);
  poreId->setName("pore_id");
  featureSize->setName("feature_size");
  mask->setName("pores");
  poreId->setGridClass(openvdb::GRID_FOG_VOLUME);
  featureSize->setGridClass(openvdb::GRID_FOG_VOLUME);
  for (openvdb::GridBase* g : {static_cast<openvdb::GridBase*>(poreId.get()), static_cast<openvdb::GridBase*>(featureSize.get()),
                               static_cast<openvdb::GridBase*>(mask.get())})
    addMetadata(*g, volume, settings, pores.size());

  writeGridsAtomically(path, openvdb::GridCPtrVec{poreId, featureSize, mask}, progress);
}

std::string poresCsvHeader() {
  return "id,voxels,volume,equivalent_diameter,centroid_i,centroid_j,centroid_k,centroid_x,centroid_y,centroid_z,"
         "bbox_i0,bbox_j0,bbox_k0,bbox_i1,bbox_j1,bbox_k1,surface_area,sphericity,mean_density,distance_to_surface";
}

void writePoresCsv(const Volume&, const std::vector<Pore>& pores, const std::string& path) {
  std::string s = poresCsvHeader() + "\n";
  char line[512];
  for (const auto& p : pores) {
    std::snprintf(line, sizeof(line),
                  "%d,%lld,%.6g,%.6g,%.4f,%.4f,%.4f,%.6g,%.6g,%.6g,%lld,%lld,%lld,%lld,%lld,%lld,%.6g,%.4f,%.6g,%.6g\n", p.id,
                  (long long)p.voxels, p.volume, p.equivalentDiameter, p.centroidIndex[0], p.centroidIndex[1],
                  p.centroidIndex[2], p.centroidWorld[0], p.centroidWorld[1], p.centroidWorld[2], (long long)p.bboxMin[0],
                  (long long)p.bboxMin[1], (long long)p.bboxMin[2], (long long)p.bboxMax[0], (long long)p.bboxMax[1],
                  (long long)p.bboxMax[2], p.surfaceArea, p.sphericity, p.meanDensity, p.distanceToSurface);
    s += line;
  }
  io::writeFileAtomically(path, s);
}

void writePoresJson(const Volume& volume, const std::vector<Pore>& pores, const PoreSettings& settings,
                    const std::string& path) {
  nlohmann::json j;
  j["ctvdb_version"] = CTVDB_VERSION;
  j["scan"] = volume.info().sourcePath;
  j["units"] = volume.scan().units;
  j["settings"] = {{"class_thresholds", settings.features.thresholds},
                   {"min_pore_voxels", settings.features.minSize},
                   {"max_pore_voxels", settings.features.maxSize},
                   {"connectivity", settings.features.connectivity26 ? 26 : 6},
                   {"air_level", settings.pores.airLevel},
                   {"material_peaks", settings.levels.peaks},
                   {"noise_sigma", settings.levels.noiseSigma},
                   {"explanation", settings.explanation}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : pores)
    list.push_back({{"id", p.id},
                    {"voxels", p.voxels},
                    {"volume", p.volume},
                    {"volume_voxels", p.volumeVoxels},
                    {"equivalent_diameter", p.equivalentDiameter},
                    {"centroid_index", p.centroidIndex},
                    {"centroid_world", p.centroidWorld},
                    {"bbox_min", p.bboxMin},
                    {"bbox_max", p.bboxMax},
                    {"surface_area", p.surfaceArea},
                    {"sphericity", p.sphericity},
                    {"mean_density", p.meanDensity},
                    {"distance_to_surface", p.distanceToSurface}});
  j["pores"] = list;
  io::writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace ctvdb::sparse
