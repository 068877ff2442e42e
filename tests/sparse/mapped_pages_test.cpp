// sparse/mapped_pages.h: the pages of a mapped file that the process touched count in its resident
// set until releaseMappedPages (or a MappedPageReleaser) gives them back; the data stays readable.
#include "sparse/mapped_pages.h"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <vector>

#include "tests/test_support.h"

using namespace ctvdb;

namespace {

constexpr std::size_t kBytes = std::size_t{48} << 20;

struct Mapping {
  explicit Mapping(const std::string& path) {
    file = std::fopen(path.c_str(), "rb");
    data = static_cast<const unsigned char*>(::mmap(nullptr, kBytes, PROT_READ, MAP_SHARED, fileno(file), 0));
  }
  ~Mapping() {
    ::munmap(const_cast<unsigned char*>(data), kBytes);
    std::fclose(file);
  }
  // Reads one byte of every page; returns their sum (so the reads happen).
  std::uint64_t touch() const {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < kBytes; i += 4096) sum += data[i];
    return sum;
  }
  std::FILE* file;
  const unsigned char* data;
};

std::string writeFile(const test::TempDir& dir) {
  std::vector<unsigned char> bytes(kBytes);
  for (std::size_t i = 0; i < kBytes; i += 4096) bytes[i] = static_cast<unsigned char>(i / 4096 % 251);
  const std::string path = dir.file("mapped.bin");
  test::writeBytes(path, bytes.data(), bytes.size());
  return path;
}

}  // namespace

TEST(MappedPages, ReleaseGivesTouchedPagesBackAndKeepsTheData) {
  test::TempDir dir;
  const std::string path = writeFile(dir);
  EXPECT_EQ(sparse::releaseMappedPages(path), 0);  // not mapped
  Mapping m(path);
  ASSERT_NE(m.data, MAP_FAILED);
  const std::int64_t before = sparse::residentFileBytes();
  ASSERT_GT(before, 0);
  const std::uint64_t sum = m.touch();
  const std::int64_t touched = sparse::residentFileBytes();
  EXPECT_GT(touched - before, static_cast<std::int64_t>(kBytes) * 3 / 4);  // mapped pages count
  EXPECT_GE(sparse::releaseMappedPages(path), static_cast<std::int64_t>(kBytes));
  const std::int64_t released = sparse::residentFileBytes();
  EXPECT_LT(released - before, static_cast<std::int64_t>(kBytes) / 8);
  EXPECT_EQ(m.touch(), sum);  // mapped again on the next touch, same bytes
}

TEST(MappedPages, ReleaserGivesPagesBackWhenItEnds) {
  test::TempDir dir;
  const std::string path = writeFile(dir);
  Mapping m(path);
  ASSERT_NE(m.data, MAP_FAILED);
  const std::int64_t before = sparse::residentFileBytes();
  {
    sparse::MappedPageReleaser releaser(path, 1000);
    m.touch();
  }
  EXPECT_LT(sparse::residentFileBytes() - before, static_cast<std::int64_t>(kBytes) / 8);
}
