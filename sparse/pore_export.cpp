#include "sparse/pore_export.h"

#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <unordered_map>
#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "sparse/pore_columns.h"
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
  // Each pore's own voxels (below its local threshold) carry its id, block by block.
  const auto& nb = fs.blocks();
  std::unordered_map<std::int64_t, std::vector<std::pair<int, float>>> idsOfBlock;
  for (const auto& p : pores)
    for (const auto& v : p.voxelList) {
      const std::int64_t b = ((std::int64_t(v[2]) >> 3) * nb[1] + (v[1] >> 3)) * nb[0] + (v[0] >> 3);
      idsOfBlock[b].push_back({((v[0] & 7) << 6) | ((v[1] & 7) << 3) | (v[2] & 7), static_cast<float>(p.id)});
    }
  auto poreId = buildGrid<openvdb::FloatGrid>(
      fs, 0.0f, [&](std::int64_t b, float* v) { return idsOfBlock.count(b) == 0 && (*v = 0.0f, true); },
      [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        const std::int64_t b = ((z >> 3) * nb[1] + (y >> 3)) * nb[0] + (x >> 3);
        const int o = int(((x & 7) << 6) | ((y & 7) << 3) | (z & 7));
        for (const auto& [offset, id] : idsOfBlock.at(b))
          if (offset == o) return id;
        return 0.0f;
      });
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

void writePoresCsv(const Volume&, const std::vector<Pore>& pores, const std::string& path) {
  std::string s = poresCsvHeader() + "\n";
  for (const auto& p : pores) s += poreCsvRow(p) + "\n";
  io::writeFileAtomically(path, s);
}

PoreSummary summarizePores(const PoreSearch& search, const io::ScanInfo& scan,
                           const std::vector<RegionOfInterest>& regions) {
  PoreSummary s;
  s.part = partPorosity(search.features, search.pores, scan);
  s.regions = regionPorosity(search.features, search.pores, scan, regions);
  s.distribution = sizeDistribution(search.pores, scan);
  return s;
}

nlohmann::json porosityJson(const RegionPorosity& r) {
  return {{"name", r.name},          {"box", {r.lo[0], r.lo[1], r.lo[2], r.hi[0], r.hi[1], r.hi[2]}},
          {"part_volume", r.partVolume}, {"pore_volume", r.poreVolume},
          {"porosity_percent", r.porosityPercent}, {"pore_count", r.poreCount},
          {"largest_equivalent_diameter", r.largestDiameter}, {"largest_pore_id", r.largestId}};
}

namespace {

// The null's most significant clusters, descending: the tail the false-alarm estimate is read
// from (a large noisy scan holds millions of noise clusters; the JSON keeps its top).
constexpr std::size_t kNullListed = 1000;
std::vector<double> mostSignificantNull(const FalseAlarmModel& model) {
  const std::vector<double>& all = model.nullSignificance();
  return {all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), kNullListed))};
}

}  // namespace

nlohmann::json poreSignificanceJson(const PoreSearch& search) {
  const PoreSettings& settings = search.settings;
  const NoiseModel& n = settings.pores.noise;
  return {{"noise_sigma", settings.pores.noiseSigma},
          {"noise_blocks", n.measuredBlocks},
          {"noise_autocorrelation", n.autocorrelation},
          {"correlation_volume", n.correlationVolume},
          {"noise_clusters_bright", search.null.brightSignificance.size()},
          {"noise_clusters_surface", search.null.speckSignificance.size()},
          {"noise_structures_left_out", search.null.structures},
          {"noise_cluster_significances", mostSignificantNull(search.falseAlarms)},
          {"candidates", search.candidates},
          {"min_significance", search.minSignificance},
          {"min_significance_derived", search.minSignificanceDerived},
          {"expected_false_pores", search.expectedFalsePores},
          {"iso_fraction", settings.pores.isoFraction},
          {"detection_iso_fraction", settings.pores.detectionIsoFraction}};
}

nlohmann::json poreSettingsJson(const PoreSearch& search) {
  const PoreSettings& settings = search.settings;
  return {{"class_thresholds", settings.features.thresholds},
          {"min_pore_voxels", settings.features.minSize},
          {"max_pore_voxels", settings.features.maxSize},
          {"connectivity", settings.features.connectivity26 ? 26 : 6},
          {"air_level", settings.pores.airLevel},
          {"material_peaks", settings.levels.peaks},
          {"explanation", settings.explanation}};
}

nlohmann::json sizeDistributionJson(const std::vector<SizeClass>& classes) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : classes)
    list.push_back({{"diameter_min", c.diameterMin}, {"diameter_max", c.diameterMax}, {"count", c.count},
                    {"volume", c.volume}, {"cumulative_count_fraction", c.cumulativeCount},
                    {"cumulative_volume_fraction", c.cumulativeVolumeFraction}});
  return list;
}

void writePoresJson(const Volume& volume, const PoreSearch& search, const PoreSummary& summary, const std::string& path) {
  const std::vector<Pore>& pores = search.pores;
  nlohmann::json j;
  j["ctvdb_version"] = CTVDB_VERSION;
  j["scan"] = volume.info().sourcePath;
  j["units"] = volume.scan().units;
  j["settings"] = poreSettingsJson(search);
  j["significance"] = poreSignificanceJson(search);
  j["porosity"] = porosityJson(summary.part);
  j["regions"] = nlohmann::json::array();
  for (const auto& r : summary.regions) j["regions"].push_back(porosityJson(r));
  j["distribution"] = sizeDistributionJson(summary.distribution);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : pores) {
    nlohmann::json row;
    for (const auto& c : poreColumns()) {
      const double v = c.value(p);
      if (c.integer) row[c.name] = std::llround(v);
      else row[c.name] = v;
    }
    row["volume_voxels"] = p.volumeVoxels;
    list.push_back(row);
  }
  j["pores"] = list;
  io::writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace ctvdb::sparse
