// Pores as objects: the tagged air-like regions of the feature-size labelling (sparse/
// feature_size.h) that do not reach the edge of the scan are the candidates; each is re-judged
// by its local levels (sparse/pore_candidate.h: local material level, gas level, local ISO-50
// threshold, partial-volume deficit, significance) and measured. Pores are numbered 1.. in the
// order of their first voxel.
//
// Methods, so figures can be compared with other tools:
//   voxels        the pore's voxels: below its local threshold, within one voxel of its region
//   volume        partial-volume estimate: sum over the pore and a 1-voxel shell around it of
//                 (M - v) / (M - A), with M the local material level (the quadratic background
//                 fitted to the ring 3-4 voxels out) and A the gas level (the pore's interior 2+
//                 voxels from its edge; for pores too small to have one, the median interior of
//                 the scan's other pores, else the air peak); unbiased under blur and noise
//   equivalent diameter  (6 V / pi)^(1/3) of that volume
//   centroid      mean of the pore voxels' indices (voxel centres at integers), and in world units
//   significance  the partial-volume deficit over its noise, in sigma (sparse/pore_candidate.h)
//   distance to the outer surface  from the centroid to the nearest voxel of the outside air
//                 (air-like regions reaching the scan's edge), less the equivalent radius, >= 0
//   open to surface  the outside air within two voxels of the pore (a wall of one voxel or none)
// Shape measures (surface area, sphericity, Feret diameters, principal axes) are described in
// README's column table.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "io/progress.h"
#include "sparse/feature_size.h"
#include "sparse/material_levels.h"
#include "sparse/noise_model.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct Pore {
  int id = 0;
  std::uint32_t region = 0;
  std::int64_t voxels = 0;
  double volumeVoxels = 0.0;  // partial-volume estimate, in voxels
  double volume = 0.0;        // world units^3
  double equivalentDiameter = 0.0;  // world units
  std::array<double, 3> centroidIndex{};
  std::array<double, 3> centroidWorld{};
  std::array<std::int64_t, 3> bboxMin{}, bboxMax{};  // index space, inclusive
  double surfaceArea = 0.0;  // world units^2
  double sphericity = 0.0;
  double compactness = 0.0;
  double feretMax = 0.0, feretMin = 0.0;
  double majorLength = 0.0, middleLength = 0.0, minorLength = 0.0;
  std::array<double, 3> majorAxis{};
  double elongation = 0.0, flatness = 0.0;
  std::array<double, 3> projectedSize{};
  double meanDensity = 0.0;  // as read
  double densityStd = 0.0;
  double localMaterialLevel = 0.0, gasLevel = 0.0, localThreshold = 0.0;  // as read
  double significance = 0.0;  // in sigma
  double probability = 1.0;   // exp(-expected noise clusters as significant), sparse/false_alarms.h
  double cnr = 0.0;           // (local material level - mean density) / local sigma
  double localSigma = 0.0;
  bool openToSurface = false;
  double distanceToSurface = 0.0;  // world units
  std::vector<std::array<std::int32_t, 3>> voxelList;  // the pore's voxels, index space
};

struct PoreOptions {
  double airLevel = 0.0;       // A for pores too small to have an interior
  double materialLevel = 1.0;  // M where a pore has no material ring (should not happen)
  double isoFraction = 0.5;    // the local threshold of the pores' voxels and measures: A + f (M - A)
  // The local threshold a candidate is judged at: its significance against the empirical null,
  // which is measured at the same fraction (sparse/pore_null.h). A threshold the user moves
  // (--threshold, setPoreThreshold) moves isoFraction only, so what counts as a pore stays the
  // detection's and only its surface, voxels and volume follow the threshold.
  double detectionIsoFraction = 0.5;
  double noiseSigma = 0.0;     // sigma where the noise model measured nothing (0: noise-free)
  NoiseModel noise;            // measured local sigma and correlation volume
  double minSignificance = -std::numeric_limits<double>::infinity();  // candidates below are dropped
  double shapeFrom = -std::numeric_limits<double>::infinity();  // shape measures for candidates this significant
};

std::vector<Pore> findPores(const Volume& volume, const FeatureSize& features, const PoreOptions& options,
                            io::Interrupter* progress = nullptr);
// The same, bit for bit, reading one chunk window at a time (sparse/candidate_set.h).
// lower: a labelling at a lower threshold; its enclosed air regions inside the outside air of
// `features` are pores that blur joins to the outside air through a wall thinner than the edge
// (open_to_surface), measured like the others.
std::vector<Pore> findPores(ScanChunks& chunks, const ChunkPlan& plan, const FeatureSize& features,
                            const PoreOptions& options, io::Interrupter* progress = nullptr,
                            const FeatureSize* lower = nullptr);

}  // namespace ctvdb::sparse
