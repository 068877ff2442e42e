#include "sparse/pore_candidate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "sparse/box_chebyshev.h"
#include "sparse/local_background.h"
#include "sparse/running_mean.h"

namespace ctvdb::sparse {
namespace {

constexpr std::uint8_t kFar = 0xFF;
constexpr int kShell = 2;           // voxels around the pore that make it touch the boundary
// The deficit (the volume and the significance) sums the pore and one voxel around it, which
// holds the 0.5 surface of the blurred pore: on simulated CT reconstructions a second voxel
// added more noise than volume (median volume error 5.9 % against 13.4 % at the noisiest level,
// 4.1 % against 5.7 % at the quietest; `ctvdb bench pores-accuracy --seeds 3`).
constexpr int kDeficitShell = 1;
constexpr int kEdgeBand = 2;                // voxels next to the boundary left out of the ring's noise
constexpr std::size_t kMinNoiseSamples = 60;  // ring voxels for a local noise estimate
constexpr int kRingMin = 3, kRingMax = 4;  // the background's ring around the seed
constexpr int kMinInterior = 8;     // voxels of interior for a pore's own gas level

using Voxel = std::array<std::int32_t, 3>;

// Calls f(i, x, y, z) for every voxel of the window: i its index, (x, y, z) its scan position.
template <typename F>
void forEachWindowVoxel(const CandidateWindow& w, F&& f) {
  std::int64_t i = 0;
  for (std::int64_t z = w.origin[2]; z < w.origin[2] + w.size[2]; ++z)
    for (std::int64_t y = w.origin[1]; y < w.origin[1] + w.size[1]; ++y)
      for (std::int64_t x = w.origin[0]; x < w.origin[0] + w.size[0]; ++x) f(i++, x, y, z);
}

// Chebyshev distances (26-neighbour steps) within the window from `from`, up to maxDistance;
// kFar beyond (sparse/box_chebyshev.h).
std::vector<std::uint8_t> chebyshevDistance(const CandidateWindow& w, const std::vector<Voxel>& from, int maxDistance) {
  static_assert(kFar == kBoxFar, "one far value");
  std::vector<std::int64_t> at(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) at[k] = w.index(from[k][0], from[k][1], from[k][2]);
  return boxChebyshevDistance(w.size, at, maxDistance);
}

// The seed's gas level: the mean of its voxels 2 or more voxels from its edge (NaN if fewer than
// kMinInterior).
double interiorLevel(const CandidateWindow& w, const std::vector<Voxel>& seed, const std::vector<std::uint8_t>& distSeed) {
  RunningMean core;
  for (const auto& v : seed) {
    bool interior = true;
    for (int dz = -2; dz <= 2 && interior; ++dz)
      for (int dy = -2; dy <= 2 && interior; ++dy)
        for (int dx = -2; dx <= 2 && interior; ++dx) {
          const std::int64_t q[3] = {v[0] + dx, v[1] + dy, v[2] + dz};
          bool inside = true;
          for (int a = 0; a < 3; ++a) inside = inside && q[a] >= w.origin[a] && q[a] < w.origin[a] + w.size[a];
          interior = inside && distSeed[w.index(q[0], q[1], q[2])] == 0;
        }
    if (interior) core.add(w.values[w.index(v[0], v[1], v[2])]);
  }
  return core.count() >= kMinInterior ? core.mean() : std::nan("");
}

// The background fitted to the voxels at Chebyshev distance kRingMin..kRingMax from the seed
// (material and boundary voxels; other objects left out), evaluated where it is read, and the
// ring's own noise: the robust spread of its residuals and their correlation volume (lags 1 and
// 2 along each axis between ring voxels).
struct RingFit {
  std::vector<double> background;
  double sigma = 0;
  double correlationVolume = 1;
};

// The correlation volume of the ring's residuals (NaN where a voxel is not counted), from the
// products of residual pairs at lags 1 and 2 along each axis; `at` lists the counted voxels.
double ringCorrelationVolume(const CandidateWindow& w, const std::vector<double>& residual,
                             const std::vector<std::int64_t>& at, double sigma) {
  if (!(sigma > 0)) return 1.0;
  const std::int64_t stride[3] = {1, w.size[0], w.size[0] * w.size[1]};
  std::vector<std::array<std::int64_t, 3>> coords(at.size());  // window coordinates of `at`
  for (std::size_t k = 0; k < at.size(); ++k)
    coords[k] = w.offsetOf(at[k]);
  double volume = 1.0;
  for (int a = 0; a < 3; ++a) {
    double sum = 0;
    for (int lag = 1; lag <= 2; ++lag) {
      double products = 0;
      std::int64_t pairs = 0;
      for (std::size_t k = 0; k < at.size(); ++k) {
        const std::int64_t i = at[k];
        if (coords[k][a] + lag >= w.size[a] || std::isnan(residual[i + lag * stride[a]])) continue;
        products += residual[i] * residual[i + lag * stride[a]];
        ++pairs;
      }
      if (pairs >= 30) sum += products / pairs / (sigma * sigma);
    }
    volume *= std::max(1.0, 1.0 + 2.0 * sum);
  }
  return volume;
}

RingFit fitBackground(const CandidateWindow& w, const std::vector<Voxel>& seed, const std::vector<std::uint8_t>& distSeed,
                      double fallback) {
  RingFit out;
  std::vector<BackgroundSample> ring;
  auto inRing = [&](std::int64_t i) {
    return distSeed[i] >= kRingMin && distSeed[i] <= kRingMax &&
           (w.role[i] == VoxelRole::Material || w.role[i] == VoxelRole::Boundary);
  };
  std::vector<std::int64_t> ringAt;
  forEachWindowVoxel(w, [&](std::int64_t i, std::int64_t x, std::int64_t y, std::int64_t z) {
    if (!inRing(i)) return;
    ring.push_back({double(x), double(y), double(z), w.values[i]});
    ringAt.push_back(i);
  });
  std::array<double, 3> centre{0, 0, 0};
  for (const auto& v : seed)
    for (int a = 0; a < 3; ++a) centre[a] += v[a];
  for (double& c : centre) c /= static_cast<double>(seed.size());
  out.background.assign(w.values.size(), fallback);
  if (ring.empty()) return out;
  std::vector<double> ringResiduals;
  const LocalBackground background = LocalBackground::fit(ring, centre, fallback, &ringResiduals);
  // The growth (1 voxel from the seed) and the shell (2 more).
  forEachWindowVoxel(w, [&](std::int64_t i, std::int64_t x, std::int64_t y, std::int64_t z) {
    if (distSeed[i] <= 3) out.background[i] = background(double(x), double(y), double(z));
  });
  // The ring's noise away from the boundary: next to the outside air the quadratic cannot follow
  // the part's edge, and its misfit is no noise.
  std::vector<Voxel> boundary;
  forEachWindowVoxel(w, [&](std::int64_t i, std::int64_t x, std::int64_t y, std::int64_t z) {
    if (w.role[i] == VoxelRole::Boundary) boundary.push_back({std::int32_t(x), std::int32_t(y), std::int32_t(z)});
  });
  const std::vector<std::uint8_t> distBoundary =
      boundary.empty() ? std::vector<std::uint8_t>(w.values.size(), kFar) : chebyshevDistance(w, boundary, kEdgeBand);
  std::vector<double> residual(w.values.size(), std::nan(""));
  std::vector<double> absolute;
  std::vector<std::int64_t> noiseAt;
  for (std::size_t k = 0; k < ringAt.size(); ++k) {
    const std::int64_t i = ringAt[k];
    if (w.role[i] != VoxelRole::Material || distBoundary[i] <= kEdgeBand) continue;
    residual[i] = ringResiduals[k];
    absolute.push_back(std::abs(ringResiduals[k]));
    noiseAt.push_back(i);
  }
  if (absolute.size() < kMinNoiseSamples) return out;  // too little ring away from the edge: the scan's noise
  const auto mid = absolute.begin() + static_cast<std::ptrdiff_t>(absolute.size() / 2);
  std::nth_element(absolute.begin(), mid, absolute.end());
  out.sigma = 1.4826 * *mid;
  out.correlationVolume = ringCorrelationVolume(w, residual, noiseAt, out.sigma);
  return out;
}

// Each voxel's threshold, isoFraction of the way from the gas level to its local background:
// computed where it is read (the same expression each time), not stored (8 bytes a voxel).
struct LocalThreshold {
  const std::vector<double>& background;
  double gasLevel, isoFraction;
  double operator[](std::size_t i) const { return gasLevel + isoFraction * (background[i] - gasLevel); }
};

// The voxels below their local threshold within one voxel of the seed (neither boundary nor
// another object), connected to the seed's voxel deepest below it; in z, y, x order.
std::vector<Voxel> growBelow(const CandidateWindow& w, const std::vector<Voxel>& seed,
                             const std::vector<std::uint8_t>& distSeed, const LocalThreshold& threshold,
                             bool connectivity26) {
  std::int64_t start = -1;
  for (const auto& v : seed) {
    const std::int64_t i = w.index(v[0], v[1], v[2]);
    if (start < 0 || w.values[i] - threshold[i] < w.values[start] - threshold[start]) start = i;
  }
  std::vector<Voxel> out;
  if (start < 0 || !(w.values[start] < threshold[start])) return out;
  const std::int64_t sx = w.size[0], sy = w.size[1], sz = w.size[2];
  std::vector<std::uint8_t> taken(w.values.size(), 0);
  std::deque<std::int64_t> queue{start};
  taken[start] = 1;
  std::size_t takenCount = 1;
  while (!queue.empty()) {
    const std::int64_t i = queue.front();
    queue.pop_front();
    const auto [x, y, z] = w.offsetOf(i);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const int steps = std::abs(int(dx)) + std::abs(int(dy)) + std::abs(int(dz));
          if (steps == 0 || (!connectivity26 && steps > 1)) continue;
          const std::int64_t qx = x + dx, qy = y + dy, qz = z + dz;
          if (qx < 0 || qy < 0 || qz < 0 || qx >= sx || qy >= sy || qz >= sz) continue;
          const std::int64_t q = (qz * sy + qy) * sx + qx;
          const bool grows = w.role[q] == VoxelRole::Own || w.role[q] == VoxelRole::Material;
          if (taken[q] || distSeed[q] > 1 || !grows || !(w.values[q] < threshold[q])) continue;
          taken[q] = 1;
          ++takenCount;
          queue.push_back(q);
        }
  }
  out.reserve(takenCount);
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(taken.size()); ++i)
    if (taken[i]) {
      const auto c = w.offsetOf(i);
      out.push_back({static_cast<std::int32_t>(w.origin[0] + c[0]), static_cast<std::int32_t>(w.origin[1] + c[1]),
                     static_cast<std::int32_t>(w.origin[2] + c[2])});
    }
  return out;
}

// The faces of the pore's voxels (distance 0) that face a voxel that is not the pore's, per axis;
// faces on the window's edge count too.
std::array<std::int64_t, 3> exposedFaces(const CandidateWindow& w, const std::vector<std::uint8_t>& dist) {
  std::array<std::int64_t, 3> faces{0, 0, 0};
  const std::int64_t stride[3] = {1, w.size[0], w.size[0] * w.size[1]};
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(dist.size()); ++i) {
    if (dist[i] != 0) continue;
    const auto c = w.offsetOf(i);
    for (int a = 0; a < 3; ++a) {
      faces[a] += (c[a] == 0 || dist[i - stride[a]] != 0) ? 1 : 0;
      faces[a] += (c[a] == w.size[a] - 1 || dist[i + stride[a]] != 0) ? 1 : 0;
    }
  }
  return faces;
}

// The gas level: the seed's interior where it has one, else the mirror of the fallback about
// the background at the seed (gasMirror), else the fallback.
double gasLevelOf(const CandidateWindow& w, const std::vector<Voxel>& seed, double interior,
                  const std::vector<double>& background, const CandidateLevels& levels) {
  if (!std::isnan(interior)) return interior;
  if (!std::isfinite(levels.gasMirror)) return levels.gasFallback;
  RunningMean atSeed;
  for (const auto& v : seed) atSeed.add(background[w.index(v[0], v[1], v[2])]);
  return 2.0 * atSeed.mean() + levels.gasMirror;
}

// The pore's mean density, background and local threshold over its voxels, and its deepest
// voxel below the background; returns that depth (B - v).
double measureLevels(const CandidateWindow& w, const std::vector<double>& background, const LocalThreshold& threshold,
                     CandidateMeasure& m) {
  RunningMean density, level, local;
  double deepest = 0;
  for (const auto& v : m.voxels) {
    const std::int64_t i = w.index(v[0], v[1], v[2]);
    deepest = std::max(deepest, background[i] - w.values[i]);
    density.add(w.values[i]);
    level.add(background[i]);
    local.add(threshold[i]);
  }
  m.densityMean = density.mean();
  m.materialLevel = level.mean();
  m.threshold = local.mean();
  return deepest;
}

// The sample standard deviation of the pore's densities about m.densityMean.
double densityStdOf(const CandidateWindow& w, const CandidateMeasure& m) {
  if (m.voxels.size() < 2) return 0.0;
  double squares = 0;
  for (const auto& v : m.voxels) {
    const double d = w.values[w.index(v[0], v[1], v[2])] - m.densityMean;
    squares += d * d;
  }
  return std::sqrt(squares / static_cast<double>(m.voxels.size() - 1));
}

// The deficit (B - v) over the pore (core) and over the pore and its shell (deficit), its own
// and material voxels only.
struct PoreDeficit {
  RunningMean deficit, core;
};

// Over the window: the deficit sums, the shell's background level, and whether a boundary voxel
// lies within kShell of the pore (distPore: the Chebyshev distance to it).
PoreDeficit measureDeficit(const CandidateWindow& w, const std::vector<double>& background,
                           const std::vector<std::uint8_t>& distPore, CandidateMeasure& m) {
  PoreDeficit d;
  RunningMean shell;
  for (std::size_t i = 0; i < w.values.size(); ++i) {
    if (distPore[i] <= kShell && w.role[i] == VoxelRole::Boundary) m.nearBoundary = true;
    const bool counted = w.role[i] == VoxelRole::Own || w.role[i] == VoxelRole::Material;
    if (distPore[i] > kDeficitShell || !counted) continue;
    d.deficit.add(background[i] - w.values[i]);
    if (distPore[i] == 0) d.core.add(background[i] - w.values[i]);
    shell.add(background[i]);
  }
  m.deficit = d.deficit.sum();
  m.shellLevel = shell.mean();
  return d;
}

// Per window voxel, the gas fraction (B - v) / (B - G) clamped to [0, 1] over the pore and one
// voxel around it (its own and material voxels where B > G), 0 elsewhere.
std::vector<float> gasFractions(const CandidateWindow& w, const std::vector<double>& background,
                                const std::vector<std::uint8_t>& distPore, double gasLevel) {
  std::vector<float> f(w.values.size(), 0.0f);
  for (std::size_t i = 0; i < w.values.size(); ++i) {
    const bool counted = w.role[i] == VoxelRole::Own || w.role[i] == VoxelRole::Material;
    // One voxel of shell holds the 0.5 surface; further out the fraction is mostly noise,
    // which the clamp would turn into gas and the second moments into length.
    if (distPore[i] > 1 || !counted || !(background[i] > gasLevel)) continue;
    f[i] = static_cast<float>(std::clamp((background[i] - w.values[i]) / (background[i] - gasLevel), 0.0, 1.0));
  }
  return f;
}

}  // namespace

CandidateMeasure measureCandidate(const CandidateWindow& w, const std::vector<Voxel>& seed, const CandidateLevels& levels) {
  CandidateMeasure m;
  if (seed.empty()) return m;
  const std::vector<std::uint8_t> distSeed = chebyshevDistance(w, seed, kRingMax);
  const double interior = interiorLevel(w, seed, distSeed);
  m.hasInterior = !std::isnan(interior);
  const RingFit fit = fitBackground(w, seed, distSeed, levels.materialFallback);
  const std::vector<double>& background = fit.background;
  m.gasLevel = gasLevelOf(w, seed, interior, background, levels);
  const LocalThreshold threshold{background, m.gasLevel, levels.isoFraction};
  m.voxels = growBelow(w, seed, distSeed, threshold, levels.connectivity26);
  if (m.voxels.empty()) return m;

  const double deepest = measureLevels(w, background, threshold, m);
  if (!(m.materialLevel > m.gasLevel)) return m;
  m.present = true;
  m.densityStd = densityStdOf(w, m);

  const std::vector<std::uint8_t> distPore = chebyshevDistance(w, m.voxels, kShell);
  m.exposedFaces = exposedFaces(w, distPore);
  const PoreDeficit d = measureDeficit(w, background, distPore, m);
  // The local noise: the scan's (its tile's) or, where the ring around the candidate is noisier
  // (streaks next to a denser material), the ring's spread about the fitted background.
  m.localSigma = std::max(levels.sigma, fit.sigma);
  m.correlationVolume = std::max({1.0, levels.correlationVolume, fit.correlationVolume});
  const double sigma = std::max(m.localSigma, std::numeric_limits<double>::min());
  auto zOf = [&](const RunningMean& summed) {
    return summed.sum() / (sigma * std::sqrt(static_cast<double>(summed.count()) * m.correlationVolume));
  };
  m.significance = m.nearBoundary ? std::max(zOf(d.core), zOf(d.deficit)) : zOf(d.core);
  m.cnr = (m.materialLevel - m.densityMean) / sigma;
  m.depth = deepest / sigma;
  if (m.significance >= levels.gasFractionFrom) m.gasFraction = gasFractions(w, background, distPore, m.gasLevel);
  return m;
}

}  // namespace ctvdb::sparse
