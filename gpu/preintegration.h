// Pre-integrated classification (Engel, Kraus, Ertl 2001; thesis §2.3): a table of the 1D transfer
// function integrated over a ray segment whose density runs linearly from the front sample's to
// the back sample's, for one segment length. No GL here.
//
// Entry (f, b) (index b * n + f) holds the segment from normalized density f / (n - 1) to
// b / (n - 1) of stepVoxels voxels. The LUT (linear between its entries, as the 1D lookup) gives
// the opacity a of a one-voxel sample, i.e. the extinction tau = -ln(1 - a) per voxel. With the
// integral tables T(x) = int tau and K(x) = int rgb tau over the LUT coordinate (midpoint rule,
// `subSteps` per cell), the segment's opacity is 1 - exp(-stepVoxels (T(b) - T(f)) / (b - f))
// and its colour the extinction-weighted mean colour (K(b) - K(f)) / (T(b) - T(f)) times that
// opacity (premultiplied): Engel et al.'s integral-table form, with the attenuation inside one
// segment left out of the colour (it is bounded by the opacity, so colour never exceeds it).
// For f = b the entry is exactly (rgb a', a') with a' = 1 - (1 - a)^stepVoxels, what
// post-classification gives. O(n^2); each entry is computed on its own, so the table does not
// depend on the thread count.
#pragma once
#include <array>
#include <vector>

namespace ctvdb::gpu {

// lut: the 1D TF's table (straight rgba, entry i at normalized density i / (n - 1)).
std::vector<std::array<float, 4>> preintegrationTable(const std::vector<std::array<float, 4>>& lut, double stepVoxels,
                                                      int subSteps = 4);

}  // namespace ctvdb::gpu
