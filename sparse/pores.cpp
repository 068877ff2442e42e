#include "sparse/pores.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sparse/running_mean.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

// A pore's partial-volume sums: volume = deficit / (material - gas).
struct PartialVolume {
  double deficit = 0;   // sum of (M - v) over the pore and its shell
  double material = 0;  // M
  double gas = 0;       // the interior's level, NaN when the pore has no interior
};

// Volume, diameter, sphericity and surface distance, once the scan's gas level is known: the
// median interior level of the pores that have one (small pores have none), else the air peak.
void finishPores(std::vector<Pore>& pores, const std::vector<PartialVolume>& pvs, double airLevel, double voxelVolume) {
  std::vector<double> gases;
  for (const auto& pv : pvs)
    if (!std::isnan(pv.gas)) gases.push_back(pv.gas);
  double gas = airLevel;
  if (!gases.empty()) {
    std::sort(gases.begin(), gases.end());
    gas = gases[gases.size() / 2];
  }
  for (std::size_t p = 0; p < pores.size(); ++p) {
    Pore& pore = pores[p];
    const double A = std::isnan(pvs[p].gas) ? gas : pvs[p].gas;
    const double M = pvs[p].material;
    pore.volumeVoxels = M > A ? std::max(pvs[p].deficit / (M - A), 0.0) : static_cast<double>(pore.voxels);
    pore.volume = pore.volumeVoxels * voxelVolume;
    pore.equivalentDiameter = std::cbrt(6.0 * pore.volume / M_PI);
    pore.sphericity =
        pore.surfaceArea > 0 ? std::cbrt(M_PI) * std::pow(6.0 * pore.volume, 2.0 / 3.0) / pore.surfaceArea : 0.0;
    const double d = pore.distanceToSurface;
    pore.distanceToSurface = std::isfinite(d) ? std::max(0.0, d - 0.5 * pore.equivalentDiameter) : -1.0;
  }
}

struct PoreVoxel {
  std::int32_t pore;
  std::int32_t x, y, z;
};

// Which blocks hold outside air: 0 none, 1 all of it (uniform), 2 some voxels.
std::vector<std::uint8_t> outsideBlocks(const FeatureSize& fs, const std::vector<std::uint8_t>& outsideRegion) {
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  const std::int64_t n = nb[0] * nb[1] * nb[2];
  std::vector<std::uint8_t> kind(static_cast<std::size_t>(n), 0);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 256), [&](const auto& r) {
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      if (fs.blockIsUniform(b)) {
        kind[b] = outsideRegion[fs.regionOfBlock(b)] ? 1 : 0;
        continue;
      }
      const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
      for (std::int64_t x = bx * 8; x < std::min(dims[0], bx * 8 + 8) && !kind[b]; ++x)
        for (std::int64_t y = by * 8; y < std::min(dims[1], by * 8 + 8) && !kind[b]; ++y)
          for (std::int64_t z = bz * 8; z < std::min(dims[2], bz * 8 + 8); ++z)
            if (outsideRegion[fs.regionOf(x, y, z)]) {
              kind[b] = 2;
              break;
            }
    }
  });
  return kind;
}

// Distance in world units from c (index space) to the nearest outside voxel, searching rings
// of blocks outward until no nearer voxel can remain.
double distanceToOutside(const FeatureSize& fs, const std::vector<std::uint8_t>& outsideRegion,
                         const std::vector<std::uint8_t>& kind, const std::array<double, 3>& c,
                         const std::array<double, 3>& spacing) {
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  const double minSpacing = std::min({spacing[0], spacing[1], spacing[2]});
  std::int64_t cb[3];
  for (int a = 0; a < 3; ++a) cb[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(c[a])) >> 3, 0, nb[a] - 1);
  double best = std::numeric_limits<double>::infinity();
  auto dist2 = [&](double x, double y, double z) {
    const double dx = (x - c[0]) * spacing[0], dy = (y - c[1]) * spacing[1], dz = (z - c[2]) * spacing[2];
    return dx * dx + dy * dy + dz * dz;
  };
  const std::int64_t maxR = std::max({nb[0], nb[1], nb[2]});
  double best2 = best;
  for (std::int64_t R = 0; R <= maxR; ++R) {
    for (std::int64_t bz = cb[2] - R; bz <= cb[2] + R; ++bz)
      for (std::int64_t by = cb[1] - R; by <= cb[1] + R; ++by)
        for (std::int64_t bx = cb[0] - R; bx <= cb[0] + R; ++bx) {
          if (std::max({std::abs(bx - cb[0]), std::abs(by - cb[1]), std::abs(bz - cb[2])}) != R) continue;
          if (bx < 0 || by < 0 || bz < 0 || bx >= nb[0] || by >= nb[1] || bz >= nb[2]) continue;
          const std::int64_t b = (bz * nb[1] + by) * nb[0] + bx;
          if (!kind[b]) continue;
          const std::int64_t lo[3] = {bx * 8, by * 8, bz * 8};
          const std::int64_t hi[3] = {std::min(dims[0], lo[0] + 8) - 1, std::min(dims[1], lo[1] + 8) - 1,
                                      std::min(dims[2], lo[2] + 8) - 1};
          if (kind[b] == 1) {  // the nearest point of the block's voxel centres
            const double p[3] = {std::clamp(c[0], double(lo[0]), double(hi[0])), std::clamp(c[1], double(lo[1]), double(hi[1])),
                                 std::clamp(c[2], double(lo[2]), double(hi[2]))};
            best2 = std::min(best2, dist2(std::round(p[0]), std::round(p[1]), std::round(p[2])));
            continue;
          }
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
            for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
              for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                if (outsideRegion[fs.regionOf(x, y, z)]) best2 = std::min(best2, dist2(double(x), double(y), double(z)));
        }
    best = std::sqrt(best2);
    if (best <= static_cast<double>(R) * 8.0 * minSpacing) break;
  }
  return best;
}

template <typename GridT>
void measure(const GridT& grid, const Volume& volume, const FeatureSize& fs, const PoreOptions& options,
             const std::vector<std::vector<PoreVoxel>>& voxelsOfPore, const std::vector<std::uint8_t>& outsideRegion,
             const std::vector<std::uint8_t>& outsideKind, const std::vector<std::size_t>& which,
             std::vector<Pore>& pores, std::vector<PartialVolume>& pvs) {
  const auto& scan = volume.scan();
  const auto& dims = scan.dims;
  const VolumeInfo& info = volume.info();
  const double faceArea[3] = {scan.spacing[1] * scan.spacing[2], scan.spacing[0] * scan.spacing[2],
                              scan.spacing[0] * scan.spacing[1]};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, which.size(), 1), [&](const auto& r) {
    auto acc = grid.getConstAccessor();
    auto value = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      return info.toValue(static_cast<double>(acc.getValue(openvdb::Coord(int(x), int(y), int(z)))));
    };
    for (std::size_t wi = r.begin(); wi != r.end(); ++wi) {
      const std::size_t p = which[wi];
      Pore& pore = pores[p];
      const auto& vox = voxelsOfPore[p];
      pore.voxels = static_cast<std::int64_t>(vox.size());
      // Index sums in integers (exact for any pore in any scan); densities compensated.
      std::int64_t sum[3] = {0, 0, 0};
      RunningMean density;
      double faces = 0;
      pore.bboxMin = {dims[0], dims[1], dims[2]};
      pore.bboxMax = {-1, -1, -1};
      for (const auto& v : vox) {
        const std::int64_t q[3] = {v.x, v.y, v.z};
        for (int a = 0; a < 3; ++a) {
          sum[a] += q[a];
          pore.bboxMin[a] = std::min(pore.bboxMin[a], q[a]);
          pore.bboxMax[a] = std::max(pore.bboxMax[a], q[a]);
        }
        density.add(value(v.x, v.y, v.z));
        for (int a = 0; a < 3; ++a)
          for (int s = -1; s <= 1; s += 2) {
            std::int64_t n[3] = {v.x, v.y, v.z};
            n[a] += s;
            if (n[a] < 0 || n[a] >= dims[a] || fs.regionOf(n[0], n[1], n[2]) != pore.region) faces += faceArea[a];
          }
      }
      const double count = static_cast<double>(vox.size());
      for (int a = 0; a < 3; ++a) {
        pore.centroidIndex[a] = static_cast<double>(sum[a]) / count;
        pore.centroidWorld[a] = scan.origin[a] + pore.centroidIndex[a] * scan.spacing[a];
      }
      pore.meanDensity = density.mean();
      pore.surfaceArea = faces / 1.5;

      // Partial volume over the pore and a 2-voxel shell; the local material level from the ring
      // 3-4 voxels out. Chebyshev distances come from dilating the pore inside its box.
      constexpr int kShell = 2, kRing = 4;
      std::int64_t lo[3], hi[3], n[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::max<std::int64_t>(0, pore.bboxMin[a] - kRing);
        hi[a] = std::min<std::int64_t>(dims[a] - 1, pore.bboxMax[a] + kRing);
        n[a] = hi[a] - lo[a] + 1;
      }
      std::vector<std::uint8_t> dist(static_cast<std::size_t>(n[0] * n[1] * n[2]), 0xFF);
      auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) -> std::uint8_t& {
        return dist[static_cast<std::size_t>(((z - lo[2]) * n[1] + (y - lo[1])) * n[0] + (x - lo[0]))];
      };
      for (const auto& v : vox) at(v.x, v.y, v.z) = 0;
      for (int d = 1; d <= kRing; ++d)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
          for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
            for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
              if (at(x, y, z) != 0xFF) continue;
              bool next = false;
              for (std::int64_t dz = -1; dz <= 1 && !next; ++dz)
                for (std::int64_t dy = -1; dy <= 1 && !next; ++dy)
                  for (std::int64_t dx = -1; dx <= 1 && !next; ++dx) {
                    const std::int64_t qx = x + dx, qy = y + dy, qz = z + dz;
                    if (qx < lo[0] || qy < lo[1] || qz < lo[2] || qx > hi[0] || qy > hi[1] || qz > hi[2]) continue;
                    if (at(qx, qy, qz) == d - 1) next = true;
                  }
              if (next) at(x, y, z) = static_cast<std::uint8_t>(d);
            }
      RunningMean ring;
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const std::uint8_t d = at(x, y, z);
            if (d < 3 || d > kRing) continue;
            const std::uint32_t region = fs.regionOf(x, y, z);
            if (fs.regions()[region].materialClass == 0) continue;
            ring.add(value(x, y, z));
          }
      const double M = ring.count() > 0 ? ring.mean() : options.materialLevel;
      // The gas level: the pore's own interior (voxels 2 or more from its edge) when it has one,
      // else the air peak.
      RunningMean core;
      for (const auto& v : vox) {
        bool interior = true;
        for (int dz = -2; dz <= 2 && interior; ++dz)
          for (int dy = -2; dy <= 2 && interior; ++dy)
            for (int dx = -2; dx <= 2 && interior; ++dx) {
              const std::int64_t qx = v.x + dx, qy = v.y + dy, qz = v.z + dz;
              if (qx < lo[0] || qy < lo[1] || qz < lo[2] || qx > hi[0] || qy > hi[1] || qz > hi[2] || at(qx, qy, qz) != 0)
                interior = false;
            }
        if (interior) {
          core.add(value(v.x, v.y, v.z));
        }
      }
      PartialVolume& pvOut = pvs[p];
      pvOut.material = M;
      pvOut.gas = core.count() >= 8 ? core.mean() : std::nan("");
      RunningMean pv;
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const std::uint8_t d = at(x, y, z);
            if (d > kShell) continue;
            if (d > 0) {
              const std::uint32_t region = fs.regionOf(x, y, z);
              if (region != pore.region && fs.regions()[region].materialClass == 0) continue;  // other air
            }
            pv.add(M - value(x, y, z));
          }
      pvOut.deficit = pv.sum();
      pore.distanceToSurface = distanceToOutside(fs, outsideRegion, outsideKind, pore.centroidIndex, scan.spacing);
    }
  });
}

}  // namespace

std::vector<Pore> findPores(const Volume& volume, const FeatureSize& fs, const PoreOptions& options,
                            io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return findPores(*chunks, wholeScanPlan(volume.info()), fs, options, progress);
}

std::vector<Pore> findPores(ScanChunks& chunks, const ChunkPlan& plan, const FeatureSize& fs,
                            const PoreOptions& options, io::Interrupter* progress) {
  const Volume& header = chunks.header();
  const auto& regions = fs.regions();
  std::vector<std::int32_t> poreOfRegion(regions.size(), -1);
  std::vector<std::uint8_t> outsideRegion(regions.size(), 0);
  std::vector<Pore> pores;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].materialClass != 0) continue;
    if (regions[r].touchesBorder) {
      outsideRegion[r] = 1;
      continue;
    }
    if (fs.tag(static_cast<std::uint32_t>(r)) <= 0.0f) continue;
    poreOfRegion[r] = static_cast<std::int32_t>(pores.size());
    Pore p;
    p.id = static_cast<int>(pores.size()) + 1;
    p.region = static_cast<std::uint32_t>(r);
    pores.push_back(p);
  }
  if (progress) progress->start("Measuring pores");
  // The pores' voxels, gathered per block and concatenated in block order.
  const auto& nb = fs.blocks();
  const auto& dims = fs.dims();
  const std::int64_t nBlocks = nb[0] * nb[1] * nb[2];
  std::vector<std::vector<PoreVoxel>> perBlock(static_cast<std::size_t>(nBlocks));
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nBlocks, 256), [&](const auto& r) {
    for (std::int64_t b = r.begin(); b != r.end(); ++b) {
      if (fs.blockIsUniform(b) && poreOfRegion[fs.regionOfBlock(b)] < 0) continue;
      const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
      for (std::int64_t z = bz * 8; z < std::min(dims[2], bz * 8 + 8); ++z)
        for (std::int64_t y = by * 8; y < std::min(dims[1], by * 8 + 8); ++y)
          for (std::int64_t x = bx * 8; x < std::min(dims[0], bx * 8 + 8); ++x) {
            const std::int32_t p = poreOfRegion[fs.regionOf(x, y, z)];
            if (p >= 0) perBlock[b].push_back({p, std::int32_t(x), std::int32_t(y), std::int32_t(z)});
          }
    }
  });
  std::vector<std::vector<PoreVoxel>> voxelsOfPore(pores.size());
  for (const auto& block : perBlock)
    for (const auto& v : block) voxelsOfPore[v.pore].push_back(v);
  perBlock.clear();
  const auto kind = outsideBlocks(fs, outsideRegion);
  std::vector<PartialVolume> pvs(pores.size());
  // Each pore is measured from the voxels of its box and a ring of 4 around it (clamped to the
  // scan): it goes to the chunk holding the box's lowest slice, whose window reaches up to the
  // highest slice any of its pores needs. So each pore sees exactly the voxels a whole pass does.
  constexpr std::int64_t kReach = 4;
  const std::int64_t chunkCount = static_cast<std::int64_t>(plan.chunks.size());
  std::vector<std::vector<std::size_t>> poresOfChunk(static_cast<std::size_t>(chunkCount));
  std::vector<std::int64_t> topOfChunk(static_cast<std::size_t>(chunkCount), 0);
  for (std::size_t p = 0; p < pores.size(); ++p) {
    std::int64_t zlo = dims[2], zhi = -1;
    for (const auto& v : voxelsOfPore[p]) {
      zlo = std::min<std::int64_t>(zlo, v.z);
      zhi = std::max<std::int64_t>(zhi, v.z);
    }
    zlo = std::max<std::int64_t>(0, zlo - kReach);
    zhi = std::min<std::int64_t>(dims[2] - 1, zhi + kReach);
    std::int64_t c = 0;
    while (c + 1 < chunkCount && plan.chunks[c + 1][0] * 8 <= zlo) ++c;
    poresOfChunk[c].push_back(p);
    topOfChunk[c] = std::max(topOfChunk[c], zhi + 1);
  }
  for (std::int64_t c = 0; c < chunkCount; ++c) {
    if (poresOfChunk[c].empty()) continue;
    const Volume window = chunks.window(plan.chunks[c][0] * 8, std::max(plan.chunks[c][1] * 8, topOfChunk[c]));
    visitGrid(window, [&](const auto& grid) {
      measure(grid, window, fs, options, voxelsOfPore, outsideRegion, kind, poresOfChunk[c], pores, pvs);
    });
    if (progress && progress->wasInterrupted(io::percentOf(c + 1, chunkCount))) throw io::Cancelled();
  }
  const auto& sp = header.scan().spacing;
  finishPores(pores, pvs, options.airLevel, sp[0] * sp[1] * sp[2]);
  if (progress) progress->end();
  return pores;
}

}  // namespace ctvdb::sparse
