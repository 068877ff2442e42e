#include "sparse/material_levels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace ctvdb::sparse {
namespace {

std::vector<double> smoothed(const std::vector<std::uint64_t>& h, double sigmaBins) {
  const int n = static_cast<int>(h.size()), r = static_cast<int>(std::ceil(3 * sigmaBins));
  std::vector<double> out(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double sum = 0, wsum = 0;
    for (int k = -r; k <= r; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      const double w = std::exp(-0.5 * k * k / (sigmaBins * sigmaBins));
      sum += w * static_cast<double>(h[j]);
      wsum += w;
    }
    out[i] = sum / wsum;
  }
  return out;
}

int otsu(const std::vector<double>& h) {
  const double total = std::accumulate(h.begin(), h.end(), 0.0);
  double sumAll = 0;
  for (std::size_t i = 0; i < h.size(); ++i) sumAll += i * h[i];
  double w0 = 0, sum0 = 0, best = -1;
  int bestT = static_cast<int>(h.size() / 2);
  for (std::size_t t = 0; t + 1 < h.size(); ++t) {
    w0 += h[t];
    sum0 += t * h[t];
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = sum0 / w0, m1 = (sumAll - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      bestT = static_cast<int>(t);
    }
  }
  return bestT;
}

// The mean bin of counts h over bins [first, last), -1 when they hold none.
double classMean(const std::vector<std::uint64_t>& h, int first, int last) {
  double sum = 0, count = 0;
  for (int i = first; i < last; ++i) {
    sum += i * static_cast<double>(h[i]);
    count += static_cast<double>(h[i]);
  }
  return count > 0 ? sum / count : -1.0;
}

}  // namespace

std::string MaterialLevels::describe() const {
  std::string s = "peaks";
  char buf[64];
  for (double p : peaks) {
    std::snprintf(buf, sizeof(buf), " %.6g", p);
    s += buf;
  }
  s += ", thresholds";
  for (double t : thresholds) {
    std::snprintf(buf, sizeof(buf), " %.6g", t);
    s += buf;
  }
  std::snprintf(buf, sizeof(buf), ", noise sigma %.4g", noiseSigma);
  return s + buf;
}

namespace {

// The counts within 8 bins of bin c.
double massAround(const std::vector<std::uint64_t>& h, int c) {
  const int n = static_cast<int>(h.size());
  double m = 0;
  for (int k = std::max(0, c - 8); k <= std::min(n - 1, c + 8); ++k) m += static_cast<double>(h[k]);
  return m;
}

// Whether the first bin is the low tail of a population clamped there (a scan's noisy air cut off
// at 0 by the reconstruction or the type): at least twice the next bin, yet under 5 % of the
// voxels. Not a population of its own: taken for the air, it would put the pore threshold in
// the air once the noise merges the material into the air's peak. (Air stored as 0, as in the
// engine scan, holds far more: 38 %. A top bin that stands out is kept: denser material clipped
// at the type's maximum is still a material.)
bool clampSpike(const std::vector<std::uint64_t>& h, double total) {
  return h.size() > 1 && static_cast<double>(h[0]) >= 2.0 * static_cast<double>(h[1]) &&
         static_cast<double>(h[0]) < 0.05 * total;
}

// Whether the smoothed counts s dip between peaks p < c enough to be two populations: a valley
// below 0.6 of the lower peak; or, for two big populations (each at least 2 % of `total` within
// 8 bins), a valley at least 5 % below the lower peak and 5 sigma of its counting noise below it
// (the Poisson noise of a count averaged over the smoothing's 2 sqrt(pi) 1.5 = 5.3 bins). The
// second is the very noisy scan: air and material overlap so much that only a shallow valley is
// left between them (README, Validation, beyond the presets), where small bumps (partial
// volume at surfaces) must still merge with their neighbour.
bool realValley(const std::vector<std::uint64_t>& h, const std::vector<double>& s, double total, int p, int c) {
  const double valley = *std::min_element(s.begin() + p, s.begin() + c + 1);
  const double lower = std::min(s[p], s[c]);
  if (valley <= 0.6 * lower) return true;
  const bool big = massAround(h, p) >= 0.02 * total && massAround(h, c) >= 0.02 * total;
  const double countSigma = std::sqrt(std::max(valley, 1.0) / 5.3);
  return big && valley <= 0.95 * lower && lower - valley >= 5.0 * countSigma;
}

// The local maxima of the smoothed counts s that hold enough voxels (0.2 % of `total` within 8
// bins) and are separated by a real valley (realValley; else the taller stays).
std::vector<int> significantPeaks(const std::vector<std::uint64_t>& h, const std::vector<double>& s, double total) {
  const int n = static_cast<int>(h.size());
  std::vector<int> candidates;
  for (int i = 0; i < n; ++i) {
    const double left = i > 0 ? s[i - 1] : -1, right = i + 1 < n ? s[i + 1] : -1;
    if (s[i] > left && s[i] >= right && s[i] > 0 && !(i == 0 && clampSpike(h, total))) candidates.push_back(i);
  }
  std::vector<int> significant;
  for (int c : candidates) {
    if (massAround(h, c) < 0.002 * total) continue;
    if (!significant.empty()) {
      const int p = significant.back();
      if (!realValley(h, s, total, p, c)) {  // keep the taller of the two
        if (s[c] > s[p]) significant.back() = c;
        continue;
      }
    }
    significant.push_back(c);
  }
  return significant;
}

// Air and the main material: the pair of peaks (a below m) with the largest
// sqrt(mass_a * mass_m) * (value_m - value_a), i.e. two big, well separated populations. Peaks
// below the air (padding outside the reconstruction circle) and bumps between the two (partial
// volume at surfaces) are not materials; peaks above the main material are denser materials.
// Empty with fewer than two peaks.
std::vector<int> materialPeaks(const std::vector<std::uint64_t>& h, const std::vector<int>& significant) {
  std::vector<int> peaks;
  if (significant.size() < 2) return peaks;
  int air = 0, main = 1;
  double best = -1;
  for (int a = 0; a < static_cast<int>(significant.size()); ++a)
    for (int m = a + 1; m < static_cast<int>(significant.size()); ++m) {
      const double score =
          std::sqrt(massAround(h, significant[a]) * massAround(h, significant[m])) * (significant[m] - significant[a]);
      if (score > best) {
        best = score;
        air = a;
        main = m;
      }
    }
  peaks.push_back(significant[air]);
  for (int i = main; i < static_cast<int>(significant.size()); ++i) peaks.push_back(significant[i]);
  return peaks;
}

// The noise sigma from peak c's half width at half maximum (of the unsmoothed counts), bins of
// `width`: the narrower of its two sides, so that a neighbouring population overlapping one side
// (air under a very noisy material's lower half) does not widen it.
double noiseSigmaOfPeak(const std::vector<std::uint64_t>& h, int c, double width) {
  const int n = static_cast<int>(h.size());
  const double half = 0.5 * static_cast<double>(h[c]);
  int lo = c, hi = c;
  while (lo > 0 && static_cast<double>(h[lo - 1]) > half) --lo;
  while (hi + 1 < n && static_cast<double>(h[hi + 1]) > half) ++hi;
  const double hwhm = std::max(0.5, std::min(c - lo, hi - c) + 0.5) * width;
  return hwhm / 1.1774;
}

}  // namespace

MaterialLevels findMaterialLevels(const Histograms& hist) {
  const auto& h = hist.density;
  const int n = static_cast<int>(h.size());
  const double width = (hist.valueMax - hist.valueMin) / n;
  auto valueOf = [&](double bin) { return hist.valueMin + (bin + 0.5) * width; };
  const double total = std::accumulate(h.begin(), h.end(), 0.0);
  const std::vector<double> s = smoothed(h, 1.5);
  std::vector<int> peaks = materialPeaks(h, significantPeaks(h, s, total));
  MaterialLevels levels;
  if (peaks.size() < 2) {
    // One population: Otsu's threshold, the peaks its two classes' means (the bins midway either
    // side where a class is empty). So where the noise has merged the material into the air's
    // peak, the material's level is still about where it is, not midway to the scan's maximum.
    const int t = otsu(s);
    double below = classMean(h, 0, t + 1), above = classMean(h, t + 1, n);
    if (below < 0) below = t / 2.0;
    if (above < 0) above = (t + n) / 2.0;
    levels.peaks = {valueOf(below), valueOf(above)};
    levels.thresholds = {valueOf(t)};
    peaks = {static_cast<int>(std::lround(below)), static_cast<int>(std::lround(above))};
  } else {
    for (int p : peaks) levels.peaks.push_back(valueOf(p));
    for (std::size_t i = 0; i + 1 < peaks.size(); ++i) {
      // Midway between neighbouring peaks: the ISO-50 level of a boundary between them.
      levels.thresholds.push_back(0.5 * (levels.peaks[i] + levels.peaks[i + 1]));
    }
  }
  levels.mainMaterial = 1;
  levels.noiseSigma = noiseSigmaOfPeak(h, peaks[1], width);
  return levels;
}

}  // namespace ctvdb::sparse
