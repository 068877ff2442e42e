#include "io/raw_reader.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "io/direct_read.h"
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

namespace {

// A uint16 ramp of `dims` after a header of `header` bytes, and the source that reads it.
std::vector<std::uint16_t> writeRamp(const std::string& path, const std::array<std::int64_t, 3>& dims, std::int64_t header) {
  std::vector<std::uint16_t> voxels(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = static_cast<std::uint16_t>(i * 2654435761u >> 7);
  std::vector<char> bytes(static_cast<std::size_t>(header), 'h');
  const char* v = reinterpret_cast<const char*>(voxels.data());
  bytes.insert(bytes.end(), v, v + voxels.size() * 2);
  test::writeBytes(path, bytes.data(), bytes.size());
  return voxels;
}

io::SliceSourcePtr openRamp(const std::string& path, const std::array<std::int64_t, 3>& dims, std::int64_t header,
                            io::RawRead mode) {
  io::ScanInfo info;
  info.dims = dims;
  info.type = io::VoxelType::UInt16;
  return io::openRawData(path, info, header, io::Endian::Little, /*exactSize=*/true, "", mode);
}

}  // namespace

// Read past the page cache, a raw file gives the same voxels as through it: aligned slabs
// (straight into the buffer), a header that shifts every slice off the blocks and slabs larger
// than the 8 MB aligned buffer (through it, in pieces), slices in any order.
TEST(RawReader, DirectReadsGiveTheCachedReadsVoxels) {
  test::TempDir dir;
  struct Case {
    std::array<std::int64_t, 3> dims;
    std::int64_t header;
  };
  for (const Case& c : {Case{{64, 32, 9}, 0}, Case{{6, 5, 7}, 7}, Case{{1000, 1000, 11}, 100}}) {
    const std::string path = dir.file("ramp.raw");
    const std::vector<std::uint16_t> voxels = writeRamp(path, c.dims, c.header);
    const std::int64_t slice = c.dims[0] * c.dims[1];
    auto direct = openRamp(path, c.dims, c.header, io::RawRead::Direct);
    auto cached = openRamp(path, c.dims, c.header, io::RawRead::Cached);
    for (const std::int64_t z : {std::int64_t(0), c.dims[2] - 5, std::int64_t(2)}) {
      std::vector<std::uint16_t> a(static_cast<std::size_t>(5 * slice)), b(a.size());
      direct->readSlices(z, 5, a.data());
      cached->readSlices(z, 5, b.data());
      ASSERT_EQ(a, b) << c.dims[0] << " from slice " << z;
      EXPECT_TRUE(std::equal(a.begin(), a.end(), voxels.begin() + z * slice));
    }
  }
}

// Where the file system takes O_DIRECT the reader opens; where it refuses it (tmpfs), so does a
// plain open with O_DIRECT, and RawRead::Direct reads through the cache instead.
TEST(RawReader, DirectReaderOpensWhereTheSystemAllowsIt) {
  test::TempDir dir;
  const std::string path = dir.file("ramp.raw");
  writeRamp(path, {64, 64, 4}, 0);
  io::DirectReader reader(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECT);
  EXPECT_EQ(reader.ok(), fd >= 0);
  if (fd >= 0) ::close(fd);
  if (!reader.ok()) return;
  std::vector<char> whole(64 * 64 * 4 * 2), head(100);
  EXPECT_EQ(reader.read(0, static_cast<std::int64_t>(whole.size()), whole.data()), static_cast<std::int64_t>(whole.size()));
  EXPECT_EQ(reader.read(3, 100, head.data()), 100);
  EXPECT_TRUE(std::equal(head.begin(), head.end(), whole.begin() + 3));
  EXPECT_EQ(reader.read(static_cast<std::int64_t>(whole.size()) - 10, 100, head.data()), 10);  // the end of the file
  // Aligned: straight into the buffer.
  void* p = nullptr;
  ASSERT_EQ(::posix_memalign(&p, 4096, whole.size()), 0);
  std::unique_ptr<char, decltype(&std::free)> buffer(static_cast<char*>(p), &std::free);
  EXPECT_EQ(reader.read(0, static_cast<std::int64_t>(whole.size()), buffer.get()), static_cast<std::int64_t>(whole.size()));
  EXPECT_TRUE(std::equal(whole.begin(), whole.end(), buffer.get()));
}

// A file cut short after it was opened: both ways name the first missing slice.
TEST(RawReader, TruncatedAfterOpeningNamesTheMissingSliceEitherWay) {
  test::TempDir dir;
  for (const io::RawRead mode : {io::RawRead::Direct, io::RawRead::Cached}) {
    const std::string path = dir.file("ramp.raw");
    writeRamp(path, {64, 32, 9}, 0);
    auto source = openRamp(path, {64, 32, 9}, 0, mode);
    ASSERT_EQ(::truncate(path.c_str(), 64 * 32 * 2 * 6 + 10), 0);
    std::vector<std::uint16_t> slab(64 * 32 * 4);
    try {
      source->readSlices(4, 4, slab.data());
      FAIL() << "no error";
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": truncated data: slice 6 of 9 is missing");
    }
  }
}

// Auto reads a small file through the cache and a large uncached one past it; a large file in
// the cache stays in the cache's way. Only the choice is shown here (the bytes are the tests above).
TEST(RawReader, ResidentFractionSeesTheCache) {
  test::TempDir dir;
  const std::string path = dir.file("ramp.raw");
  writeRamp(path, {512, 512, 8}, 0);
  const int fd = ::open(path.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  std::vector<char> all(512 * 512 * 8 * 2);
  ASSERT_EQ(::pread(fd, all.data(), all.size(), 0), static_cast<ssize_t>(all.size()));  // now cached
  EXPECT_GT(io::residentFraction(fd, 0, static_cast<std::int64_t>(all.size())), 0.9);
  ::fdatasync(fd);
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
  EXPECT_LT(io::residentFraction(fd, 0, static_cast<std::int64_t>(all.size())), 0.5);
  ::close(fd);
}

// A direct read leaves a cold file out of the page cache, a cached read puts it in; Auto follows
// the process default (bench ingest sets Cached). Where the file system refuses O_DIRECT both
// read through the cache.
TEST(RawReader, DirectReadsLeaveTheFileOutOfTheCache) {
  test::TempDir dir;
  const std::string path = dir.file("ramp.raw");
  const std::array<std::int64_t, 3> dims{256, 256, 16};
  writeRamp(path, dims, 0);
  const std::int64_t bytes = dims[0] * dims[1] * dims[2] * 2;
  const int fd = ::open(path.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  const bool direct = io::DirectReader(path).ok();
  auto readAll = [&](io::RawRead mode) {
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    auto source = openRamp(path, dims, 0, mode);
    std::vector<std::uint16_t> all(static_cast<std::size_t>(bytes / 2));
    source->readSlices(0, dims[2], all.data());
    return io::residentFraction(fd, 0, bytes);
  };
  if (direct) {
    EXPECT_LT(readAll(io::RawRead::Direct), 0.5);
    EXPECT_GT(readAll(io::RawRead::Cached), 0.9);
    io::setDefaultRawRead(io::RawRead::Direct);
    EXPECT_LT(readAll(io::RawRead::Auto), 0.5);
    io::setDefaultRawRead(io::RawRead::Auto);
    EXPECT_GT(readAll(io::RawRead::Auto), 0.9);  // 8 MB: below the size read past the cache
  } else {
    EXPECT_GT(readAll(io::RawRead::Direct), 0.9);
  }
  ::close(fd);
}
