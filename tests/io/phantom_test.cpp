#include "io/phantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

using Volume = std::vector<std::uint16_t>;

Volume readAll(io::PhantomSource& source) {
  Volume v(static_cast<std::size_t>(source.info().voxelCount()));
  source.readSlices(0, source.info().dims[2], v.data());
  return v;
}

Volume readInSlabs(io::PhantomSource& source, std::int64_t slab) {
  const auto& info = source.info();
  Volume v(static_cast<std::size_t>(info.voxelCount()));
  for (std::int64_t z = 0; z < info.dims[2]; z += slab)
    source.readSlices(z, std::min(slab, info.dims[2] - z), v.data() + z * info.sliceVoxels());
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Scan {
  io::PhantomSource source;
  Volume voxels;
  explicit Scan(io::PhantomOptions o = {}) : source(o), voxels(readAll(source)) {}
  double at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const auto& d = source.info().dims;
    return voxels[static_cast<std::size_t>((z * d[1] + y) * d[0] + x)];
  }
  // The median of the 3x3x3 voxels around the nearest voxel to c.
  double medianAround(const std::array<double, 3>& c) const {
    std::vector<double> v;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          v.push_back(at(std::lround(c[0]) + dx, std::lround(c[1]) + dy, std::lround(c[2]) + dz));
    return median(v);
  }
};

bool nearAnyPore(const io::PhantomSource& s, const io::phantom::Vec3& p, double pad) {
  for (const auto& pore : s.pores()) {
    const double d = std::hypot(p.x - pore.center[0], p.y - pore.center[1], p.z - pore.center[2]);
    if (d < pore.maxRadius() + pad) return true;
  }
  return false;
}

double distanceBetween(const io::PhantomPore& a, const io::PhantomPore& b) {
  return std::hypot(a.center[0] - b.center[0], a.center[1] - b.center[1], a.center[2] - b.center[2]);
}

io::PhantomOptions smallOptions() {
  io::PhantomOptions o;
  o.dims = {72, 64, 56};
  return o;
}

}  // namespace

TEST(PhantomSource, SameSeedGivesSameSlices) {
  io::PhantomSource a(smallOptions()), b(smallOptions());
  EXPECT_EQ(readAll(a), readAll(b));
  auto other = smallOptions();
  other.seed = 2;
  io::PhantomSource c(other);
  EXPECT_NE(readAll(a), readAll(c));
}

TEST(PhantomSource, SlabSizeOrderAndThreadsDoNotChangeTheData) {
  io::PhantomSource source(smallOptions());
  const Volume whole = readAll(source);
  EXPECT_EQ(readInSlabs(source, 1), whole);
  EXPECT_EQ(readInSlabs(source, 7), whole);
  auto single = smallOptions();
  single.threads = 1;
  io::PhantomSource oneThread(single);
  EXPECT_EQ(readInSlabs(oneThread, 13), whole);
  single.threads = 5;
  io::PhantomSource fiveThreads(single);
  EXPECT_EQ(readInSlabs(fiveThreads, 4), whole);
  // Out of order: slice 30 alone, then slice 5.
  const auto slice = source.info().sliceVoxels();
  Volume s(static_cast<std::size_t>(slice));
  source.readSlices(30, 1, s.data());
  EXPECT_TRUE(std::equal(s.begin(), s.end(), whole.begin() + 30 * slice));
  source.readSlices(5, 1, s.data());
  EXPECT_TRUE(std::equal(s.begin(), s.end(), whole.begin() + 5 * slice));
}

TEST(PhantomSource, RejectsSlicesOutsideTheScan) {
  io::PhantomSource source(smallOptions());
  Volume s(static_cast<std::size_t>(source.info().sliceVoxels()));
  EXPECT_THROW(source.readSlices(56, 1, s.data()), io::InputError);
  EXPECT_THROW(source.readSlices(-1, 1, s.data()), io::InputError);
}

TEST(PhantomSource, MaterialsReadNearTheirGreyValues) {
  Scan scan;
  const auto& m = scan.source.materials();
  const auto& g = scan.source.geometry();
  std::vector<double> air, aluminium, insert;
  for (std::int64_t z = 0; z < 128; z += 3)
    for (std::int64_t y = 0; y < 128; y += 3)
      for (std::int64_t x = 0; x < 128; x += 3) {
        const io::phantom::Vec3 p{double(x), double(y), double(z)};
        if (g.solidDistance(p) > 5) air.push_back(scan.at(x, y, z));
        else if (g.insertDistance(p) < -1.5) insert.push_back(scan.at(x, y, z));
        else if (g.aluminiumDistance(p) < -4 && !nearAnyPore(scan.source, p, 4)) aluminium.push_back(scan.at(x, y, z));
      }
  EXPECT_NEAR(median(air), m.air, 300);
  EXPECT_NEAR(median(aluminium), m.aluminium, 0.05 * m.aluminium);
  EXPECT_NEAR(median(insert), m.insert, 0.06 * m.insert);
  EXPECT_GT(median(air), 0);  // not exactly zero: noise and a grey offset like real scans
}

TEST(PhantomSource, LargePoresReadNearPoreValueSmallOnesLoseContrast) {
  io::PhantomOptions quiet;
  quiet.noiseSigma = 0;
  quiet.ringAmplitude = 0;
  Scan noisy, clean(quiet);
  const auto& m = noisy.source.materials();
  int large = 0, small = 0;
  for (const auto& pore : noisy.source.pores()) {
    if (pore.minRadius() >= 4) {
      ++large;
      EXPECT_NEAR(noisy.medianAround(pore.center), m.pore, 1500) << "pore " << pore.id;
    }
  }
  for (const auto& pore : clean.source.pores()) {
    if (pore.maxRadius() < 1.0 && pore.distanceToSurface > 4) {
      ++small;
      EXPECT_GT(clean.at(std::lround(pore.center[0]), std::lround(pore.center[1]), std::lround(pore.center[2])),
                (m.pore + m.aluminium) / 2)
          << "pore " << pore.id;
    }
  }
  EXPECT_GT(large, 0);
  EXPECT_GT(small, 0);
}

TEST(PhantomSource, PoreTruthIsConsistent) {
  io::PhantomSource source;
  const auto& pores = source.pores();
  const auto& g = source.geometry();
  ASSERT_GE(pores.size(), 30u);
  std::map<int, std::vector<const io::PhantomPore*>> groups;
  double smallest = 1e9, largest = 0;
  int near = 0;
  for (std::size_t i = 0; i < pores.size(); ++i) {
    const auto& p = pores[i];
    EXPECT_EQ(p.id, static_cast<int>(i) + 1);
    const io::phantom::Vec3 c{p.center[0], p.center[1], p.center[2]};
    EXPECT_LT(g.aluminiumDistance(c), -p.maxRadius()) << "pore " << p.id << " pokes out of the aluminium";
    EXPECT_GT(g.insertDistance(c), p.maxRadius()) << "pore " << p.id << " reaches the insert";
    EXPECT_NEAR(p.volumeVoxels, 4.0 / 3.0 * M_PI * p.radii[0] * p.radii[1] * p.radii[2], 1e-9);
    EXPECT_NEAR(std::pow(p.equivalentDiameter / 2, 3) * 4.0 / 3.0 * M_PI, p.volumeVoxels, 1e-6);
    if (p.nearSurface) {
      ++near;
      EXPECT_GE(p.distanceToSurface, 1.0 - 1e-9);
      EXPECT_LE(p.distanceToSurface, 3.0);
    }
    smallest = std::min(smallest, p.minRadius());
    largest = std::max(largest, p.maxRadius());
    groups[p.group].push_back(&p);
  }
  EXPECT_GT(near, 0);
  EXPECT_LT(smallest, 1.5);
  EXPECT_GT(largest, 5.0);
  int touching = 0;
  for (const auto& [id, members] : groups)
    if (members.size() == 2) {
      ++touching;
      EXPECT_LT(distanceBetween(*members[0], *members[1]), members[0]->radii[0] + members[1]->radii[0]);
      const double v = io::phantom::groupVolume(pores, id);
      EXPECT_LT(v, members[0]->volumeVoxels + members[1]->volumeVoxels);
      EXPECT_GT(v, std::max(members[0]->volumeVoxels, members[1]->volumeVoxels));
    }
  EXPECT_GT(touching, 0);
  for (std::size_t i = 0; i < pores.size(); ++i)
    for (std::size_t j = i + 1; j < pores.size(); ++j)
      if (pores[i].group != pores[j].group) {
        EXPECT_GE(distanceBetween(pores[i], pores[j]), pores[i].maxRadius() + pores[j].maxRadius() + 3.0);
      }
}

TEST(PhantomSource, AnisotropicDimsWork) {
  io::PhantomOptions o;
  o.dims = {96, 64, 120};
  o.spacing = 0.25;
  Scan scan(o);
  EXPECT_EQ(scan.source.info().dims, o.dims);
  EXPECT_EQ(scan.source.info().spacing[2], 0.25);
  EXPECT_EQ(static_cast<int>(scan.source.pores().size()), io::effectivePoreCount(o));  // 14 for this volume
  for (const auto& p : scan.source.pores())
    EXPECT_LT(scan.source.geometry().aluminiumDistance({p.center[0], p.center[1], p.center[2]}), -p.maxRadius());
  EXPECT_NEAR(scan.at(1, 1, 1), scan.source.materials().air, 4 * o.noiseSigma);
  EXPECT_NEAR(scan.medianAround({47.5, 40, 60}), scan.source.materials().aluminium, 3000);  // the thick top block
}

TEST(PhantomSource, BigAnisotropicScanReadsAMiddleSlice) {
  io::PhantomOptions o;
  o.dims = {512, 512, 600};
  io::PhantomSource source(o);
  EXPECT_GT(source.pores().size(), 1000u);
  Volume slice(static_cast<std::size_t>(source.info().sliceVoxels()));
  source.readSlices(300, 1, slice.data());
  const auto [lo, hi] = std::minmax_element(slice.begin(), slice.end());
  EXPECT_LT(*lo, 6000);
  EXPECT_GT(*hi, 18000);
}

TEST(Phantom, WritePhantomWritesScanAndTruth) {
  test::TempDir tmp;
  io::PhantomOptions o;
  o.dims = {48, 40, 32};
  o.spacing = 0.5;
  o.seed = 7;
  io::writePhantom(tmp.file("cast.mhd"), o);
  ASSERT_TRUE(test::fileExists(tmp.file("cast.mhd")));
  EXPECT_EQ(test::readBytes(tmp.file("cast.raw")).size(), 48u * 40u * 32u * 2u);
  const auto truth = nlohmann::json::parse(test::readText(tmp.file("cast_truth.json")));
  io::PhantomSource source(o);
  EXPECT_EQ(truth["seed"], 7);
  EXPECT_EQ(truth["dims"], nlohmann::json({48, 40, 32}));
  EXPECT_EQ(truth["spacing"][0], 0.5);
  EXPECT_EQ(truth["materials"]["aluminium"], source.materials().aluminium);
  EXPECT_FALSE(truth["conventions"].get<std::string>().empty());
  ASSERT_EQ(truth["pores"].size(), source.pores().size());
  const auto& first = truth["pores"][0];
  const auto& pore = source.pores()[0];
  EXPECT_EQ(first["id"], pore.id);
  EXPECT_EQ(first["center_index"][1], pore.center[1]);
  EXPECT_DOUBLE_EQ(first["center_world"][1].get<double>(), pore.center[1] * 0.5);
  EXPECT_DOUBLE_EQ(first["volume_world"].get<double>(), pore.volumeVoxels * 0.125);
  for (const char* key : {"group", "shape", "radii_voxels", "volume_voxels", "equivalent_diameter_voxels",
                          "near_surface", "distance_to_surface_voxels"})
    EXPECT_TRUE(first.contains(key)) << key;
  EXPECT_FALSE(truth["groups"].empty());
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path())) ++entries;
  EXPECT_EQ(entries, 3u);
}

TEST(Phantom, WritePhantomIntoMissingFolderLeavesNothing) {
  test::TempDir tmp;
  io::PhantomOptions o;
  o.dims = {32, 32, 32};
  EXPECT_THROW(io::writePhantom(tmp.file("nope/cast.mhd"), o), io::OutputError);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}
