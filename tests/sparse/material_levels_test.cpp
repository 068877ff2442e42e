// findMaterialLevels (sparse/material_levels.h) on histograms made to order from Gaussian
// populations: a very noisy scan whose air and material overlap so much that only a shallow
// valley is left between them, its air's low tail clamped at 0 (a spike in the first bin), still
// gives air and material, and that spike is no population of its own; a small bump on the
// material's flank is no second material, a bigger one is.
#include "sparse/material_levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sparse/histogram.h"

using namespace ctvdb;

namespace {

struct Population {
  double weight, mean, sigma;  // sigma 0: uniform over [mean, upper]
  double upper = 0;            // the uniform's upper end
};

double normalCdf(double x, double mean, double sigma) { return 0.5 * std::erfc(-(x - mean) / (sigma * std::sqrt(2.0))); }

// The expected counts of `voxels` drawn from the populations, clamped to [lo, hi] (what falls
// outside lands in the end bins, as a scan clamped to its type's range).
sparse::Histograms histogramOf(const std::vector<Population>& populations, double lo, double hi, double voxels) {
  sparse::Histograms h;
  h.valueMin = lo;
  h.valueMax = hi;
  const int n = sparse::Histograms::kBins;
  const double width = (hi - lo) / n;
  std::vector<double> counts(n, 0.0);
  for (const auto& p : populations)
    for (int b = 0; b < n; ++b) {
      const double a = b == 0 ? -1e300 : lo + b * width, z = b == n - 1 ? 1e300 : lo + (b + 1) * width;
      const double share =
          p.sigma > 0 ? normalCdf(z, p.mean, p.sigma) - normalCdf(a, p.mean, p.sigma)
                      : std::max(0.0, std::min(z, p.upper) - std::max(a, p.mean)) / (p.upper - p.mean);
      counts[b] += p.weight * voxels * share;
    }
  for (double c : counts) h.density.push_back(static_cast<std::uint64_t>(std::llround(c)));
  return h;
}

}  // namespace

TEST(MaterialLevels, AirAndMaterialOverlappingUnderHeavyNoiseAreStillTwoPopulations) {
  // Air 7000 (sigma 3300, its low tail clamped at 0: 1.7 % of the voxels in bin 0), aluminium
  // 20000 (sigma 5000), partial volume between: the valley between them is 0.79 of the aluminium's
  // peak. Taken as one population, air would be the clamp spike and the material the air.
  const auto h = histogramOf({{0.55, 7000, 3300}, {0.35, 20000, 5000}, {0.10, 7000, 0, 20000}}, 0, 45000, 2e6);
  const sparse::MaterialLevels levels = sparse::findMaterialLevels(h);
  ASSERT_GE(levels.peaks.size(), 2u) << levels.describe();
  // The modes of the overlapping sum lie a little inside the populations' means.
  EXPECT_NEAR(levels.peaks[0], 7000, 700) << levels.describe();
  EXPECT_NEAR(levels.peaks[levels.mainMaterial], 20000, 800) << levels.describe();
  EXPECT_NEAR(levels.thresholds[0], 13500, 600) << levels.describe();
  // The material's sigma from the side of its peak away from the air, which the air widens.
  EXPECT_NEAR(levels.noiseSigma, 5000, 5000 * 0.12) << levels.describe();
}

TEST(MaterialLevels, TheClampedTailOfTheAirIsNoPopulationOfItsOwn) {
  // Noisier still (the CT phantom at 20 photons): the material has merged into the air's peak
  // (no valley is left), and 2 % of the voxels are air clamped at 0, a spike in bin 0. Taken
  // for a population, the spike would be the air and the air the material; one population, it
  // is split by Otsu's threshold, its classes' means the levels.
  const auto h = histogramOf({{0.60, 7000, 3800}, {0.30, 20000, 5500}, {0.10, 7000, 0, 20000}}, 0, 50000, 2e6);
  ASSERT_GT(h.density[0], 2 * h.density[1]);
  const sparse::MaterialLevels levels = sparse::findMaterialLevels(h);
  ASSERT_EQ(levels.peaks.size(), 2u) << levels.describe();
  EXPECT_NEAR(levels.peaks[0], 7000, 1500) << levels.describe();
  EXPECT_NEAR(levels.peaks[1], 20000, 2500) << levels.describe();
  EXPECT_NEAR(levels.thresholds[0], 13500, 1500) << levels.describe();
}

TEST(MaterialLevels, ASmallBumpOnTheMaterialsFlankIsNoSecondMaterial) {
  // A bump of 1.2 % of the voxels at 28000 beside aluminium at 22000 (sigma 1500): a local
  // maximum with a valley of 0.77 between, too small to be a material of its own.
  const auto h = histogramOf({{0.55, 4000, 900}, {0.40, 22000, 1500}, {0.012, 28000, 1200}, {0.038, 4000, 0, 22000}},
                             0, 32000, 2e6);
  const sparse::MaterialLevels levels = sparse::findMaterialLevels(h);
  ASSERT_EQ(levels.peaks.size(), 2u) << levels.describe();
  EXPECT_NEAR(levels.peaks[0], 4000, 200);
  EXPECT_NEAR(levels.peaks[1], 22000, 200);
  EXPECT_NEAR(levels.noiseSigma, 1500, 1500 * 0.12);
}

TEST(MaterialLevels, ASecondMaterialOfItsOwnStaysOne) {
  // The same with the bump grown to 4 % of the voxels: a denser material with its threshold.
  const auto h = histogramOf({{0.53, 4000, 900}, {0.40, 22000, 1500}, {0.04, 28000, 1200}, {0.03, 4000, 0, 22000}},
                             0, 32000, 2e6);
  const sparse::MaterialLevels levels = sparse::findMaterialLevels(h);
  ASSERT_EQ(levels.peaks.size(), 3u) << levels.describe();
  EXPECT_NEAR(levels.peaks[1], 22000, 300);
  EXPECT_NEAR(levels.peaks[2], 28000, 300);
  EXPECT_EQ(levels.mainMaterial, 1);
}
