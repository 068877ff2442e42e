// The simulated CT scan of the phantom casting: its files, truth and truth mask, a large pore
// reading dark, bytes independent of threads and slabs, bad options and cancellation.
#include "io/ct_phantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

using Volume = std::vector<std::uint16_t>;

io::CtScanOptions quickScan() {
  io::CtScanOptions o;
  o.views = 180;
  return o;
}

Volume readRaw(const std::string& path) {
  const std::vector<unsigned char> bytes = test::readBytes(path);
  Volume v(bytes.size() / 2);
  std::memcpy(v.data(), bytes.data(), v.size() * 2);
  return v;
}

Volume readInSlabs(io::CtPhantomSource& s, std::int64_t slab) {
  const auto& info = s.info();
  Volume v(static_cast<std::size_t>(info.voxelCount()));
  for (std::int64_t z = 0; z < info.dims[2]; z += slab)
    s.readSlices(z, std::min(slab, info.dims[2] - z), v.data() + z * info.sliceVoxels());
  return v;
}

struct StopAtOnce : io::Interrupter {
  bool wasInterrupted(int) override { return true; }
};

}  // namespace

// A pore of radius 2.5-3.4 voxels reads near the air level at its centre, and the truth mask
// labels the voxels inside it with its group (about its analytic volume of them).
TEST(CtPhantom, LargePoreReadsDarkAndTheMaskMarksIt) {
  test::TempDir tmp;
  io::PhantomOptions p;
  p.dims = {48, 48, 48};
  p.seed = 3;
  p.poreMinRadius = 2.5;
  p.poreMaxRadius = 3.4;
  io::CtScanOptions o = quickScan();
  o.photons = 1e5;
  io::writeCtPhantom(tmp.file("ct.mhd"), p, o);
  const Volume scan = readRaw(tmp.file("ct.raw")), mask = readRaw(tmp.file("ct_truth_mask.raw"));
  ASSERT_EQ(scan.size(), 48u * 48u * 48u);
  ASSERT_EQ(mask.size(), scan.size());
  const auto truth = nlohmann::json::parse(test::readText(tmp.file("ct_truth.json")));
  const double air = truth["materials"]["air"], aluminium = truth["materials"]["aluminium"];
  const io::CtPhantomSource source(p, o);
  const auto& pores = source.phantom().pores();
  ASSERT_FALSE(pores.empty());
  const io::PhantomPore& big = *std::max_element(
      pores.begin(), pores.end(), [](const auto& a, const auto& b) { return a.volumeVoxels < b.volumeVoxels; });
  const auto index = [](double x, double y, double z) {
    return static_cast<std::size_t>((std::lround(z) * 48 + std::lround(y)) * 48 + std::lround(x));
  };
  const std::size_t centre = index(big.center[0], big.center[1], big.center[2]);
  EXPECT_LT((scan[centre] - air) / (aluminium - air), 0.35);
  EXPECT_EQ(mask[centre], big.group);
  std::size_t labelled = 0;
  for (std::uint16_t m : mask) {
    labelled += m == big.group;
    if (m) {
      EXPECT_TRUE(std::any_of(pores.begin(), pores.end(), [m](const auto& q) { return q.group == m; }));
    }
  }
  double groupVolume = 0;
  for (const auto& q : pores) groupVolume += q.group == big.group ? q.volumeVoxels : 0;
  EXPECT_NEAR(static_cast<double>(labelled), groupVolume, 0.25 * groupVolume);
  EXPECT_TRUE(test::fileExists(tmp.file("ct_truth_mask.mhd")));
}

// The truth: the phantom's pores, the CT's grey values for the materials, the settings and the map.
TEST(CtPhantom, TruthHoldsTheSettingsAndTheGreyMap) {
  io::PhantomOptions p;
  p.dims = {40, 40, 40};
  const io::CtPhantomSource source(p, quickScan());
  const nlohmann::json t = io::ctTruth(source);
  EXPECT_EQ(t["generator"], "ctvdb phantom --ct");
  EXPECT_EQ(t["pores"].size(), source.phantom().pores().size());
  EXPECT_FALSE(t["options"].contains("noise_sigma"));
  EXPECT_EQ(t["ct"]["grey_map"]["offset"], 7000.0);
  EXPECT_NEAR(t["materials"]["aluminium"].get<double>(), 20000.0, 1e-6);
  EXPECT_GT(t["materials"]["insert"].get<double>(), t["materials"]["aluminium"].get<double>());
  const double scale = t["ct"]["grey_map"]["scale_mm"];
  EXPECT_NEAR(7000 + scale * t["ct"]["grey_map"]["mu_per_mm"]["aluminium"].get<double>(), 20000, 1e-6);
  EXPECT_EQ(t["ct"]["geometry"]["views"], 180);
  EXPECT_EQ(t["ct"]["detector"]["photons_per_pixel_per_view"], quickScan().photons);
  EXPECT_EQ(t["ct"]["tube"]["spectrum"]["kev"].size(), 12u);
}

// Slabs of any size and any thread count give the same bytes.
TEST(CtPhantom, SameBytesForThreadsAndSlabs) {
  io::PhantomOptions p;
  p.dims = {32, 32, 32};
  p.threads = 1;
  io::CtScanOptions o = quickScan();
  o.views = 90;
  io::CtPhantomSource one(p, o);
  const Volume reference = readInSlabs(one, 32);
  p.threads = 2;
  io::CtPhantomSource two(p, o);
  EXPECT_EQ(readInSlabs(two, 8), reference);
  EXPECT_EQ(readInSlabs(two, 3), reference);
}

TEST(CtPhantom, BadOptionsAndSlicesThrow) {
  io::PhantomOptions p;
  p.dims = {32, 32, 32};
  io::CtScanOptions o = quickScan();
  o.views = 4;
  EXPECT_THROW(io::CtPhantomSource(p, o), std::invalid_argument);
  o = quickScan();
  o.sourceToCentre = 10;  // inside the field of view
  EXPECT_THROW(io::CtPhantomSource(p, o), std::invalid_argument);
  io::CtPhantomSource source(p, quickScan());
  Volume slice(32 * 32);
  EXPECT_THROW(source.readSlices(32, 1, slice.data()), io::InputError);
}

// A cancel leaves nothing behind.
TEST(CtPhantom, CancelLeavesNoFiles) {
  test::TempDir tmp;
  io::PhantomOptions p;
  p.dims = {32, 32, 32};
  StopAtOnce stop;
  EXPECT_THROW(io::writeCtPhantom(tmp.file("ct.mhd"), p, quickScan(), &stop), io::Cancelled);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}
