// Mirrored LH values (thesis §3.4.1, after Šereda et al. 2006). For every voxel, the gradient by
// central differences (sparse/block_gradient.h). Below the homogeneity threshold the voxel takes
// its own density twice: (v, v). Otherwise two traces start at the voxel, along +gradient and
// -gradient, in steps of `stepSize` voxels, with trilinear density and gradient at every sample
// (sparse/trilinear_sampler.h) and each step along the gradient found at the new sample. A trace
// stops at a homogeneous sample (|g| < threshold: that sample's density), or after `maxSteps`
// steps, or when the next step would leave the scan; at the limit or the edge the sample with the
// lowest gradient magnitude on the path (the start included) gives the value. The + trace gives
// F_H, the - trace F_L. Mirrored: the first value is the voxel's own side, (F_L, F_H) if
// v < (F_L + F_H) / 2, else (F_H, F_L).
//
// The step is taken in index space: the world-space gradient direction, mapped to index space and
// normalised there, times stepSize voxels. A zero gradient is always homogeneous (never NaN).
//
// The LH histogram (256 x 256, index secondBin * 256 + firstBin) bins both values with the
// density-bin definition of sparse/histogram.h and the scan's own vmin/vmax; it is built from
// the values as stored (so it matches first()/second() exactly).
//
// The output is the same for any thread count: every voxel is computed on its own and the
// histogram and the counters are integer sums.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/progress.h"
#include "sparse/histogram.h"
#include "sparse/scan_chunks.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

struct LhOptions {
  double homogeneityThreshold = -1;  // gradient magnitude in world units; < 0: derive from the scan
  double stepSize = 0.5;             // voxels
  int maxSteps = 16;
  // Trace four at a time in AVX2 vectors where the CPU has AVX2 (sparse/lh_lanes_avx2.h); the
  // same bits as one at a time (false), which bench lh times beside it.
  bool vectorLanes = true;
};

// Whether LhOptions::vectorLanes takes effect here: a build for x86-64 on a CPU with AVX2.
bool lhVectorLanesAvailable();

// The threshold rule, from the density x gradient-magnitude histogram only:
//   m = the median gradient magnitude of all voxels (linearly interpolated inside its bin)
//   t = max(3 m, gradientMax / 64)
// Most voxels of a CT scan are homogeneous material or air, so m measures the noise; the gradient
// magnitude of pure Gaussian noise stays below about 2.2 times its median in 99% of the voxels, so
// 3 m leaves noise homogeneous. The floor (1/64 of the largest gradient) serves noise-free scans,
// where m is 0: a Gaussian-blurred edge falls below it about 2.9 sigma from the boundary, where the
// density is within 0.2% of the material's. 0 for a constant scan.
double deriveHomogeneityThreshold(const Volume& volume, const Histograms& histograms);

class LhVolume {
 public:
  struct Impl;  // sparse/lh_grid.h
  LhVolume();
  explicit LhVolume(std::shared_ptr<Impl> impl);
  ~LhVolume();
  LhVolume(const LhVolume&);
  LhVolume& operator=(const LhVolume&);

  // The two values of voxel (i,j,k), as read (offset removed). For tests and tools, not hot loops.
  double first(std::int64_t i, std::int64_t j, std::int64_t k) const;
  double second(std::int64_t i, std::int64_t j, std::int64_t k) const;

  // 256 x 256 counts, index secondBin * 256 + firstBin.
  const std::vector<std::uint64_t>& histogram() const;
  double threshold() const;  // the homogeneity threshold used (world units)
  double stepSize() const;
  int maxSteps() const;
  std::int64_t tracedVoxels() const;   // voxels at or above the threshold
  std::int64_t limitedTraces() const;  // traces (two a traced voxel) that ended at the step limit or the edge

  Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// Derives the threshold when options.homogeneityThreshold < 0, from `histograms` if given or else
// from leaf statistics and histograms computed here. Throws io::Cancelled.
LhVolume computeLh(const Volume& volume, const LhOptions& options, io::Interrupter* progress = nullptr,
                   const Histograms* histograms = nullptr);

// Block layers of halo a chunk needs: the trace length (maxSteps x stepSize voxels) plus the
// trilinear sample's and its gradient's 2 voxels, rounded up to whole layers.
std::int64_t lhHaloLayers(const LhOptions& options);

// LH over chunks, each window read with lhHaloLayers of halo: the histogram and the counters
// equal one whole pass, bit for bit. onChunk sees each chunk's LH values (its grids hold the
// chunk's own slices [z0, z1), nothing else) while the chunk is in memory; with more than one
// chunk the returned LhVolume keeps the totals and empty grids.
using LhChunkFn = std::function<void(const LhVolume& chunk, std::int64_t z0, std::int64_t z1)>;
LhVolume computeLh(ScanChunks& chunks, const ChunkPlan& plan, const LhOptions& options, const Histograms& histograms,
                   io::Interrupter* progress = nullptr, const LhChunkFn& onChunk = {});

// The difference of two LH volumes of the same scan, in values as read: the largest absolute
// difference of either value over all voxels, and the mean absolute difference of both values over
// the voxels whose pair in `reference` is not (v, v) (the boundary voxels that moved).
struct LhError {
  double meanAbs = 0.0;
  double maxAbs = 0.0;
  std::int64_t voxels = 0;  // the voxels the mean is over
};
LhError lhError(const LhVolume& test, const LhVolume& reference, const Volume& volume);

// Writes FloatGrids "lh_first" and "lh_second" (values as read) with the scan's transform and the
// LH parameters as metadata, atomically. Throws io::OutputError.
void writeLhVdb(const LhVolume& lh, const Volume& volume, const std::string& path, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
