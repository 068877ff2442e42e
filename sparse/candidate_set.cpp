#include "sparse/candidate_set.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "sparse/block_selection.h"
#include "sparse/block_table.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

using Voxel = std::array<std::int32_t, 3>;
constexpr std::int64_t kReach = 4;  // voxels a measurement reads around its seed's box
constexpr std::int64_t kMeasureBandLayers = 16;  // block layers of candidates measured with one block table

constexpr std::int64_t kSeedBlocksAtOnce = 1 << 14;  // blocks gathered in parallel before their merge

// Whether any voxel of block b is in a candidate's region: a look at the block's regions only.
bool holdsACandidate(const FeatureSize& labels, const std::vector<std::int32_t>& candidateOf, std::int64_t b) {
  const auto [first, last] = labels.nodesOfBlock(b);
  for (std::size_t node = first; node < last; ++node)
    if (candidateOf[labels.nodeRegion_[node]] >= 0) return true;
  return false;
}

// The seeds (each candidate's voxels in its labelling), in block order. Each seed is reserved at
// its region's size (exact: the seed is the region), and the blocks are gathered in parallel a
// fixed run of blocks at a time, each run appended in block order before the next: the voxels in
// flight are one run's, not the scan's.
std::vector<std::vector<Voxel>> gatherSeeds(const FeatureSize& labels, const std::vector<std::int32_t>& candidateOf) {
  const auto& nb = labels.blocks();
  const auto& dims = labels.dims();
  const std::int64_t nBlocks = nb[0] * nb[1] * nb[2];
  std::vector<std::vector<Voxel>> seeds;
  std::int32_t count = 0;
  for (std::int32_t c : candidateOf) count = std::max(count, c + 1);
  seeds.resize(static_cast<std::size_t>(count));
  for (std::size_t r = 0; r < candidateOf.size(); ++r)
    if (candidateOf[r] >= 0) seeds[candidateOf[r]].reserve(static_cast<std::size_t>(labels.regions()[r].size));
  std::vector<std::vector<std::pair<std::int32_t, Voxel>>> perBlock(
      static_cast<std::size_t>(std::min(nBlocks, kSeedBlocksAtOnce)));
  for (std::int64_t run = 0; run < nBlocks; run += kSeedBlocksAtOnce) {
    const std::int64_t runEnd = std::min(nBlocks, run + kSeedBlocksAtOnce);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(run, runEnd, 256), [&](const auto& r) {
      for (std::int64_t b = r.begin(); b != r.end(); ++b) {
        auto& found = perBlock[static_cast<std::size_t>(b - run)];
        if (!holdsACandidate(labels, candidateOf, b)) continue;
        const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
        for (std::int64_t z = bz * 8; z < std::min(dims[2], bz * 8 + 8); ++z)
          for (std::int64_t y = by * 8; y < std::min(dims[1], by * 8 + 8); ++y)
            for (std::int64_t x = bx * 8; x < std::min(dims[0], bx * 8 + 8); ++x) {
              const std::int32_t c = candidateOf[labels.regionOf(x, y, z)];
              if (c >= 0) found.push_back({c, {std::int32_t(x), std::int32_t(y), std::int32_t(z)}});
            }
      }
    });
    for (std::int64_t b = run; b < runEnd; ++b) {
      auto& found = perBlock[static_cast<std::size_t>(b - run)];
      for (const auto& [c, v] : found) seeds[c].push_back(v);
      found = {};
    }
  }
  return seeds;
}

// Block index * 512 + the offset in the block (x << 6 | y << 3 | z) of the seed's first voxel:
// regions are numbered in this order.
std::int64_t firstVoxelKey(const std::vector<Voxel>& seed, const std::array<std::int64_t, 3>& nb) {
  std::int64_t first = -1;
  for (const auto& v : seed) {
    const std::int64_t b = ((std::int64_t(v[2]) >> 3) * nb[1] + (v[1] >> 3)) * nb[0] + (v[0] >> 3);
    const std::int64_t key = b * 512 + (((v[0] & 7) << 6) | ((v[1] & 7) << 3) | (v[2] & 7));
    if (first < 0 || key < first) first = key;
  }
  return first;
}

struct Box {
  std::array<std::int64_t, 3> lo, hi;  // inclusive
};

Box measuredBox(const std::vector<Voxel>& seed, const std::array<std::int64_t, 3>& dims) {
  Box box{{dims[0], dims[1], dims[2]}, {-1, -1, -1}};
  for (const auto& v : seed)
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::min<std::int64_t>(box.lo[a], v[a]);
      box.hi[a] = std::max<std::int64_t>(box.hi[a], v[a]);
    }
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::max<std::int64_t>(0, box.lo[a] - kReach);
    box.hi[a] = std::min<std::int64_t>(dims[a] - 1, box.hi[a] + kReach);
  }
  return box;
}

// What a voxel of the window is to the candidate `own`.
class RoleOf {
 public:
  RoleOf(const CandidateSet& set, const std::vector<std::uint8_t>& outside) : set_(set), outside_(outside) {}
  VoxelRole operator()(std::uint32_t own, std::int64_t x, std::int64_t y, std::int64_t z) const {
    const FeatureSize& labels = *set_.labels;
    const std::uint32_t r = labels.regionOf(x, y, z);
    if (r == own) return VoxelRole::Own;
    const bool air = labels.regions()[r].materialClass == 0;
    const float tag = labels.tag(r);  // 0: a region too small to be a candidate, part of the noise
    switch (set_.kind) {
      case CandidateKind::Pore:
        if (!air || tag == 0.0f) return VoxelRole::Material;
        return outside_[r] ? VoxelRole::Boundary : VoxelRole::Other;
      case CandidateKind::Bright: {  // the mirror of a pore's roles: dark noise is material to it
        if (!air) return tag == 0.0f ? VoxelRole::Material : VoxelRole::Other;  // another bright region
        return outside_[set_.pores->regionOf(x, y, z)] ? VoxelRole::Boundary : VoxelRole::Material;
      }
      case CandidateKind::Speck:
        if (air) return outside_[r] ? VoxelRole::Material : VoxelRole::Other;
        if (tag == 0.0f) return VoxelRole::Material;
        return tag == kTooBig ? VoxelRole::Boundary : VoxelRole::Other;
      case CandidateKind::Pocket: {  // the rest as a pore of the pore labelling sees it
        const std::uint32_t p = set_.pores->regionOf(x, y, z);
        if (set_.pores->regions()[p].materialClass != 0 || set_.pores->tag(p) == 0.0f) return VoxelRole::Material;
        return outside_[p] ? VoxelRole::Boundary : VoxelRole::Other;
      }
    }
    return VoxelRole::Other;
  }
  bool isOutside(std::int64_t x, std::int64_t y, std::int64_t z) const { return outside_[set_.pores->regionOf(x, y, z)]; }
  // Speck: the part (a too-big region of material) is in reach.
  bool isPart(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const std::uint32_t r = set_.labels->regionOf(x, y, z);
    return set_.labels->regions()[r].materialClass != 0 && set_.labels->tag(r) == kTooBig;
  }

 private:
  const CandidateSet& set_;
  const std::vector<std::uint8_t>& outside_;
};

// Measures the candidates `which`, whose boxes (measuredBox) lie in block layers [bz0, bz1) of the grid.
template <typename GridT>
void measureInWindow(const GridT& grid, std::int64_t bz0, std::int64_t bz1, const VolumeInfo& info,
                     const CandidateSet& set, const RoleOf& roles, const CandidateLevels& base, const NoiseModel& noise,
                     const std::vector<std::vector<Voxel>>& seeds, const std::vector<Box>& boxes,
                     const std::vector<std::size_t>& which, std::vector<MeasuredCandidate>& out) {
  using TreeT = typename GridT::TreeType;
  const auto& dims = info.scan.dims;
  const BlockTable<TreeT> table(grid.tree(), dims, bz0, bz1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, which.size(), 1), [&](const auto& r) {
    for (std::size_t wi = r.begin(); wi != r.end(); ++wi) {
      const std::size_t c = which[wi];
      const auto& seed = seeds[c];
      // A pocket is a pore inside the outside air; regions of the lower labelling inside pores
      // of the pore labelling are those pores again.
      if (set.kind == CandidateKind::Pocket && !roles.isOutside(seed[0][0], seed[0][1], seed[0][2])) continue;
      MeasuredCandidate& m = out[c];
      m.region = set.regions[c];
      m.seedVoxels = static_cast<std::int64_t>(seed.size());
      m.firstVoxel = firstVoxelKey(seed, set.labels->blocks());
      const Box& box = boxes[c];
      CandidateWindow w;
      w.origin = box.lo;
      for (int a = 0; a < 3; ++a) w.size[a] = box.hi[a] - box.lo[a] + 1;
      const std::size_t n = static_cast<std::size_t>(w.size[0] * w.size[1] * w.size[2]);
      w.values.resize(n);
      w.role.resize(n);
      bool nearPart = set.kind != CandidateKind::Speck;
      std::size_t i = 0;
      for (std::int64_t z = box.lo[2]; z <= box.hi[2]; ++z)
        for (std::int64_t y = box.lo[1]; y <= box.hi[1]; ++y)
          for (std::int64_t x = box.lo[0]; x <= box.hi[0]; ++x, ++i) {
            const auto& e = table.at(x >> 3, y >> 3, z >> 3);
            const double v = info.toValue(static_cast<double>(BlockTable<TreeT>::voxel(e, int(x & 7), int(y & 7), int(z & 7))));
            w.values[i] = set.orientOffset + set.orientSign * v;
            w.role[i] = roles(m.region, x, y, z);
            if (!nearPart && roles.isPart(x, y, z)) nearPart = true;
          }
      if (!nearPart) continue;
      CandidateLevels levels = base;
      std::array<double, 3> centre{0, 0, 0};
      for (const auto& v : seed)
        for (int a = 0; a < 3; ++a) centre[a] += v[a];
      for (double& x : centre) x /= static_cast<double>(seed.size());
      levels.sigma = noise.sigmaAt(centre, base.sigma);
      levels.correlationVolume = noise.correlationVolume;
      m.measure = measureCandidate(w, seed, levels);
      // Pores and pockets: the boundary is the outside air.
      const auto& sp = info.scan.spacing;
      m.openToSurface = m.measure.nearBoundary;
      if (!m.measure.gasFraction.empty()) {
        PoreWindow shapeWindow{w.origin, w.size, sp, std::move(m.measure.gasFraction), {}};
        const double gap = m.measure.shellLevel - m.measure.gasLevel;
        const double volume = gap > 0 ? std::max(0.0, m.measure.deficit / gap) * sp[0] * sp[1] * sp[2] : 0.0;
        m.shape = measurePoreShape(shapeWindow, volume);
        m.hasShape = true;
        m.measure.gasFraction = {};
      }
      m.exposedFaces = m.measure.exposedFaces[0] * sp[1] * sp[2] + m.measure.exposedFaces[1] * sp[0] * sp[2] +
                       m.measure.exposedFaces[2] * sp[0] * sp[1];
    }
  });
}

}  // namespace

std::vector<std::uint8_t> outsideRegions(const FeatureSize& labels) {
  std::vector<std::uint8_t> outside(labels.regions().size(), 0);
  for (std::size_t r = 0; r < outside.size(); ++r)
    outside[r] = labels.regions()[r].materialClass == 0 && labels.regions()[r].touchesBorder;
  return outside;
}

namespace {

// The candidates in windows: in memory one, the whole scan; else groups of candidates in z
// order of their boxes' lowest slice, each group's window holding only its boxes' blocks
// (BlockSelection), as many as the plan's window allows, read once.
struct MeasureGroup {
  std::vector<std::size_t> which;
  std::int64_t z0 = 0, z1 = 0;  // slices
};

std::int64_t boxBlocks(const Box& b) {
  std::int64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= (b.hi[a] >> 3) - (b.lo[a] >> 3) + 1;
  return n;
}

std::vector<MeasureGroup> measureGroups(const ScanChunks& chunks, const ChunkPlan& plan, const std::vector<Box>& boxes) {
  const VolumeInfo& info = chunks.header().info();
  std::vector<std::size_t> order(boxes.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return boxes[a].lo[2] < boxes[b].lo[2]; });
  std::vector<MeasureGroup> groups;
  if (chunks.inMemory()) {
    if (!order.empty()) groups.push_back({std::move(order), 0, info.scan.dims[2]});
    return groups;
  }
  // A bound on the group's blocks: the sum of its boxes' (boxes overlap, so fewer are read).
  const std::int64_t limit = std::max<std::int64_t>(1, plan.windowBytes / windowBytesPerBlock(info));
  std::int64_t blocks = 0;
  for (std::size_t c : order) {
    const std::int64_t n = boxBlocks(boxes[c]);
    if (groups.empty() || blocks + n > limit) {
      groups.push_back({{}, boxes[c].lo[2], 0});
      blocks = 0;
    }
    groups.back().which.push_back(c);
    groups.back().z1 = std::max(groups.back().z1, boxes[c].hi[2] + 1);
    blocks += n;
  }
  return groups;
}

}  // namespace

std::vector<MeasuredCandidate> measureCandidates(ScanChunks& chunks, const ChunkPlan& plan, const CandidateSet& set,
                                                 const CandidateLevels& levels, const NoiseModel& noise,
                                                 io::Interrupter* progress) {
  const FeatureSize& labels = *set.labels;
  std::vector<std::int32_t> candidateOf(labels.regions().size(), -1);
  for (std::size_t c = 0; c < set.regions.size(); ++c) candidateOf[set.regions[c]] = static_cast<std::int32_t>(c);
  const std::vector<std::vector<Voxel>> seeds = gatherSeeds(labels, candidateOf);
  std::vector<MeasuredCandidate> out(set.regions.size());
  const std::vector<std::uint8_t> outside = outsideRegions(*set.pores);
  const RoleOf roles(set, outside);
  const auto& dims = labels.dims();
  std::vector<Box> boxes(seeds.size());
  for (std::size_t c = 0; c < seeds.size(); ++c) boxes[c] = measuredBox(seeds[c], dims);
  const VolumeInfo& info = chunks.header().info();
  const std::vector<MeasureGroup> groups = measureGroups(chunks, plan, boxes);
  std::size_t done = 0;
  for (const MeasureGroup& group : groups) {
    Volume window;
    if (chunks.inMemory()) {
      window = chunks.window(group.z0, group.z1);
    } else {
      BlockSelection only(labels.blocks()[0], labels.blocks()[1], group.z0 / 8, (group.z1 + 7) / 8);
      for (std::size_t c : group.which) only.addBox(boxes[c].lo, boxes[c].hi);
      window = chunks.selectedWindow(group.z0, group.z1, only);
    }
    // In bands of block layers by the boxes' lowest slice, each with a block table of only the
    // layers its boxes reach: in memory the window is the whole scan (128 MB of table at 8 GB).
    std::map<std::int64_t, std::vector<std::size_t>> bands;
    for (std::size_t c : group.which) bands[boxes[c].lo[2] / (8 * kMeasureBandLayers)].push_back(c);
    for (const auto& [band, which] : bands) {
      std::int64_t bz0 = std::numeric_limits<std::int64_t>::max(), bz1 = 0;
      for (std::size_t c : which) {
        bz0 = std::min(bz0, boxes[c].lo[2] / 8);
        bz1 = std::max(bz1, boxes[c].hi[2] / 8 + 1);
      }
      visitGrid(window, [&](const auto& grid) {
        measureInWindow(grid, bz0, bz1, info, set, roles, levels, noise, seeds, boxes, which, out);
      });
      done += which.size();
      if (progress && progress->wasInterrupted(io::percentOf(static_cast<std::int64_t>(done),
                                                              static_cast<std::int64_t>(boxes.size()))))
        throw io::Cancelled();
    }
  }
  return out;
}

}  // namespace ctvdb::sparse
