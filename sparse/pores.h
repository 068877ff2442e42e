// Pores as objects: the tagged air-like regions of the feature-size labelling (sparse/
// feature_size.h) that do not reach the edge of the scan, numbered 1.. in the order of their
// first voxel, and measured.
//
// Methods, so figures can be compared with other tools:
//   voxels        the pore's voxels (below the ISO-50 threshold between air and material)
//   volume        partial-volume estimate: sum over the pore and a 2-voxel shell around it of
//                 (M - v) / (M - A), with A the gas level (the pore's interior 2+ voxels from its edge;
//                 for pores too small to have one, the median interior of the scan's other
//                 pores, else the air peak) and M the local
//                 material level (mean of the ring 3-4 voxels out); unbiased under blur and noise
//   equivalent diameter  (6 V / pi)^(1/3) of that volume
//   centroid      mean of the pore voxels' indices (voxel centres at integers), and in world units
//   surface area  exposed voxel faces x face area / 1.5 (the mean projection factor of a voxel
//                 surface onto an isotropically oriented one)
//   sphericity    pi^(1/3) (6 V)^(2/3) / area
//   distance to the outer surface  from the centroid to the nearest voxel of the outside air
//                 (air-like regions reaching the scan's edge), less the equivalent radius, >= 0
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "io/progress.h"
#include "sparse/feature_size.h"
#include "sparse/material_levels.h"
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
  double meanDensity = 0.0;  // as read
  double distanceToSurface = 0.0;  // world units
};

struct PoreOptions {
  double airLevel = 0.0;       // A for pores too small to have an interior
  double materialLevel = 1.0;  // M where a pore has no material ring (should not happen)
};

std::vector<Pore> findPores(const Volume& volume, const FeatureSize& features, const PoreOptions& options,
                            io::Interrupter* progress = nullptr);
// The same, bit for bit, reading one chunk window at a time: each pore is measured from the
// window of the chunk that holds the lowest slice its measurement needs, stretched up to the
// highest, so it sees exactly the voxels a whole pass reads.
std::vector<Pore> findPores(ScanChunks& chunks, const ChunkPlan& plan, const FeatureSize& features,
                            const PoreOptions& options, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
