#include "sparse/pores.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sparse/candidate_set.h"
#include "sparse/outside_distance.h"

namespace ctvdb::sparse {
namespace {

// The air-like regions of `labels` that do not reach the scan's edge and are tagged.
CandidateSet poreCandidates(const FeatureSize& labels, CandidateKind kind, const FeatureSize* pores) {
  CandidateSet set;
  set.kind = kind;
  set.labels = &labels;
  set.pores = pores;
  const auto& regions = labels.regions();
  for (std::size_t r = 0; r < regions.size(); ++r)
    if (regions[r].materialClass == 0 && !regions[r].touchesBorder && labels.tag(static_cast<std::uint32_t>(r)) > 0.0f)
      set.regions.push_back(static_cast<std::uint32_t>(r));
  return set;
}

// A measured candidate as a pore, before the scan-wide gas level is known. Its voxel list moves
// into the pore (a copy would hold every pore's voxels twice).
Pore poreOf(MeasuredCandidate& m, const VolumeInfo& info) {
  CandidateMeasure& c = m.measure;
  const auto& scan = info.scan;
  Pore p;
  p.region = m.region;
  p.voxelList = std::move(c.voxels);
  p.voxels = static_cast<std::int64_t>(p.voxelList.size());
  std::int64_t sum[3] = {0, 0, 0};  // integer index sums: exact for any pore in any scan
  p.bboxMin = {scan.dims[0], scan.dims[1], scan.dims[2]};
  p.bboxMax = {-1, -1, -1};
  for (const auto& v : p.voxelList)
    for (int a = 0; a < 3; ++a) {
      sum[a] += v[a];
      p.bboxMin[a] = std::min<std::int64_t>(p.bboxMin[a], v[a]);
      p.bboxMax[a] = std::max<std::int64_t>(p.bboxMax[a], v[a]);
    }
  for (int a = 0; a < 3; ++a) {
    p.centroidIndex[a] = static_cast<double>(sum[a]) / static_cast<double>(p.voxels);
    p.centroidWorld[a] = scan.origin[a] + p.centroidIndex[a] * scan.spacing[a];
  }
  p.meanDensity = c.densityMean;
  p.densityStd = c.densityStd;
  p.localMaterialLevel = c.materialLevel;
  p.gasLevel = c.gasLevel;
  p.localThreshold = c.threshold;
  p.significance = c.significance;
  p.cnr = c.cnr;
  p.openToSurface = m.openToSurface;
  p.surfaceArea = m.exposedFaces / 1.5;
  if (m.hasShape) {
    const PoreShape& s = m.shape;
    p.surfaceArea = s.surfaceArea;
    p.feretMax = s.feretMax;
    p.feretMin = s.feretMin;
    p.majorLength = s.majorLength;
    p.middleLength = s.middleLength;
    p.minorLength = s.minorLength;
    p.majorAxis = s.majorAxis;
    p.elongation = s.elongation;
    p.flatness = s.flatness;
    p.projectedSize = s.projectedSize;
  }
  return p;
}

// Volume, diameter, sphericity and surface distance, once the scan's gas level is known: the
// median interior level of the pores that have one (small pores have none), else the air peak.
void finishPores(std::vector<Pore>& pores, const std::vector<const MeasuredCandidate*>& measured, double airLevel,
                 const std::array<double, 3>& spacing) {
  const double voxelVolume = spacing[0] * spacing[1] * spacing[2];
  const double voxelSize = std::max({spacing[0], spacing[1], spacing[2]});
  std::vector<double> gases;
  for (const auto* m : measured)
    if (m->measure.hasInterior) gases.push_back(m->measure.gasLevel);
  double gas = airLevel;
  if (!gases.empty()) {
    std::sort(gases.begin(), gases.end());
    gas = gases[gases.size() / 2];
  }
  for (std::size_t i = 0; i < pores.size(); ++i) {
    Pore& pore = pores[i];
    const CandidateMeasure& c = measured[i]->measure;
    const double A = c.hasInterior ? c.gasLevel : gas;
    const double M = c.shellLevel;
    pore.gasLevel = A;
    pore.volumeVoxels = M > A ? std::max(c.deficit / (M - A), 0.0) : static_cast<double>(pore.voxels);
    pore.volume = pore.volumeVoxels * voxelVolume;
    pore.equivalentDiameter = std::cbrt(6.0 * pore.volume / M_PI);
    // Clamped to 1, which a surface coarse for the pore (1-2 voxels) or blur (the ISO-50 surface
    // of a blurred convex pore lies inside it) would exceed (sparse/pore_shape.h).
    pore.sphericity = pore.surfaceArea > 0
                          ? std::min(1.0, std::cbrt(M_PI) * std::pow(6.0 * pore.volume, 2.0 / 3.0) / pore.surfaceArea)
                          : 0.0;
    pore.compactness =
        pore.surfaceArea > 0 ? std::min(1.0, 36.0 * M_PI * pore.volume * pore.volume / std::pow(pore.surfaceArea, 3.0))
                             : 0.0;
    const double d = pore.distanceToSurface;
    pore.distanceToSurface = std::isfinite(d) ? std::max(0.0, d - 0.5 * pore.equivalentDiameter) : -1.0;
    // Within one voxel of the surface: the gap from the pore's equivalent sphere to the outside
    // air's voxel centres, less the half voxel from those centres to the surface, is at most one.
    if (pore.distanceToSurface >= 0 && pore.distanceToSurface <= 1.5 * voxelSize) pore.openToSurface = true;
  }
}

// The candidates of `set` judged at the detection fraction. Where the measurement fraction differs
// (a threshold the user moved), those significant enough are measured again at it: their voxels,
// volume and shape from there, their significance and the noise it was judged against from the
// judgement (the one the null was measured at). Candidates absent at the measurement fraction
// are dropped.
std::vector<MeasuredCandidate> judgeAndMeasure(ScanChunks& chunks, const ChunkPlan& plan, const CandidateSet& set,
                                               CandidateLevels levels, const PoreOptions& options,
                                               io::Interrupter* progress) {
  levels.isoFraction = options.detectionIsoFraction;
  std::vector<MeasuredCandidate> judged = measureCandidates(chunks, plan, set, levels, options.noise, progress);
  if (options.isoFraction == options.detectionIsoFraction) return judged;
  CandidateSet again = set;
  again.regions.clear();
  std::vector<const MeasuredCandidate*> significant;
  for (const auto& m : judged)
    if (m.measure.present && m.measure.significance >= options.minSignificance) significant.push_back(&m);
  std::sort(significant.begin(), significant.end(),
            [](const MeasuredCandidate* a, const MeasuredCandidate* b) { return a->region < b->region; });
  for (const auto* m : significant) again.regions.push_back(m->region);
  levels.isoFraction = options.isoFraction;
  levels.gasFractionFrom = -std::numeric_limits<double>::infinity();  // each is a pore: shapes below
  std::vector<MeasuredCandidate> measured = measureCandidates(chunks, plan, again, levels, options.noise, progress);
  std::vector<MeasuredCandidate> out;
  for (auto& m : measured) {
    const auto it = std::lower_bound(significant.begin(), significant.end(), m.region,
                                     [](const MeasuredCandidate* a, std::uint32_t r) { return a->region < r; });
    if (!m.measure.present || it == significant.end() || (*it)->region != m.region) continue;
    const CandidateMeasure& judgement = (*it)->measure;
    m.measure.significance = judgement.significance;
    m.measure.depth = judgement.depth;
    m.measure.localSigma = judgement.localSigma;
    m.measure.correlationVolume = judgement.correlationVolume;
    if (!(judgement.significance >= options.shapeFrom)) m.hasShape = false;
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace

std::vector<Pore> findPores(const Volume& volume, const FeatureSize& fs, const PoreOptions& options,
                            io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return findPores(*chunks, wholeScanPlan(volume.info()), fs, options, progress);
}

std::vector<Pore> findPores(ScanChunks& chunks, const ChunkPlan& plan, const FeatureSize& fs,
                            const PoreOptions& options, io::Interrupter* progress, const FeatureSize* lower) {
  const Volume& header = chunks.header();
  CandidateLevels levels;
  levels.gasFallback = options.airLevel;
  levels.materialFallback = options.materialLevel;
  levels.sigma = options.noiseSigma > 0 ? options.noiseSigma : 1e-6 * std::abs(options.materialLevel - options.airLevel);
  levels.connectivity26 = fs.options().connectivity26;
  levels.gasFractionFrom = std::max(options.shapeFrom, options.minSignificance);
  if (progress) progress->start("Measuring pores");
  std::vector<MeasuredCandidate> measured =
      judgeAndMeasure(chunks, plan, poreCandidates(fs, CandidateKind::Pore, &fs), levels, options, progress);
  if (lower) {
    if (progress) progress->start("Measuring pores joined to the outside air");
    std::vector<MeasuredCandidate> pockets =
        judgeAndMeasure(chunks, plan, poreCandidates(*lower, CandidateKind::Pocket, &fs), levels, options, progress);
    measured.insert(measured.end(), std::make_move_iterator(pockets.begin()), std::make_move_iterator(pockets.end()));
    std::stable_sort(measured.begin(), measured.end(),
                     [](const MeasuredCandidate& a, const MeasuredCandidate& b) { return a.firstVoxel < b.firstVoxel; });
  }
  std::vector<Pore> pores;
  std::vector<const MeasuredCandidate*> kept;
  for (auto& m : measured) {
    if (!m.measure.present || !(m.measure.significance >= options.minSignificance)) continue;
    pores.push_back(poreOf(m, header.info()));
    pores.back().id = static_cast<int>(pores.size());
    pores.back().localSigma = m.measure.localSigma;
    kept.push_back(&m);
  }
  const std::vector<std::uint8_t> outside = outsideRegions(fs);
  const auto& sp = header.scan().spacing;
  const OutsideDistance toOutside(fs, outside, sp);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pores.size(), 16), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) pores[i].distanceToSurface = toOutside(pores[i].centroidIndex);
  });
  finishPores(pores, kept, options.airLevel, sp);
  if (progress) progress->end();
  return pores;
}

}  // namespace ctvdb::sparse
