// The empirical null of pore detection: the same detection run on mirrored contrast, where any
// cluster found is noise. Two mirrors, one for each way noise makes a false pore (a candidate
// with the outside air within two voxels is a surface one, the others bulk ones):
//   - in the material's bulk, a noise dip below the pore threshold T mirrors a noise bump above
//     2M - T (M the main material level, the noise model's mean of homogeneous blocks): the
//     bright clusters of a labelling at 2M - T that are not at the surface, measured on the values
//     2M - v, their threshold as far above the local background as a pore's lies below it;
//   - at the part's surface, where blur leaves values near T, a noise dip in the material side
//     that does not join the outside air mirrors a speck of material-class voxels in the outside
//     air that does not join the part: the small material regions of the pore labelling with the
//     part within two voxels, measured on the values 2T - v against the outside air around them.
// Both are measured exactly as pore candidates are (sparse/candidate_set.h), so their
// significances are the distribution noise alone produces (sparse/false_alarms.h). A mirrored
// cluster that is real structure (a denser inclusion, a loose particle in the air, an edge of
// the part) would make every pore look like noise: one whose deepest voxel lies further below its
// background than Gaussian noise reaches in the whole scan (Q^-1(0.001 / N) + 1 sigmas, N the
// voxel count: 6.4 at 64^3, 7.6 at 2048^2 x 1000), or whose significance lies further above the
// least a candidate can have (delta sqrt(k / V_c): k the smallest candidate's voxels, each at
// least delta = (M - T) / sigma deep) than noise reaches in the scan's N / V_c independent
// samples (the same formula), is structure, not noise, and left out. Without that floor a very
// noisy scan's noise clusters (candidates of 20+ voxels, 8-12 sigma) would be cut from the
// null's tail and let through as pores (README, Validation, beyond the presets).
#pragma once
#include <vector>

#include "io/progress.h"
#include "sparse/feature_size.h"
#include "sparse/leaf_stats.h"
#include "sparse/pore_defaults.h"
#include "sparse/scan_chunks.h"

namespace ctvdb::sparse {

struct NullSample {
  std::vector<double> brightSignificance;  // present bright clusters
  std::vector<double> speckSignificance;   // present surface specks
  std::int64_t brightCandidates = 0, speckCandidates = 0;  // before the local re-judging
  std::int64_t structures = 0;  // mirrored clusters too deep for noise, left out
  double maxNoiseDepth = 0;     // that depth, in sigma
  double maxNoiseSignificance = 0;  // and that significance
  std::vector<double> all() const;
};

// `features` is the pore labelling of `settings`; `options` the pore options with the noise model.
NullSample measureNull(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats, const PoreSettings& settings,
                       const FeatureSize& features, const PoreOptions& options, io::Interrupter* progress = nullptr);

}  // namespace ctvdb::sparse
