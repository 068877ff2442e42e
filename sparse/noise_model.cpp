#include "sparse/noise_model.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "sparse/block_selection.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

static_assert(kNoiseMaxLag < 8, "lags stay inside one 8^3 block");
constexpr std::size_t kEnoughBlocks = 32;  // blocks for a sigma and lags good to a few per cent

// One measured block's sums of its residual: squares, and lag products along each axis.
struct BlockNoise {
  double mean = 0;
  double robustSigma = 0;  // 1.4826 x the median absolute residual
  double squares = 0;
  double trendSpan = 0;    // the fitted linear trend's change across the block, its steepest axis
  std::array<std::array<double, kNoiseMaxLag + 1>, 3> lagProducts{};
  bool measured = false;
};

// Blocks of the main material, far from anything else: every voxel of the block and of its 26
// neighbours lies in [ISO-25 of air and material, the next material's threshold).
class PureMaterial {
 public:
  PureMaterial(const LeafStats& stats, const MaterialLevels& levels) : stats_(stats) {
    const double air = levels.peaks[0], material = levels.peaks[levels.mainMaterial];
    lo_ = air + 0.1 * (material - air);
    const int next = levels.mainMaterial;  // the threshold above the main material, if any
    hi_ = next < static_cast<int>(levels.thresholds.size()) ? levels.thresholds[next] : material + (material - air);
    material_ = material;
    gap_ = material - air;
    sigma_ = levels.noiseSigma;
  }
  // Whether the test of every voxel picks the quieter blocks: once the lower bound lies within
  // 3.5 sigma (the histogram's) of the material, a pure block fails it whenever one of its 512
  // voxels is a little low, so the blocks that pass are those with less noise.
  bool picksQuietBlocks() const { return material_ - lo_ < 3.5 * sigma_; }
  // Blocks that may be pure material however noisy: their largest value at least the material's
  // level (a pure block's is about 3 sigma above it; below only with chance 2^-512). No bound
  // above: noise that reaches the next material's threshold would again keep the quieter blocks,
  // and a block holding a denser material fails isMaterial's mean or trend.
  bool mayBePure(std::int64_t b) const { return stats_.maxValue[b] >= material_; }
  // A measured block of the main material by its mean and trend, which for Gaussian noise are
  // independent of its residual, so the choice does not bias the noise: the mean within 10 % of
  // the air-material gap of `level` (cupping moves it a few per cent; a tenth of the block in
  // air moves it 10 %), the trend across the block within 15 % of the gap (a face of the block
  // in air makes one of about half the gap).
  bool isMaterial(const BlockNoise& n, double level) const {
    return std::abs(n.mean - level) <= 0.1 * gap_ && n.trendSpan <= 0.15 * gap_;
  }
  // The material's level from the measured blocks: the median mean of those above the midpoint
  // of air and material. The histogram's peak will not do: where the noise is this strong the
  // air's flank lifts the material's peak above the material's level (by 3400 of a 13000 gap at
  // 60 views), further than the window of isMaterial.
  double levelOf(const std::vector<BlockNoise>& noise) const {
    std::vector<double> means;
    for (const auto& n : noise)
      if (n.measured && n.mean >= material_ - 0.5 * gap_) means.push_back(n.mean);
    if (means.empty()) return material_;
    std::nth_element(means.begin(), means.begin() + static_cast<std::ptrdiff_t>(means.size() / 2), means.end());
    return means[means.size() / 2];
  }
  // neighbours: 26 (the block and all around it), 6 (its faces) or 0 (the block alone).
  bool operator()(std::int64_t bx, std::int64_t by, std::int64_t bz, int neighbours) const {
    const auto& nb = stats_.blocks;
    for (std::int64_t z = bz - 1; z <= bz + 1; ++z)
      for (std::int64_t y = by - 1; y <= by + 1; ++y)
        for (std::int64_t x = bx - 1; x <= bx + 1; ++x) {
          const int steps = int(std::abs(x - bx) + std::abs(y - by) + std::abs(z - bz));
          if ((neighbours == 6 && steps > 1) || (neighbours == 0 && steps > 0)) continue;
          if (x < 0 || y < 0 || z < 0 || x >= nb[0] || y >= nb[1] || z >= nb[2]) return false;
          const std::int64_t b = stats_.index(x, y, z);
          if (stats_.minValue[b] < lo_ || stats_.maxValue[b] >= hi_) return false;
        }
    return true;
  }

 private:
  const LeafStats& stats_;
  double lo_ = 0, hi_ = 0, material_ = 0, gap_ = 0, sigma_ = 0;
};

// The residual of a full 8^3 block after its mean and linear trend (least squares; the centred
// coordinates of a full block are orthogonal, so each slope is one sum); returns the trend's
// change across the block along its steepest axis.
double blockResidual(const double* v, double* r) {
  double mean = 0, slope[3] = {0, 0, 0};
  for (int o = 0; o < 512; ++o) {
    const int c[3] = {o >> 6, (o >> 3) & 7, o & 7};
    mean += v[o];
    for (int a = 0; a < 3; ++a) slope[a] += (c[a] - 3.5) * v[o];
  }
  mean /= 512.0;
  for (double& s : slope) s /= 2688.0;  // sum over the block of (c - 3.5)^2 = 64 * 42
  for (int o = 0; o < 512; ++o) {
    const int c[3] = {o >> 6, (o >> 3) & 7, o & 7};
    r[o] = v[o] - mean - slope[0] * (c[0] - 3.5) - slope[1] * (c[1] - 3.5) - slope[2] * (c[2] - 3.5);
  }
  return 7.0 * std::max({std::abs(slope[0]), std::abs(slope[1]), std::abs(slope[2])});
}

BlockNoise measureBlock(const double* r) {
  BlockNoise out;
  out.measured = true;
  double absolute[512];
  for (int o = 0; o < 512; ++o) {
    out.squares += r[o] * r[o];
    absolute[o] = std::abs(r[o]);
  }
  std::nth_element(absolute, absolute + 256, absolute + 512);
  out.robustSigma = 1.4826 * absolute[256];
  const int stride[3] = {64, 8, 1};
  for (int a = 0; a < 3; ++a)
    for (int lag = 1; lag <= kNoiseMaxLag; ++lag) {
      double sum = 0;
      for (int o = 0; o < 512; ++o) {
        const int c = a == 0 ? o >> 6 : (a == 1 ? (o >> 3) & 7 : o & 7);
        if (c + lag < 8) sum += r[o] * r[o + lag * stride[a]];
      }
      out.lagProducts[a][lag] = sum;
    }
  return out;
}

// Measures blocks [first, last) of blocksToMeasure (indices over nb blocks) in the grid, each
// found by a probe for its leaf (a few thousand blocks: no table over the scan's blocks).
template <typename GridT>
void measureWindow(const GridT& grid, const VolumeInfo& info, const std::array<std::int64_t, 3>& nb,
                   const std::vector<std::int64_t>& blocksToMeasure, std::size_t first, std::size_t last,
                   std::vector<BlockNoise>& out) {
  using TreeT = typename GridT::TreeType;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last, 16), [&](const auto& range) {
    openvdb::tree::ValueAccessor<const TreeT> acc(grid.tree());
    double v[512], r[512];
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::int64_t b = blocksToMeasure[i];
      const openvdb::Coord origin(static_cast<int>(b % nb[0] * 8), static_cast<int>(b / nb[0] % nb[1] * 8),
                                  static_cast<int>(b / (nb[0] * nb[1]) * 8));
      const auto* leaf = acc.probeConstLeaf(origin);
      if (!leaf) continue;  // a constant block holds no noise to measure
      const auto* data = leaf->buffer().data();
      double sum = 0;
      for (int o = 0; o < 512; ++o) sum += v[o] = info.toValue(static_cast<double>(data[o]));
      const double trendSpan = blockResidual(v, r);
      out[i] = measureBlock(r);
      out[i].mean = sum / 512.0;
      out[i].trendSpan = trendSpan;
    }
  });
}

// Out of core, once the scan has been read through: the blocks (in block order) in windows of
// just those blocks (sparse/block_selection.h), as many a window as the plan's window holds,
// instead of every chunk's whole window for a few blocks of it.
void measureSelected(ScanChunks& chunks, const ChunkPlan& plan, const std::array<std::int64_t, 3>& nb,
                     const std::vector<std::int64_t>& blocks, std::vector<BlockNoise>& noise, io::Interrupter* progress) {
  const VolumeInfo& info = chunks.header().info();
  const std::size_t perWindow =
      static_cast<std::size_t>(std::max<std::int64_t>(1, plan.windowBytes / windowBytesPerBlock(info)));
  const std::int64_t layer = nb[0] * nb[1];
  for (std::size_t first = 0; first < blocks.size(); first += perWindow) {
    const std::size_t last = std::min(blocks.size(), first + perWindow);
    const std::int64_t bz0 = blocks[first] / layer, bz1 = blocks[last - 1] / layer + 1;
    BlockSelection only(nb[0], nb[1], bz0, bz1);
    for (std::size_t i = first; i < last; ++i) only.addBlock(blocks[i]);
    const Volume window = chunks.selectedWindow(bz0 * 8, bz1 * 8, only);
    visitGrid(window, [&](const auto& grid) { measureWindow(grid, info, nb, blocks, first, last, noise); });
    if (progress && progress->wasInterrupted(io::percentOf(static_cast<std::int64_t>(last),
                                                            static_cast<std::int64_t>(blocks.size()))))
      throw io::Cancelled();
  }
}

// The sampling lattice: every stride-th block along each axis, so that at most ~65 000 blocks
// of the scan are candidates.
std::int64_t latticeStride(const std::array<std::int64_t, 3>& nb) {
  const double blocks = static_cast<double>(nb[0]) * static_cast<double>(nb[1]) * static_cast<double>(nb[2]);
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(std::cbrt(blocks / 65536.0))));
}

// The blocks to measure on the lattice of stride s, whole (inside the scan), in block order: pure
// by their voxels, with pure face neighbours where there are enough of those (thin parts have
// few), else the block alone; or, where that test picks the quieter blocks, every block that may
// be pure, to be chosen by its mean and trend once read (PureMaterial::isMaterial).
std::vector<std::int64_t> latticeBlocks(const VolumeInfo& info, const LeafStats& stats, std::int64_t s,
                                        const PureMaterial& pure) {
  const auto& nb = stats.blocks;
  std::vector<std::int64_t> blocks;
  auto collect = [&](auto&& keep) {
    blocks.clear();
    for (std::int64_t bz = s / 2; bz < nb[2]; bz += s)
      for (std::int64_t by = s / 2; by < nb[1]; by += s)
        for (std::int64_t bx = s / 2; bx < nb[0]; bx += s) {
          const bool whole = (bx + 1) * 8 <= info.scan.dims[0] && (by + 1) * 8 <= info.scan.dims[1] &&
                             (bz + 1) * 8 <= info.scan.dims[2];
          if (whole && keep(bx, by, bz)) blocks.push_back(stats.index(bx, by, bz));
        }
  };
  if (pure.picksQuietBlocks()) {
    collect([&](std::int64_t bx, std::int64_t by, std::int64_t bz) { return pure.mayBePure(stats.index(bx, by, bz)); });
    return blocks;
  }
  for (const int neighbours : {6, 0}) {
    collect([&](std::int64_t bx, std::int64_t by, std::int64_t bz) { return pure(bx, by, bz, neighbours); });
    if (blocks.size() >= kEnoughBlocks) break;
  }
  return blocks;
}

void pool(NoiseModel& model, const std::vector<std::int64_t>& measuredBlocks, const std::vector<BlockNoise>& noise,
          const std::array<std::int64_t, 3>& nb) {
  double squares = 0, voxels = 0, means = 0;
  std::array<std::array<double, kNoiseMaxLag + 1>, 3> lags{};
  model.tiles = {(nb[0] + kNoiseTileBlocks - 1) / kNoiseTileBlocks, (nb[1] + kNoiseTileBlocks - 1) / kNoiseTileBlocks,
                 (nb[2] + kNoiseTileBlocks - 1) / kNoiseTileBlocks};
  std::vector<double> tileSquares(static_cast<std::size_t>(model.tiles[0] * model.tiles[1] * model.tiles[2]), 0.0);
  std::vector<double> tileVoxels(tileSquares.size(), 0.0);
  // Blocks whose robust spread is far from the median block's hold structure (an edge, a pore, a
  // streak), not noise alone: left out, so a loose choice of blocks does not bias the noise.
  std::vector<double> spreads;
  for (const auto& b : noise)
    if (b.measured) spreads.push_back(b.robustSigma);
  if (spreads.empty()) return;
  std::nth_element(spreads.begin(), spreads.begin() + static_cast<std::ptrdiff_t>(spreads.size() / 2), spreads.end());
  const double typical = spreads[spreads.size() / 2];
  for (std::size_t i = 0; i < noise.size(); ++i) {  // in block order: the same sums for any thread count
    if (!noise[i].measured || noise[i].robustSigma > 1.5 * typical || noise[i].robustSigma < typical / 1.5) continue;
    ++model.measuredBlocks;
    squares += noise[i].squares;
    means += noise[i].mean;
    voxels += 508.0;  // 512 less the 4 fitted parameters
    for (int a = 0; a < 3; ++a)
      for (int lag = 1; lag <= kNoiseMaxLag; ++lag) lags[a][lag] += noise[i].lagProducts[a][lag];
    const std::int64_t b = measuredBlocks[i];
    const std::int64_t bx = b % nb[0], by = (b / nb[0]) % nb[1], bz = b / (nb[0] * nb[1]);
    const std::int64_t t = ((bz / kNoiseTileBlocks) * model.tiles[1] + by / kNoiseTileBlocks) * model.tiles[0] +
                           bx / kNoiseTileBlocks;
    tileSquares[t] += noise[i].squares;
    tileVoxels[t] += 508.0;
  }
  model.tileSigma.assign(tileSquares.size(), 0.0f);
  for (std::size_t t = 0; t < tileSquares.size(); ++t)
    if (tileVoxels[t] > 0) model.tileSigma[t] = static_cast<float>(std::sqrt(tileSquares[t] / tileVoxels[t]));
  if (model.measuredBlocks == 0) return;
  const double variance = squares / voxels;
  model.sigma = std::sqrt(variance);
  model.level = means / static_cast<double>(model.measuredBlocks);
  model.correlationVolume = 1.0;
  for (int a = 0; a < 3; ++a) {
    model.autocorrelation[a][0] = 1.0;
    double sum = 0;
    for (int lag = 1; lag <= kNoiseMaxLag; ++lag) {
      const double pairs = static_cast<double>(model.measuredBlocks) * 64.0 * (8 - lag);
      const double rho = variance > 0 ? lags[a][lag] / pairs / variance : 0.0;
      model.autocorrelation[a][lag] = rho;
      sum += rho;
    }
    // Anticorrelated lags (the ramp filter's negative lobes) would make a cluster's mean less
    // noisy than independent voxels; counting them as independent is the cautious choice.
    model.correlationVolume *= std::max(1.0, 1.0 + 2.0 * sum);
  }
}

}  // namespace

double NoiseModel::sigmaAt(const std::array<double, 3>& index, double fallback) const {
  const double global = sigma > 0 ? sigma : fallback;
  if (tileSigma.empty()) return global;
  std::int64_t t[3];
  for (int a = 0; a < 3; ++a)
    t[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(index[a] / (8.0 * kNoiseTileBlocks))), 0,
                                    tiles[a] - 1);
  double squares = 0;
  int count = 0;
  for (std::int64_t z = t[2] - 1; z <= t[2] + 1; ++z)
    for (std::int64_t y = t[1] - 1; y <= t[1] + 1; ++y)
      for (std::int64_t x = t[0] - 1; x <= t[0] + 1; ++x) {
        if (x < 0 || y < 0 || z < 0 || x >= tiles[0] || y >= tiles[1] || z >= tiles[2]) continue;
        const float s = tileSigma[static_cast<std::size_t>((z * tiles[1] + y) * tiles[0] + x)];
        if (s <= 0) continue;
        squares += static_cast<double>(s) * s;
        ++count;
      }
  return count ? std::sqrt(squares / count) : global;
}

NoiseModel measureNoise(ScanChunks& chunks, const ChunkPlan& plan, const LeafStats& stats,
                        const MaterialLevels& levels, io::Interrupter* progress) {
  NoiseModel model;
  const VolumeInfo& info = chunks.header().info();
  const auto& nb = stats.blocks;
  model.blockStride = latticeStride(nb);
  const std::int64_t s = model.blockStride;
  const PureMaterial pure(stats, levels);
  const std::vector<std::int64_t> blocks = latticeBlocks(info, stats, s, pure);
  model.blocksByMean = pure.picksQuietBlocks();
  std::vector<BlockNoise> noise(blocks.size());
  if (progress) progress->start("Measuring the noise");
  if (!chunks.inMemory() && chunks.complete()) {
    measureSelected(chunks, plan, nb, blocks, noise, progress);
  } else {
    std::size_t next = 0;
    forEachChunkWindow(chunks, plan, 0, progress, [&](const auto& chunk, const Volume& window, io::Interrupter* sub) {
      const std::int64_t end = chunk[1] * nb[0] * nb[1];
      const std::size_t first = next;
      while (next < blocks.size() && blocks[next] < end) ++next;
      if (next > first)
        visitGrid(window, [&](const auto& grid) { measureWindow(grid, info, nb, blocks, first, next, noise); });
      if (sub && sub->wasInterrupted(100)) throw io::Cancelled();
    });
  }
  if (model.blocksByMean) {
    const double level = pure.levelOf(noise);
    for (auto& n : noise) n.measured = n.measured && pure.isMaterial(n, level);
  }
  pool(model, blocks, noise, nb);
  if (progress) progress->end();
  return model;
}

NoiseModel measureNoise(const Volume& volume, const LeafStats& stats, const MaterialLevels& levels,
                        io::Interrupter* progress) {
  const auto chunks = memoryChunks(volume);
  return measureNoise(*chunks, wholeScanPlan(volume.info()), stats, levels, progress);
}

}  // namespace ctvdb::sparse
