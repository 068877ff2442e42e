// The materials of a scan, read from its density histogram: the air peak, the material peaks,
// the thresholds between them (midway, the ISO-50 surfaces) and the noise level. These give the
// default thresholds of feature size and pore finding, so a scan never seen before works
// without hand tuning. No OpenVDB here.
#pragma once
#include <string>
#include <vector>

#include "sparse/histogram.h"

namespace ctvdb::sparse {

struct MaterialLevels {
  std::vector<double> peaks;       // grey values as read, ascending; peaks[0] is air (or the darkest material)
  std::vector<double> thresholds;  // thresholds[i] separates peaks[i] and peaks[i+1]
  double noiseSigma = 0.0;         // standard deviation of the noise in the main material
  int mainMaterial = 1;            // index into peaks of the most voluminous non-air material
  std::string describe() const;
  // The class of a value: the number of thresholds at or below it (0 = air-like).
  int classOf(double value) const {
    int c = 0;
    while (c < static_cast<int>(thresholds.size()) && value >= thresholds[c]) ++c;
    return c;
  }
};

// Peaks of the smoothed 1D histogram that hold at least 0.2 % of the voxels and stand out of
// the valley to their neighbours (below 0.6 of the lower peak, or for two populations of 2 %
// each 5 % and 5 counting sigma below it); a first bin that only holds a clamped low tail is no
// peak. Air and the main material are the pair of peaks with the largest sqrt(mass * mass) *
// separation; with a single peak, Otsu's threshold splits it in two, the levels its classes'
// means. The noise sigma is the main peak's half width at half maximum on its narrower side.
MaterialLevels findMaterialLevels(const Histograms& histograms);

}  // namespace ctvdb::sparse
