// The parallel union-find feature size (sparse/feature_size.h) against a brute-force BFS flood
// fill over same-class neighbours on the dense array: partition, sizes, classes, border flags,
// tags, the density x feature-size histogram, thread-count independence and the maximum size.
#include "sparse/feature_size.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <vector>

#include "io/memory_source.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"

using namespace ctvdb;

namespace {

using Dims = std::array<std::int64_t, 3>;

struct Dense {
  Dims dims{};
  std::vector<std::uint16_t> v;
  std::size_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
  }
  std::uint16_t& at(std::int64_t x, std::int64_t y, std::int64_t z) { return v[index(x, y, z)]; }
  std::int64_t count() const { return dims[0] * dims[1] * dims[2]; }
};

Dense makeDense(Dims dims, std::uint16_t fill) {
  Dense d;
  d.dims = dims;
  d.v.assign(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), fill);
  return d;
}

int classOf(double v, const std::vector<double>& thresholds) {
  int c = 0;
  while (c < static_cast<int>(thresholds.size()) && v >= thresholds[c]) ++c;
  return c;
}

// Brute force: BFS components of same-class neighbours.
struct Reference {
  std::vector<std::int32_t> label;  // per voxel
  std::vector<std::int64_t> size;   // per component
  std::vector<int> cls;
  std::vector<bool> border;
};

Reference bfsLabel(const Dense& d, const std::vector<double>& thresholds, bool c26) {
  const auto& n = d.dims;
  Reference ref;
  ref.label.assign(d.v.size(), -1);
  std::vector<std::uint8_t> cls(d.v.size());
  for (std::size_t i = 0; i < d.v.size(); ++i) cls[i] = static_cast<std::uint8_t>(classOf(d.v[i], thresholds));
  std::vector<std::array<int, 3>> nbrs;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const int m = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (m == 0 || (!c26 && m != 1)) continue;
        nbrs.push_back({dx, dy, dz});
      }
  std::deque<std::array<std::int64_t, 3>> queue;
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) {
        if (ref.label[d.index(x, y, z)] >= 0) continue;
        const std::int32_t l = static_cast<std::int32_t>(ref.size.size());
        const std::uint8_t c = cls[d.index(x, y, z)];
        ref.size.push_back(0);
        ref.cls.push_back(c);
        ref.border.push_back(false);
        ref.label[d.index(x, y, z)] = l;
        queue.push_back({x, y, z});
        while (!queue.empty()) {
          const auto p = queue.front();
          queue.pop_front();
          ref.size[l]++;
          for (int a = 0; a < 3; ++a)
            if (p[a] == 0 || p[a] == n[a] - 1) ref.border[l] = true;
          for (const auto& o : nbrs) {
            const std::int64_t q[3] = {p[0] + o[0], p[1] + o[1], p[2] + o[2]};
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n[0] || q[1] >= n[1] || q[2] >= n[2]) continue;
            const std::size_t qi = d.index(q[0], q[1], q[2]);
            if (ref.label[qi] >= 0 || cls[qi] != c) continue;
            ref.label[qi] = l;
            queue.push_back({q[0], q[1], q[2]});
          }
        }
      }
  return ref;
}

sparse::Volume toVolume(const Dense& d, std::array<double, 3> spacing = {1, 1, 1}) {
  io::ScanInfo info;
  info.dims = d.dims;
  info.type = io::VoxelType::UInt16;
  info.spacing = spacing;
  io::MemorySource<std::uint16_t> source(info, d.v);
  return sparse::ingest(source);
}

sparse::FeatureSize compute(const Dense& d, const sparse::FeatureSizeOptions& o) {
  const sparse::Volume volume = toVolume(d);
  const sparse::LeafStats stats = sparse::computeLeafStats(volume);
  return sparse::computeFeatureSize(volume, stats, o);
}

// Every voxel's region agrees with the BFS: a bijection between regions and components, equal
// sizes, classes and border flags.
void expectMatchesBfs(const Dense& d, const sparse::FeatureSize& fs, const Reference& ref) {
  const auto& n = d.dims;
  ASSERT_EQ(fs.regions().size(), ref.size.size());
  std::vector<std::int32_t> compOfRegion(fs.regions().size(), -1), regionOfComp(ref.size.size(), -1);
  for (std::int64_t z = 0; z < n[2]; ++z)
    for (std::int64_t y = 0; y < n[1]; ++y)
      for (std::int64_t x = 0; x < n[0]; ++x) {
        const std::uint32_t r = fs.regionOf(x, y, z);
        ASSERT_LT(r, fs.regions().size());
        const std::int32_t c = ref.label[d.index(x, y, z)];
        if (compOfRegion[r] < 0) compOfRegion[r] = c;
        if (regionOfComp[c] < 0) regionOfComp[c] = static_cast<std::int32_t>(r);
        ASSERT_EQ(compOfRegion[r], c) << "region " << r << " spans two BFS components at " << x << "," << y << "," << z;
        ASSERT_EQ(regionOfComp[c], static_cast<std::int32_t>(r))
            << "BFS component " << c << " split into two regions at " << x << "," << y << "," << z;
        ASSERT_EQ(fs.regions()[r].size, ref.size[c]) << x << "," << y << "," << z;
      }
  for (std::size_t r = 0; r < fs.regions().size(); ++r) {
    ASSERT_GE(compOfRegion[r], 0) << "region " << r << " has no voxel";
    EXPECT_EQ(fs.regions()[r].materialClass, ref.cls[compOfRegion[r]]) << r;
    EXPECT_EQ(fs.regions()[r].touchesBorder, ref.border[compOfRegion[r]]) << r;
  }
}

// Random blobs of three classes (values noisy inside each class, some exactly 0 so the air is
// stored as tiles), plus salt voxels that make single-voxel and diagonal-only regions.
Dense randomBlobs(Dims dims, std::uint32_t seed, int blobs = 40) {
  std::mt19937 rng(seed);
  const std::uint16_t base[3] = {0, 20000, 45000};
  std::uniform_int_distribution<int> jitter(0, 6000), pick(0, 2);
  auto valueOf = [&](int c) {
    if (c == 0) return static_cast<std::uint16_t>(jitter(rng) < 3000 ? 0 : jitter(rng));
    return static_cast<std::uint16_t>(base[c] - 3000 + jitter(rng));
  };
  Dense d = makeDense(dims, 0);
  std::vector<std::uint8_t> cls(d.v.size(), 1);
  std::uniform_real_distribution<double> ux(0, double(dims[0])), uy(0, double(dims[1])), uz(0, double(dims[2])),
      ur(1.0, 7.0), u01(0, 1);
  for (int b = 0; b < blobs; ++b) {
    const double cx = ux(rng), cy = uy(rng), cz = uz(rng), r = ur(rng);
    const int c = pick(rng);
    for (std::int64_t z = 0; z < dims[2]; ++z)
      for (std::int64_t y = 0; y < dims[1]; ++y)
        for (std::int64_t x = 0; x < dims[0]; ++x)
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) < r * r)
            cls[d.index(x, y, z)] = static_cast<std::uint8_t>(c);
  }
  for (auto& c : cls)
    if (u01(rng) < 0.04) c = static_cast<std::uint8_t>(pick(rng));
  for (std::size_t i = 0; i < cls.size(); ++i) d.v[i] = valueOf(cls[i]);
  return d;
}

const std::vector<double> kThresholds = {10000.0, 32000.0};

}  // namespace

class FeatureSizeRandom : public ::testing::TestWithParam<std::tuple<bool, std::uint32_t>> {};

TEST_P(FeatureSizeRandom, MatchesBruteForceFloodFill) {
  const auto [c26, seed] = GetParam();
  const Dense d = randomBlobs({37, 29, 23}, seed);
  sparse::FeatureSizeOptions o;
  o.thresholds = kThresholds;
  o.connectivity26 = c26;
  o.minSize = 2;
  o.maxSize = 200;
  const sparse::FeatureSize fs = compute(d, o);
  const Reference ref = bfsLabel(d, kThresholds, c26);
  EXPECT_GT(ref.size.size(), 20u);  // a non-trivial partition
  expectMatchesBfs(d, fs, ref);
  EXPECT_EQ(fs.dims(), d.dims);
}

INSTANTIATE_TEST_SUITE_P(Connectivity, FeatureSizeRandom,
                         ::testing::Combine(::testing::Values(false, true), ::testing::Values(1u, 2u, 3u)),
                         [](const auto& test) {
                           return std::string(std::get<0>(test.param) ? "C26" : "C6") + "_seed" +
                                  std::to_string(std::get<1>(test.param));
                         });

// A plane between two materials through a scan: each block it cuts holds two regions, so its
// labels take 1 bit a voxel (64 bytes), not 16; the uniform blocks hold none.
TEST(FeatureSize, ABlockOfTwoRegionsKeepsOneBitAVoxel) {
  Dense d = makeDense({32, 32, 32}, 30000);
  for (std::int64_t z = 0; z < 32; ++z)
    for (std::int64_t y = 0; y < 32; ++y)
      for (std::int64_t x = 0; x < 32; ++x)
        if (x < 13) d.at(x, y, z) = 1000;  // the plane x = 12.5 cuts the blocks of bx = 1
  sparse::FeatureSizeOptions o;
  o.thresholds = std::vector<double>{10000.0};
  o.minSize = 1;
  o.maxSize = 1 << 20;
  const sparse::FeatureSize fs = compute(d, o);
  EXPECT_EQ(fs.regions().size(), 2u);
  EXPECT_EQ(fs.labelBytes(), 4 * 4 * 64);  // the 4 x 4 cut blocks, 64 bytes each
  EXPECT_EQ(fs.regionOf(12, 5, 5), fs.regionOf(0, 0, 0));
  EXPECT_EQ(fs.regionOf(13, 5, 5), fs.regionOf(31, 31, 31));
  EXPECT_NE(fs.regionOf(12, 5, 5), fs.regionOf(13, 5, 5));
}

// Two voxels of class 0 that touch only diagonally, where the step crosses some block faces and
// runs parallel to others (e.g. (11,7,11) and (10,8,11): blocks (1,0,1) and (1,1,1)). 26-connected
// they are one region; 6-connected two.
TEST(FeatureSize, DiagonalNeighboursAcrossBlockFaces) {
  struct Case {
    Dims off;
    std::array<bool, 3> cross;
  };
  const Case cases[] = {{{-1, 1, 0}, {false, true, false}}, {{1, -1, 0}, {false, true, false}},
                        {{0, -1, 1}, {false, false, true}}, {{-1, 0, 1}, {false, false, true}},
                        {{1, 0, 1}, {false, false, true}},  {{0, 1, -1}, {false, true, false}},
                        {{-1, 1, 1}, {false, true, true}},  {{1, -1, -1}, {true, false, false}},
                        {{-1, 1, 0}, {true, true, false}},  {{1, 1, 1}, {true, true, true}},
                        {{-1, -1, 1}, {false, false, true}}, {{1, -1, 1}, {true, true, true}}};
  for (const Case& c : cases) {
    Dense d = makeDense({24, 24, 24}, 20000);
    std::int64_t p[3], q[3];
    for (int a = 0; a < 3; ++a) {
      p[a] = c.cross[a] ? (c.off[a] > 0 ? 7 : 8) : 11;
      q[a] = p[a] + c.off[a];
    }
    d.at(p[0], p[1], p[2]) = 1000;
    d.at(q[0], q[1], q[2]) = 1000;
    for (bool c26 : {false, true}) {
      sparse::FeatureSizeOptions o;
      o.thresholds = std::vector<double>{10000.0};
      o.connectivity26 = c26;
      o.minSize = 1;
      const auto fs = compute(d, o);
      SCOPED_TRACE(testing::Message() << "voxels " << p[0] << "," << p[1] << "," << p[2] << " and " << q[0] << ","
                                      << q[1] << "," << q[2] << (c26 ? ", 26-connected" : ", 6-connected"));
      EXPECT_EQ(fs.regionOf(p[0], p[1], p[2]) == fs.regionOf(q[0], q[1], q[2]), c26);
      EXPECT_EQ(fs.regions().size(), c26 ? 2u : 3u);
      expectMatchesBfs(d, fs, bfsLabel(d, o.thresholds, c26));
    }
  }
}

// A serpentine of class 0 through class-1 material, 1 voxel thin, crossing every leaf border in
// every direction and every TBB chunk: one region of the right size, and the material one other.
TEST(FeatureSize, SerpentineSpanningTheScanIsOneRegion) {
  const Dims dims = {70, 66, 65};
  Dense d = makeDense(dims, 30000);
  auto carve = [&](std::int64_t x, std::int64_t y, std::int64_t z) { d.at(x, y, z) = 1000; };
  const std::int64_t x0 = 1, x1 = dims[0] - 2;
  for (std::int64_t k = 0; 4 * k + 1 <= dims[2] - 2; ++k) {
    const std::int64_t z = 4 * k + 1;
    std::int64_t lastY = 1;
    for (std::int64_t m = 0; 4 * m + 1 <= dims[1] - 2; ++m) {
      const std::int64_t y = 4 * m + 1;
      for (std::int64_t x = x0; x <= x1; ++x) carve(x, y, z);  // a row along x
      if (4 * m + 5 <= dims[1] - 2)
        for (std::int64_t yy = y; yy <= y + 4; ++yy) carve(m % 2 ? x0 : x1, yy, z);  // turn at alternate ends
      lastY = y;
    }
    if (4 * k + 5 <= dims[2] - 2)  // climb to the next plane at alternate rows
      for (std::int64_t zz = z; zz <= z + 4; ++zz) carve(k % 2 ? x0 : x1, k % 2 ? 1 : lastY, zz);
  }
  std::int64_t carved = 0;
  for (auto v : d.v) carved += v == 1000;
  for (bool c26 : {false, true}) {
    sparse::FeatureSizeOptions o;
    o.thresholds = std::vector<double>{10000.0};
    o.connectivity26 = c26;
    o.minSize = 1;
    o.maxSize = d.count();
    const auto fs = compute(d, o);
    ASSERT_EQ(fs.regions().size(), 2u) << (c26 ? "26" : "6");
    const std::uint32_t r = fs.regionOf(1, 1, 1);
    EXPECT_EQ(fs.regions()[r].materialClass, 0);
    EXPECT_EQ(fs.regions()[r].size, carved);
    EXPECT_FALSE(fs.regions()[r].touchesBorder);
    EXPECT_EQ(fs.regions()[1 - r].size, d.count() - carved);
    EXPECT_TRUE(fs.regions()[1 - r].touchesBorder);
    EXPECT_EQ(fs.featureSize(x1, 61, 61), static_cast<float>(carved));
    expectMatchesBfs(d, fs, bfsLabel(d, o.thresholds, c26));
  }
}

// Air cubes of 1, 2, 27 and 125 voxels in material: min 3, max 100 leaves the first two untagged
// and the last (and the material) too big; the histogram against a dense reference.
TEST(FeatureSize, TagsAndHistogramRows) {
  Dense d = makeDense({40, 36, 30}, 30000);
  auto box = [&](std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t nx, std::int64_t ny, std::int64_t nz,
                 std::uint16_t v) {
    for (std::int64_t k = z; k < z + nz; ++k)
      for (std::int64_t j = y; j < y + ny; ++j)
        for (std::int64_t i = x; i < x + nx; ++i) d.at(i, j, k) = v;
  };
  box(3, 3, 3, 1, 1, 1, 1000);
  box(10, 3, 3, 2, 1, 1, 1500);
  box(20, 20, 10, 3, 3, 3, 2000);
  box(5, 20, 15, 5, 5, 5, 2500);
  d.at(30, 30, 25) = 60000;  // a second density in the material
  sparse::FeatureSizeOptions o;
  o.thresholds = std::vector<double>{10000.0};
  o.minSize = 3;
  o.maxSize = 100;
  const auto fs = compute(d, o);
  EXPECT_EQ(fs.featureSize(3, 3, 3), 0.0f);
  EXPECT_EQ(fs.featureSize(11, 3, 3), 0.0f);
  EXPECT_EQ(fs.featureSize(21, 21, 11), 27.0f);
  EXPECT_EQ(fs.featureSize(7, 22, 17), sparse::kTooBig);
  EXPECT_EQ(fs.featureSize(0, 0, 0), sparse::kTooBig);
  EXPECT_EQ(fs.regions().size(), 5u);

  // Dense reference: density bin floor((v - min) * 256 / (max - min)), size bin from the tag.
  const double vmin = 1000, vmax = 60000;
  std::vector<std::uint64_t> ref(65536, 0);
  std::uint64_t row0 = 0, row255 = 0;
  for (std::int64_t z = 0; z < d.dims[2]; ++z)
    for (std::int64_t y = 0; y < d.dims[1]; ++y)
      for (std::int64_t x = 0; x < d.dims[0]; ++x) {
        const double v = d.at(x, y, z);
        const int db = static_cast<int>(std::min(255.0, std::floor((v - vmin) * 256 / (vmax - vmin))));
        const float t = fs.featureSize(x, y, z);
        const int sb = sparse::FeatureSize::sizeBin(t, o.minSize, o.maxSize);
        ref[static_cast<std::size_t>(sb) * 256 + db]++;
        row0 += t == 0.0f;
        row255 += t == sparse::kTooBig;
      }
  EXPECT_EQ(row0, 3u);
  EXPECT_EQ(row255, static_cast<std::uint64_t>(d.count() - 3 - 27));
  ASSERT_EQ(fs.histogram().size(), 65536u);
  EXPECT_EQ(fs.histogram(), ref);
  std::uint64_t total = 0, h0 = 0, h255 = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const auto c = fs.histogram()[static_cast<std::size_t>(y) * 256 + x];
      total += c;
      if (y == 0) h0 += c;
      if (y == 255) h255 += c;
    }
  EXPECT_EQ(total, static_cast<std::uint64_t>(d.count()));
  EXPECT_EQ(h0, row0);
  EXPECT_EQ(h255, row255);
  EXPECT_EQ(fs.histogram()[static_cast<std::size_t>(sparse::FeatureSize::sizeBin(27.0f, 3, 100)) * 256 +
                           static_cast<int>(std::floor((2000 - vmin) * 256 / (vmax - vmin)))],
            27u);
  // sizeBin's ends.
  EXPECT_EQ(sparse::FeatureSize::sizeBin(3.0f, 3, 100), 1);
  EXPECT_EQ(sparse::FeatureSize::sizeBin(100.0f, 3, 100), 1 + (97 * 254) / 98);
  EXPECT_LE(sparse::FeatureSize::sizeBin(100.0f, 3, 100), 254);
}

TEST(FeatureSize, RejectsBadSizes) {
  const Dense d = makeDense({8, 8, 8}, 100);
  sparse::FeatureSizeOptions o;
  o.thresholds = std::vector<double>{50.0};
  o.minSize = 0;
  EXPECT_THROW(compute(d, o), std::invalid_argument);
  o.minSize = 10;
  o.maxSize = 5;
  EXPECT_THROW(compute(d, o), std::invalid_argument);
}

TEST(FeatureSize, IdenticalForOneTwoAndSixteenThreads) {
  const Dense d = randomBlobs({70, 66, 65}, 11, 120);
  for (bool c26 : {false, true}) {
    sparse::FeatureSizeOptions o;
    o.thresholds = kThresholds;
    o.connectivity26 = c26;
    o.minSize = 3;
    o.maxSize = 2000;
    std::vector<float> firstTags;
    std::vector<std::uint32_t> firstRegions;
    std::vector<std::uint64_t> firstHistogram;
    for (int threads : {1, 2, 16}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const auto fs = compute(d, o);
      std::vector<float> tags;
      std::vector<std::uint32_t> regions;
      tags.reserve(d.v.size());
      for (std::int64_t z = 0; z < d.dims[2]; ++z)
        for (std::int64_t y = 0; y < d.dims[1]; ++y)
          for (std::int64_t x = 0; x < d.dims[0]; ++x) {
            tags.push_back(fs.featureSize(x, y, z));
            regions.push_back(fs.regionOf(x, y, z));
          }
      if (firstTags.empty()) {
        firstTags = tags;
        firstRegions = regions;
        firstHistogram = fs.histogram();
        // Something in every row kind, so the comparison means something.
        EXPECT_NE(std::count(tags.begin(), tags.end(), 0.0f), 0);
        EXPECT_NE(std::count(tags.begin(), tags.end(), sparse::kTooBig), 0);
        EXPECT_NE(std::count_if(tags.begin(), tags.end(), [](float t) { return t > 0; }), 0);
        continue;
      }
      EXPECT_EQ(tags, firstTags) << threads << " threads";
      EXPECT_EQ(regions, firstRegions) << threads << " threads";
      EXPECT_EQ(fs.histogram(), firstHistogram) << threads << " threads";
    }
  }
}

// The maximum only changes tags: same regions, same sizes, for max 3072 and 10240.
TEST(FeatureSize, MaximumChangesTagsNotThePartition) {
  Dense d = randomBlobs({70, 66, 65}, 5, 60);
  // An air box of 16^3 = 4096 voxels inside material: tagged under 10240, too big under 3072.
  for (std::int64_t z = 20; z < 38; ++z)
    for (std::int64_t y = 20; y < 38; ++y)
      for (std::int64_t x = 20; x < 38; ++x)
        d.at(x, y, z) = (x >= 21 && x < 37 && y >= 21 && y < 37 && z >= 21 && z < 37) ? 1000 : 20000;
  sparse::FeatureSizeOptions a, b;
  a.thresholds = b.thresholds = kThresholds;
  a.maxSize = 3072;
  b.maxSize = 10240;
  const auto fa = compute(d, a), fb = compute(d, b);
  ASSERT_EQ(fa.regions().size(), fb.regions().size());
  for (std::size_t r = 0; r < fa.regions().size(); ++r) {
    EXPECT_EQ(fa.regions()[r].size, fb.regions()[r].size);
    EXPECT_EQ(fa.regions()[r].materialClass, fb.regions()[r].materialClass);
  }
  std::int64_t differing = 0;
  for (std::int64_t z = 0; z < d.dims[2]; ++z)
    for (std::int64_t y = 0; y < d.dims[1]; ++y)
      for (std::int64_t x = 0; x < d.dims[0]; ++x) {
        ASSERT_EQ(fa.regionOf(x, y, z), fb.regionOf(x, y, z));
        const float ta = fa.featureSize(x, y, z), tb = fb.featureSize(x, y, z);
        if (ta != tb) {
          ++differing;
          ASSERT_EQ(ta, sparse::kTooBig);
          ASSERT_GT(tb, 3072.0f);
          ASSERT_LE(tb, 10240.0f);
        }
      }
  EXPECT_GE(differing, 4096);
  EXPECT_EQ(fb.featureSize(28, 28, 28), 4096.0f);
  EXPECT_EQ(fa.featureSize(28, 28, 28), sparse::kTooBig);
  std::uint64_t ta = 0, tb = 0;
  for (auto c : fa.histogram()) ta += c;
  for (auto c : fb.histogram()) tb += c;
  EXPECT_EQ(ta, static_cast<std::uint64_t>(d.count()));
  EXPECT_EQ(tb, static_cast<std::uint64_t>(d.count()));
}
