#include "io/metaimage_writer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "io/input_error.h"
#include "io/phantom.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

// A float32 scan held in memory.
class FloatSource : public io::SliceSource {
 public:
  FloatSource() {
    info_.dims = {5, 4, 3};
    info_.type = io::VoxelType::Float32;
    info_.spacing = {0.25, 0.5, 2.0};
    info_.origin = {1.0, -2.0, 3.5};
    for (int i = 0; i < 60; ++i) values_.push_back(static_cast<float>(i) * 0.5f - 3.0f);
  }
  const io::ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    std::memcpy(dst, values_.data() + z0 * 20, static_cast<std::size_t>(count * 20) * sizeof(float));
  }
  const std::vector<float>& values() const { return values_; }

 private:
  io::ScanInfo info_;
  std::string path_ = "memory";
  std::vector<float> values_;
};

struct CancelAtOnce : io::Interrupter {
  bool wasInterrupted(int) override { return true; }
};

std::size_t entriesIn(const std::string& dir) {
  return static_cast<std::size_t>(
      std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
}

io::PhantomOptions smallPhantom() {
  io::PhantomOptions o;
  o.dims = {40, 30, 20};
  o.spacing = 0.5;
  return o;
}

}  // namespace

TEST(MetaImageWriter, RawHoldsTheSourceBytes) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("scan.mhd"), source);

  std::vector<std::uint16_t> expected(static_cast<std::size_t>(source.info().voxelCount()));
  io::PhantomSource fresh(smallPhantom());
  fresh.readSlices(0, 20, expected.data());
  const auto raw = test::readBytes(tmp.file("scan.raw"));
  ASSERT_EQ(raw.size(), expected.size() * 2);
  EXPECT_EQ(std::memcmp(raw.data(), expected.data(), raw.size()), 0);
  EXPECT_EQ(entriesIn(tmp.path()), 2u);  // no temporary files left
}

TEST(MetaImageWriter, HeaderDescribesTheScan) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("part.mhd"), source);
  const std::string header = test::readText(tmp.file("part.mhd"));
  for (const char* line : {"ObjectType = Image\n", "NDims = 3\n", "DimSize = 40 30 20\n", "ElementSpacing = 0.5 0.5 0.5\n",
                           "Offset = 0 0 0\n", "ElementType = MET_USHORT\n", "BinaryData = True\n",
                           "BinaryDataByteOrderMSB = False\n", "CompressedData = False\n"})
    EXPECT_NE(header.find(line), std::string::npos) << line;
  const std::string last = "ElementDataFile = part.raw\n";
  ASSERT_GE(header.size(), last.size());
  EXPECT_EQ(header.substr(header.size() - last.size()), last);  // must be the last field
}

TEST(MetaImageWriter, WritesFloatScans) {
  test::TempDir tmp;
  FloatSource source;
  io::writeMetaImage(tmp.file("f.mhd"), source);
  const std::string header = test::readText(tmp.file("f.mhd"));
  EXPECT_NE(header.find("ElementType = MET_FLOAT\n"), std::string::npos);
  EXPECT_NE(header.find("ElementSpacing = 0.25 0.5 2\n"), std::string::npos);
  EXPECT_NE(header.find("Offset = 1 -2 3.5\n"), std::string::npos);
  const auto raw = test::readBytes(tmp.file("f.raw"));
  ASSERT_EQ(raw.size(), 60 * sizeof(float));
  EXPECT_EQ(std::memcmp(raw.data(), source.values().data(), raw.size()), 0);
}

TEST(MetaImageWriter, NamesTypesAndStems) {
  EXPECT_STREQ(io::metaImageElementType(io::VoxelType::UInt8), "MET_UCHAR");
  EXPECT_STREQ(io::metaImageElementType(io::VoxelType::Int16), "MET_SHORT");
  EXPECT_EQ(io::metaImageStem("/a/b/scan.mhd"), "/a/b/scan");
  EXPECT_EQ(io::metaImageStem("/a/b/scan.MHD"), "/a/b/scan");
  EXPECT_EQ(io::metaImageStem("/a/b/scan"), "/a/b/scan");
}

TEST(MetaImageWriter, MissingFolderThrowsAndLeavesNothing) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  EXPECT_THROW(io::writeMetaImage(tmp.file("missing/scan.mhd"), source), io::OutputError);
  EXPECT_EQ(entriesIn(tmp.path()), 0u);
}

TEST(MetaImageWriter, CancelLeavesNothing) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  CancelAtOnce cancel;
  EXPECT_THROW(io::writeMetaImage(tmp.file("scan.mhd"), source, &cancel), io::Cancelled);
  EXPECT_EQ(entriesIn(tmp.path()), 0u);
}

TEST(MetaImageWriter, ReplacesAnEarlierScan) {
  test::TempDir tmp;
  test::writeText(tmp.file("scan.mhd"), "old");
  test::writeText(tmp.file("scan.raw"), "old");
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("scan.mhd"), source);
  EXPECT_EQ(test::readBytes(tmp.file("scan.raw")).size(), 40u * 30u * 20u * 2u);
  EXPECT_EQ(entriesIn(tmp.path()), 2u);
}
