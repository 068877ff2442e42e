#include "sparse/pore_export.h"

#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "sparse/pore_columns.h"
#include "sparse/vdb_write.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

// Builds a grid block by block: uniform(b, &value) says whether block b is one value (a tile, or
// nothing when it equals the background); otherwise voxel(x, y, z) gives each value. The block
// rows (along x) are built in parallel, each keeping only its leaves and tiles, and added in order.
template <typename GridT, typename UniformFn, typename VoxelFn>
typename GridT::Ptr buildGrid(const FeatureSize& fs, typename GridT::ValueType background, UniformFn uniform, VoxelFn voxel) {
  using LeafT = typename GridT::TreeType::LeafNodeType;
  using ValueT = typename GridT::ValueType;
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  struct Row {
    std::vector<std::unique_ptr<LeafT>> leaves;
    std::vector<std::pair<openvdb::Coord, ValueT>> tiles;
  };
  std::vector<Row> rows(static_cast<std::size_t>(nb[2] * nb[1]));
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb[2] * nb[1], 1), [&](const auto& r) {
    for (std::int64_t row = r.begin(); row != r.end(); ++row) {  // a row of blocks along x
      const std::int64_t by = row % nb[1], bz = row / nb[1];
      Row found;
      for (std::int64_t bx = 0; bx < nb[0]; ++bx) {
        const std::int64_t b = (bz * nb[1] + by) * nb[0] + bx;
        const openvdb::Coord origin(int(bx * 8), int(by * 8), int(bz * 8));
        const bool full = (bx + 1) * 8 <= dims[0] && (by + 1) * 8 <= dims[1] && (bz + 1) * 8 <= dims[2];
        ValueT u{};
        if (uniform(b, &u) && (full || u == background)) {
          if (!(u == background)) found.tiles.push_back({origin, u});
          continue;
        }
        auto leaf = std::make_unique<LeafT>(origin, background, false);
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
        if (any) found.leaves.push_back(std::move(leaf));
      }
      rows[static_cast<std::size_t>(row)] = std::move(found);
    }
  });
  auto grid = GridT::create(background);
  auto acc = grid->getAccessor();
  for (Row& row : rows) {
    for (auto& leaf : row.leaves) acc.addLeaf(leaf.release());
    for (const auto& [origin, value] : row.tiles) acc.addTile(1, origin, value, true);
    row = {};
  }
  return grid;
}

// The pore_id grid: each pore's own voxels (below its local threshold) carry its id; a pore's
// voxels are its own, so they are set straight into the tree, one leaf for each block they touch.
openvdb::FloatGrid::Ptr poreIdGrid(const std::vector<Pore>& pores) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  for (const auto& p : pores)
    for (const auto& v : p.voxelList) acc.setValueOn(openvdb::Coord(v[0], v[1], v[2]), static_cast<float>(p.id));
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

// The pores' voxels: the topology of pore_id, every value true.
openvdb::BoolGrid::Ptr poreMaskGrid(const openvdb::FloatGrid& poreId) {
  auto mask = openvdb::BoolGrid::create(false);
  mask->tree().topologyUnion(poreId.tree());
  mask->tree().voxelizeActiveTiles();
  for (auto it = mask->tree().beginValueOn(); it; ++it) it.setValue(true);
  return mask;
}

// Each grid is made when it is written and let go of after, so that they are never in memory
// together (out of core, the feature-size grid alone is most of the budget). release: the pores
// whose voxel lists are let go of once pore_id and the mask hold them, or null.
void writeGrids(const Volume& volume, const FeatureSize& fs, const std::vector<Pore>& pores, std::vector<Pore>* release,
                const PoreSettings& settings, const std::string& path, io::Interrupter* progress) {
  initializeGrids();
  auto named = [&](openvdb::GridBase::Ptr grid, const char* name, bool fog) -> openvdb::GridBase::ConstPtr {
    grid->setName(name);
    if (fog) grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    addMetadata(*grid, volume, settings, pores.size());
    return grid;
  };
  openvdb::BoolGrid::Ptr mask;
  const std::vector<GridMaker> grids{
      [&] {
        auto poreId = poreIdGrid(pores);
        mask = poreMaskGrid(*poreId);
        if (release)
          for (Pore& p : *release) std::vector<std::array<std::int32_t, 3>>().swap(p.voxelList);
        return named(poreId, "pore_id", true);
      },
      // A block whose regions share one tag (most of the part's surface: too-big air against
      // too-big material) is a tile, not a leaf of equal values.
      [&] {
        return named(buildGrid<openvdb::FloatGrid>(
                         fs, 0.0f, [&](std::int64_t b, float* v) { return fs.blockTag(b, v); },
                         [&](std::int64_t x, std::int64_t y, std::int64_t z) { return fs.featureSize(x, y, z); }),
                     "feature_size", true);
      },
      [&] { return named(std::move(mask), "pores", false); }};
  writeGridsAtomically(path, grids, progress);
}

}  // namespace

void writePoresVdb(const Volume& volume, const FeatureSize& fs, const std::vector<Pore>& pores,
                   const PoreSettings& settings, const std::string& path, io::Interrupter* progress) {
  writeGrids(volume, fs, pores, nullptr, settings, path, progress);
}

void writePoresVdb(const Volume& volume, const FeatureSize& fs, std::vector<Pore>&& pores, const PoreSettings& settings,
                   const std::string& path, io::Interrupter* progress) {
  writeGrids(volume, fs, pores, &pores, settings, path, progress);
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
          {"noise_blocks_chosen_by", n.blocksByMean ? "mean" : "voxels"},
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
