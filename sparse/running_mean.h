// A running mean that stays exact to a few ulps however many values it takes: Neumaier's
// compensated sum (Kahan-Babuska) of the values and an integer count. A plain double sum of 1e8
// voxels of about 1e6 loses about 1e-7 of the mean (each addition rounds to the sum's ulp, 0.016
// at 1e14); Welford's update loses about eps * sqrt(n) * |x|. This one errs by about 2 eps |mean|.
// The thesis's region growing compares voxels against the region's running mean (§3.5.1); ctvdb
// grows by class (sparse/feature_size.h) and measures pores (sparse/pores.cpp) with this.
#pragma once
#include <cmath>
#include <cstdint>

namespace ctvdb::sparse {

class RunningMean {
 public:
  void add(double x) {
    const double t = sum_ + x;
    if (std::abs(sum_) >= std::abs(x)) compensation_ += (sum_ - t) + x;
    else compensation_ += (x - t) + sum_;
    sum_ = t;
    ++count_;
  }
  std::int64_t count() const { return count_; }
  double sum() const { return sum_ + compensation_; }
  // NaN when empty.
  double mean() const { return count_ ? sum() / static_cast<double>(count_) : std::nan(""); }

 private:
  double sum_ = 0.0, compensation_ = 0.0;
  std::int64_t count_ = 0;
};

}  // namespace ctvdb::sparse
