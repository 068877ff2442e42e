// --crop, --crop-world and --downsample against numpy's crop and block mean of the same file
// (tests/io/tools/subvolume_reference.py), for every voxel type, including blocks cut short at
// the far edges; the geometry they give; and the boxes they refuse.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "io/input_error.h"
#include "io/open_scan.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

constexpr int kX = 23, kY = 17, kZ = 13;

template <typename T>
std::vector<T> noise(std::uint32_t seed, double lo, double hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<T> v(kX * kY * kZ);
  for (auto& x : v) x = static_cast<T>(d(rng));
  return v;
}

struct Case {
  const char* type;
  std::array<std::int64_t, 6> box;
  int n;
};

template <typename T>
void compareWithNumpy(const test::TempDir& dir, const std::vector<T>& voxels, const Case& c) {
  const std::string in = dir.file(std::string("in_") + c.type + ".raw"), ref = dir.file("ref.raw");
  test::writeBytes(in, voxels.data(), voxels.size() * sizeof(T));
  std::string cmd = "/usr/bin/python3 " CTVDB_SOURCE_DIR "/tests/io/tools/subvolume_reference.py " + in + " " +
                    (std::string(c.type) == "float32" ? "float32" : c.type) + " " + std::to_string(kX) + " " +
                    std::to_string(kY) + " " + std::to_string(kZ);
  for (auto b : c.box) cmd += " " + std::to_string(b);
  cmd += " " + std::to_string(c.n) + " " + ref;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  io::RawOptions raw;
  raw.dims = std::array<std::int64_t, 3>{kX, kY, kZ};
  raw.type = io::parseVoxelType(c.type);
  io::SourceOptions o;
  o.subvolume.crop = c.box;
  o.subvolume.downsample = c.n;
  auto s = io::openScan(in, raw, o);
  const auto expected = test::readBytes(ref);
  ASSERT_EQ(static_cast<std::int64_t>(expected.size()), s->info().totalBytes()) << c.type << " n=" << c.n;
  std::vector<unsigned char> got(expected.size());
  for (std::int64_t z = 0; z < s->info().dims[2]; ++z) s->readSlices(z, 1, got.data() + z * s->info().sliceBytes());
  EXPECT_TRUE(got == expected) << c.type << " n=" << c.n;
}

}  // namespace

TEST(Subvolume, CropAndBlockMeanEqualNumpyForEveryType) {
  test::TempDir dir;
  for (int n : {1, 2, 3, 4}) {
    const std::array<std::int64_t, 6> box{2, 1, 3, 20, 16, 12};
    compareWithNumpy(dir, noise<std::uint8_t>(1, 0, 255), {"uint8", box, n});
    compareWithNumpy(dir, noise<std::uint16_t>(2, 0, 65535), {"uint16", box, n});
    compareWithNumpy(dir, noise<std::int16_t>(3, -32768, 32767), {"int16", box, n});
    compareWithNumpy(dir, noise<float>(4, -1e3, 1e3), {"float32", box, n});
  }
  compareWithNumpy(dir, noise<std::uint16_t>(5, 0, 65535), {"uint16", {0, 0, 0, kX - 1, kY - 1, kZ - 1}, 5});
}

TEST(Subvolume, GeometryOfACropAndADownsample) {
  test::TempDir dir;
  const auto v = noise<std::uint16_t>(6, 0, 1000);
  const std::string in = dir.file("g_23x17x13_uint16.raw");
  test::writeBytes(in, v.data(), v.size() * 2);
  io::SourceOptions o;
  o.spacing = std::array<double, 3>{0.5, 0.25, 2.0};
  o.origin = std::array<double, 3>{10, 20, 30};
  o.subvolume.crop = std::array<std::int64_t, 6>{2, 1, 3, 20, 16, 12};
  o.subvolume.downsample = 2;
  const auto s = io::openScan(in, {}, o);
  EXPECT_EQ(s->info().dims, (std::array<std::int64_t, 3>{10, 8, 5}));
  EXPECT_EQ(s->info().spacing, (std::array<double, 3>{1.0, 0.5, 4.0}));
  // The first block's centre: origin + (lo + 0.5) * spacing.
  EXPECT_DOUBLE_EQ(s->info().origin[0], 10 + 2.5 * 0.5);
  EXPECT_DOUBLE_EQ(s->info().origin[1], 20 + 1.5 * 0.25);
  EXPECT_DOUBLE_EQ(s->info().origin[2], 30 + 3.5 * 2.0);
  EXPECT_EQ(s->info().subvolume, "crop 2 1 3 20 16 12, downsample 2");
}

TEST(Subvolume, CropWorldKeepsTheVoxelsWhoseCentresAreInside) {
  test::TempDir dir;
  const auto v = noise<std::uint16_t>(7, 0, 1000);
  const std::string in = dir.file("w_23x17x13_uint16.raw");
  test::writeBytes(in, v.data(), v.size() * 2);
  io::SourceOptions world, index;
  world.spacing = index.spacing = std::array<double, 3>{0.5, 0.5, 1.0};
  world.subvolume.cropWorld = std::array<double, 6>{1.0, 0.3, 2.0, 5.2, 4.0, 7.5};
  index.subvolume.crop = std::array<std::int64_t, 6>{2, 1, 2, 10, 8, 7};
  const auto a = io::openScan(in, {}, world), b = io::openScan(in, {}, index);
  ASSERT_EQ(a->info().dims, b->info().dims);
  std::vector<std::uint16_t> sa(a->info().voxelCount()), sb(sa.size());
  for (std::int64_t z = 0; z < a->info().dims[2]; ++z) {
    a->readSlices(z, 1, sa.data() + z * a->info().sliceVoxels());
    b->readSlices(z, 1, sb.data() + z * b->info().sliceVoxels());
  }
  EXPECT_EQ(sa, sb);
}

TEST(Subvolume, BoxesOutsideTheScanOrEmptyAreRefused) {
  test::TempDir dir;
  std::vector<std::uint8_t> v(kX * kY * kZ, 1);
  const std::string in = dir.file("r_23x17x13_uint8.raw");
  test::writeBytes(in, v.data(), v.size());
  auto refused = [&](const io::SourceOptions& o, const std::string& words) {
    try {
      io::openScan(in, {}, o);
      ADD_FAILURE() << "accepted; expected " << words;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(in), std::string::npos) << e.what();
    }
  };
  io::SourceOptions o;
  o.subvolume.crop = std::array<std::int64_t, 6>{0, 0, 0, kX, 5, 5};
  refused(o, "outside the scan's 0 0 0 22 16 12");
  o.subvolume.crop = std::array<std::int64_t, 6>{5, 0, 0, 4, 5, 5};
  refused(o, "keeps no voxels along x");
  o.subvolume.crop.reset();
  o.subvolume.cropWorld = std::array<double, 6>{100, 0, 0, 200, 5, 5};
  refused(o, "--crop-world");
}
