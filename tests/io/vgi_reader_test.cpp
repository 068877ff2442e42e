#include "io/vgi_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

// A VGStudio-style header; `file1` holds the [file1] lines after "[file1]".
std::string vgiText(const std::string& file1, const std::string& geometry = "resolution = 0.05 0.06 0.07\nunit = mm\n") {
  return "{volume1}\n[representation]\nsize = 4 3 2\nmirror = 0 0 0\ndatatype = unsigned integer\n"
         "datarange = 0 65535\nbitsperelement = 16\n[file1]\n" + file1 +
         "{volumeprimitive12}\n[description]\ntext = made by a test\n[geometry]\nstatus = visible\n" + geometry;
}

const char* kFile1U16 =
    "SkipHeader = 0\nFileFormat = raw\nSize = 4 3 2\nName = part.vol\nDatatype = unsigned integer\n"
    "datarange = 0 65535\nBitsPerElement = 16\n";

std::vector<std::uint16_t> volumeU16() { return test::rampVolume(4, 3, 2); }

void writeVolU16(const std::string& path) {
  const auto v = volumeU16();
  test::writeBytes(path, v.data(), v.size() * 2);
}

std::string errorOf(const std::string& path) {
  try {
    auto src = io::openVgi(path);
    std::vector<unsigned char> buf(static_cast<std::size_t>(src->info().totalBytes()));
    src->readSlices(0, src->info().dims[2], buf.data());
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VgiReader, ReadsUInt16VolumeAndSpacing) {
  test::TempDir dir;
  test::writeText(dir.file("part.vgi"), vgiText(kFile1U16));
  writeVolU16(dir.file("part.vol"));
  auto src = io::openVgi(dir.file("part.vgi"));
  EXPECT_EQ(src->info().dims, (std::array<std::int64_t, 3>{4, 3, 2}));
  EXPECT_EQ(src->info().type, io::VoxelType::UInt16);
  EXPECT_EQ(src->info().spacing, (std::array<double, 3>{0.05, 0.06, 0.07}));
  EXPECT_EQ(src->info().units, "mm");
  std::vector<std::uint16_t> got(24);
  src->readSlices(0, 1, got.data());
  src->readSlices(1, 1, got.data() + 12);
  EXPECT_EQ(got, volumeU16());
}

// Big-endian int16 after a 16-byte header, named by an absolute Windows path that no longer exists.
TEST(VgiReader, BigEndianSkipHeaderAndWindowsName) {
  test::TempDir dir;
  test::writeText(dir.file("scan.vgi"),
                  vgiText("SkipHeader = 16\nFileFormat = raw\nSize = 4 3 2\nName = \"C:\\CT\\jobs\\data.vol\"\n"
                          "Datatype = signed integer\nBitsPerElement = 16\nEndian = big\n",
                          "resolution = 0.25\nunit = um\n"));
  std::vector<unsigned char> bytes(16, 0xEE);
  for (int i = 0; i < 24; ++i) {
    const std::int16_t v = static_cast<std::int16_t>(i * 100 - 1200);
    bytes.push_back(static_cast<unsigned char>(static_cast<std::uint16_t>(v) >> 8));
    bytes.push_back(static_cast<unsigned char>(v & 0xFF));
  }
  test::writeBytes(dir.file("data.vol"), bytes.data(), bytes.size());
  auto src = io::openVgi(dir.file("scan.vgi"));
  EXPECT_EQ(src->info().type, io::VoxelType::Int16);
  EXPECT_EQ(src->info().spacing, (std::array<double, 3>{0.25, 0.25, 0.25}));
  EXPECT_EQ(src->info().units, "um");
  std::vector<std::int16_t> got(24);
  src->readSlices(0, 2, got.data());
  for (int i = 0; i < 24; ++i) EXPECT_EQ(got[i], i * 100 - 1200) << i;
}

// Float data with no Name: the same-stem .vol next to the header; no [geometry] means spacing 1.
TEST(VgiReader, Float32FromSameStemFile) {
  test::TempDir dir;
  test::writeText(dir.file("f.vgi"),
                  "{volume1}\n[file1]\nsize = 2 2 3\ndatatype = float\nbitsperelement = 32\n");
  std::vector<float> v(12);
  for (int i = 0; i < 12; ++i) v[i] = static_cast<float>(i) * 0.5f - 2.0f;
  test::writeBytes(dir.file("f.vol"), v.data(), v.size() * 4);
  auto src = io::openVgi(dir.file("f.vgi"));
  EXPECT_EQ(src->info().type, io::VoxelType::Float32);
  EXPECT_EQ(src->info().spacing, (std::array<double, 3>{1, 1, 1}));
  std::vector<float> got(12);
  src->readSlices(0, 3, got.data());
  EXPECT_EQ(got, v);
}

TEST(VgiReader, TruncatedVolIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("part.vgi"), vgiText(kFile1U16));
  const auto v = volumeU16();
  test::writeBytes(dir.file("part.vol"), v.data(), 30);
  const std::string msg = errorOf(dir.file("part.vgi"));
  EXPECT_NE(msg.find("part.vol"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(VgiReader, UnsupportedDataTypeIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("u32.vgi"),
                  vgiText("Size = 4 3 2\nName = part.vol\nDatatype = unsigned integer\nBitsPerElement = 32\n"));
  writeVolU16(dir.file("part.vol"));
  const std::string msg = errorOf(dir.file("u32.vgi"));
  EXPECT_NE(msg.find("u32.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unsupported data type"), std::string::npos) << msg;
}

TEST(VgiReader, ZeroDimensionIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("zero.vgi"),
                  vgiText("Size = 4 0 2\nName = part.vol\nDatatype = unsigned integer\nBitsPerElement = 16\n"));
  writeVolU16(dir.file("part.vol"));
  const std::string msg = errorOf(dir.file("zero.vgi"));
  EXPECT_NE(msg.find("zero.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("impossible dimensions"), std::string::npos) << msg;
}

TEST(VgiReader, MissingDataFileIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("lonely.vgi"), vgiText(kFile1U16));
  const std::string msg = errorOf(dir.file("lonely.vgi"));
  EXPECT_NE(msg.find("lonely.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"part.vol\" not found"), std::string::npos) << msg;
}

TEST(VgiReader, MissingHeaderIsAnError) {
  test::TempDir dir;
  const std::string msg = errorOf(dir.file("absent.vgi"));
  EXPECT_NE(msg.find("absent.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(VgiReader, HeaderWithoutSizeIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("nosize.vgi"), "{volume1}\n[file1]\nName = part.vol\n");
  writeVolU16(dir.file("part.vol"));
  const std::string msg = errorOf(dir.file("nosize.vgi"));
  EXPECT_NE(msg.find("nosize.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no size"), std::string::npos) << msg;
}

TEST(VgiReader, NonRawFileFormatIsUnsupported) {
  test::TempDir dir;
  test::writeText(dir.file("tiffs.vgi"),
                  vgiText("FileFormat = tiff\nSize = 4 3 2\nName = part.vol\nDatatype = unsigned integer\n"
                          "BitsPerElement = 16\n"));
  writeVolU16(dir.file("part.vol"));
  const std::string msg = errorOf(dir.file("tiffs.vgi"));
  EXPECT_NE(msg.find("tiffs.vgi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unsupported FileFormat"), std::string::npos) << msg;
}
