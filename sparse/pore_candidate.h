// One pore candidate measured against its own surroundings (no OpenVDB, no scan: a dense box of
// voxels around it). The candidate is a region found at the global pore threshold (its seed); here
// it is re-judged by its local levels:
//   - the local background B(x): a quadratic in x, y, z fitted (least squares, refitted once without
//     the samples off by more than 3 robust sigmas) to the voxels 3-4 voxels (Chebyshev) from the
//     seed, the outside air included. It follows cupping and beam hardening across the box, and
//     near the part's surface the edge profile itself, so a noise dip in the blurred edge is no
//     deficit; the gas level G: the seed's interior (voxels 2+ from its edge, at least 8), else
//     the scan's air level;
//   - the local threshold T(x) = G + f (B(x) - G) (f = 0.5, ISO-50, by default): the candidate's
//     voxels are those below it within one voxel of the seed, connected to the seed's voxel
//     deepest below it. None: the candidate is no pore at its local levels;
//   - the partial-volume deficit D = sum (B - v) over those voxels and a 1-voxel shell (not the
//     outside air, not other objects), where the blurred pore's 0.5 surface lies, so the volume
//     is D / (B - G);
//   - significance z = D_P / (sigma sqrt(|P| V_c)): the deficit over the pore's own voxels P (those
//     below the local threshold) over its noise, V_c the noise's correlation volume
//     (sparse/noise_model.h), i.e. the mean depth below B over sigma, times the square root of the
//     number of independent samples. The shell adds more noise than signal to a small pore, and
//     its deficit was where a dark band beside an insert made a noise dip look significant. Near
//     the boundary (a boundary voxel within two voxels) the larger of that and the same over the
//     pore and its shell, D / (sigma sqrt(|W| V_c)): there the background follows the edge and
//     takes a share of a sub-surface pore's own deficit. sigma is the local noise:
//     the noise model's at the candidate, or the ring's robust spread about B where that is
//     larger (streaks and beam hardening next to a denser material), and V_c likewise the
//     scan's or the ring's (its residuals' correlation at lags 1 and 2), whichever is larger.
// The same measurement on mirrored values (bright clusters in material, material specks in the
// air near the surface) gives the empirical null (sparse/pore_null.h).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace ctvdb::sparse {

enum class VoxelRole : std::uint8_t {
  Own,       // the candidate's region
  Material,  // its surroundings: rings, shells, and where the candidate may grow
  Boundary,  // the background's other side (the outside air of a pore): in the fit, never in D
  Other,     // another object (another pore, a big void): never counted
};

struct CandidateWindow {
  std::array<std::int64_t, 3> origin{};  // index of the box's first voxel
  std::array<std::int64_t, 3> size{};    // x fastest
  std::vector<double> values;            // oriented so the candidate is dark
  std::vector<VoxelRole> role;
  std::int64_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return ((z - origin[2]) * size[1] + (y - origin[1])) * size[0] + (x - origin[0]);
  }
  // The inverse of index(), relative to origin: voxel i's (x, y, z) within the window.
  std::array<std::int64_t, 3> offsetOf(std::int64_t i) const { return {i % size[0], (i / size[0]) % size[1], i / (size[0] * size[1])}; }
};

struct CandidateLevels {
  double gasFallback = 0;       // the scan's air level, for seeds without an interior
  // Mirrored candidates (bright clusters): the gas level is the air level mirrored about the
  // local background, G = 2 B(seed) + gasMirror, so their threshold lies as far above the local
  // level as a pore's lies below it. NaN: G = gasFallback.
  double gasMirror = std::numeric_limits<double>::quiet_NaN();
  double materialFallback = 1;  // the background where no ring exists (NaN: then no candidate)
  double isoFraction = 0.5;     // f of the local threshold
  double sigma = 1;             // local noise
  double correlationVolume = 1;
  bool connectivity26 = false;
  // Fill CandidateMeasure::gasFraction when the candidate is at least this significant (for
  // the shape measures, sparse/pore_shape.h); +infinity: never.
  double gasFractionFrom = std::numeric_limits<double>::infinity();
};

struct CandidateMeasure {
  bool present = false;
  std::vector<std::array<std::int32_t, 3>> voxels;  // below the local threshold, in z, y, x order
  double materialLevel = 0;  // the background's mean over the pore's voxels
  double shellLevel = 0;     // the background's mean over the deficit's voxels
  double gasLevel = 0, threshold = 0;  // threshold: the mean local threshold over the pore
  bool hasInterior = false;  // gasLevel is the seed's own interior
  double deficit = 0;        // sum of (B - v) over the pore and one voxel around it
  double significance = 0, cnr = 0;
  double depth = 0;  // the deepest voxel below the background, in sigma
  double localSigma = 0;  // the noise it was judged against
  double correlationVolume = 1;  // and that noise's voxels per independent sample
  bool nearBoundary = false;  // a boundary voxel within two voxels (Chebyshev) of the pore
  std::array<std::int64_t, 3> exposedFaces{};  // the pore's voxel faces not facing itself, per axis
  // Per window voxel, the pore's gas fraction (B - v) / (B - G) clamped to [0, 1] over the pore
  // and one voxel around it (0 elsewhere, and at the boundary and other objects); empty unless
  // asked for.
  std::vector<float> gasFraction;
  double densityMean = 0, densityStd = 0;  // of the pore's voxels, oriented values
};

// seed: the candidate's voxels at the global threshold (inside the window, at least 4 voxels from
// its faces unless clipped by the scan's edge).
CandidateMeasure measureCandidate(const CandidateWindow& window, const std::vector<std::array<std::int32_t, 3>>& seed,
                                  const CandidateLevels& levels);

}  // namespace ctvdb::sparse
