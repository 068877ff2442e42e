#include "io/raw_reader.h"

#include <gtest/gtest.h>

#include <vector>

#include "io/info_override.h"
#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

TEST(RawReader, ParsesDimsAndTypeFromName) {
  std::array<std::int64_t, 3> dims{};
  io::VoxelType type{};
  ASSERT_TRUE(io::parseRawFileName("/a/b/engine_256x256x128_uint8.raw", &dims, &type));
  EXPECT_EQ(dims[0], 256);
  EXPECT_EQ(dims[2], 128);
  EXPECT_EQ(type, io::VoxelType::UInt8);
}

// A raw file reads any slices again, in any order (SliceSource::seekable, which lets the
// out-of-core chunks keep no slabs of their own); an info override keeps that; a stream does not.
TEST(RawReader, IsSeekableAndReadsSlicesInAnyOrder) {
  test::TempDir dir;
  const std::string path = dir.file("ramp_4x3x5_uint8.raw");
  std::vector<std::uint8_t> bytes(4 * 3 * 5);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
  test::writeBytes(path, bytes.data(), bytes.size());
  io::SliceSourcePtr raw = io::openRaw(path, io::RawOptions{});
  EXPECT_TRUE(raw->seekable());
  std::vector<std::uint8_t> slice(12);
  for (const std::int64_t z : {3, 1, 4, 0, 3}) {
    raw->readSlices(z, 1, slice.data());
    EXPECT_EQ(slice[0], z * 12) << z;
    EXPECT_EQ(slice[11], z * 12 + 11) << z;
  }
  io::ScanInfo info = raw->info();
  info.spacing = {2.0, 2.0, 2.0};
  EXPECT_TRUE(io::overrideInfo(std::move(raw), info)->seekable());
  // A source that says nothing is taken for a stream.
  struct Stream final : io::SliceSource {
    io::ScanInfo scan;
    std::string name = "stream";
    const io::ScanInfo& info() const override { return scan; }
    const std::string& path() const override { return name; }
    void readSlices(std::int64_t, std::int64_t, void*) override {}
  };
  EXPECT_FALSE(Stream{}.seekable());
}
