#include "io/tiff_reader.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <vector>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

// How a test TIFF is laid out; pixels come from a value(x, y, page) function.
struct TiffSpec {
  std::uint32_t width = 5, height = 4;
  std::uint16_t bits = 8, format = SAMPLEFORMAT_UINT, samples = 1;
  std::uint16_t photometric = PHOTOMETRIC_MINISBLACK, compression = COMPRESSION_NONE;
  std::uint32_t rowsPerStrip = 2;        // several strips per page
  std::uint32_t tileW = 0, tileH = 0;    // tiled when non-zero
  std::string description;
};

using ValueFn = std::function<double(int x, int y, int z)>;

void storeSample(unsigned char* p, const TiffSpec& s, double v) {
  if (s.bits == 8) *p = static_cast<std::uint8_t>(v);
  else if (s.bits == 16 && s.format == SAMPLEFORMAT_INT) { const std::int16_t t = static_cast<std::int16_t>(v); std::memcpy(p, &t, 2); }
  else if (s.bits == 16) { const std::uint16_t t = static_cast<std::uint16_t>(v); std::memcpy(p, &t, 2); }
  else { const float t = static_cast<float>(v); std::memcpy(p, &t, 4); }
}

// One page of pixels, X fastest, samples interleaved (each sample gets the same value).
std::vector<unsigned char> pagePixels(const TiffSpec& s, const ValueFn& value, int z) {
  const std::size_t bpv = s.bits / 8u * s.samples;
  std::vector<unsigned char> px(std::size_t{s.width} * s.height * bpv);
  for (std::uint32_t y = 0; y < s.height; ++y)
    for (std::uint32_t x = 0; x < s.width; ++x)
      for (int c = 0; c < s.samples; ++c)
        storeSample(&px[(std::size_t{y} * s.width + x) * bpv + c * (s.bits / 8u)], s, value(x, y, z));
  return px;
}

void writePage(TIFF* tif, const TiffSpec& s, const std::vector<unsigned char>& px) {
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, s.width);
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, s.height);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, s.bits);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, s.samples);
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, s.format);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, s.photometric);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, s.compression);
  if (s.compression == COMPRESSION_ADOBE_DEFLATE && s.format != SAMPLEFORMAT_IEEEFP) TIFFSetField(tif, TIFFTAG_PREDICTOR, 2);
  if (!s.description.empty()) TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, s.description.c_str());
  const std::size_t bpv = s.bits / 8u * s.samples, row = s.width * bpv;
  if (s.tileW) {
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, s.tileW);
    TIFFSetField(tif, TIFFTAG_TILELENGTH, s.tileH);
    std::vector<unsigned char> tile(std::size_t{s.tileW} * s.tileH * bpv);
    for (std::uint32_t ty = 0; ty < s.height; ty += s.tileH)
      for (std::uint32_t tx = 0; tx < s.width; tx += s.tileW) {
        std::fill(tile.begin(), tile.end(), 0xAB);  // padding must never show up in the slice
        for (std::uint32_t r = 0; r < s.tileH && ty + r < s.height; ++r)
          std::memcpy(&tile[r * s.tileW * bpv], &px[(ty + r) * row + tx * bpv], std::min(s.tileW, s.width - tx) * bpv);
        ASSERT_GE(TIFFWriteTile(tif, tile.data(), tx, ty, 0, 0), 0);
      }
  } else {
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, s.rowsPerStrip);
    std::vector<unsigned char> line(row);
    for (std::uint32_t y = 0; y < s.height; ++y) {
      std::memcpy(line.data(), &px[y * row], row);  // libtiff may modify the buffer (predictor)
      ASSERT_EQ(TIFFWriteScanline(tif, line.data(), y, 0), 1);
    }
  }
  ASSERT_EQ(TIFFWriteDirectory(tif), 1);
}

// Writes pages z0 .. z0+pages-1 of `value` into one file.
void writeTiff(const std::string& path, const TiffSpec& s, const ValueFn& value, int pages, int z0 = 0) {
  TIFF* tif = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(tif, nullptr);
  for (int z = z0; z < z0 + pages; ++z) writePage(tif, s, pagePixels(s, value, z));
  TIFFClose(tif);
}

double value8(int x, int y, int z) { return (x + 3 * y + 7 * z) & 255; }
double value16(int x, int y, int z) { return x * 1000 + y * 37 + z * 11 + 300; }
double valueI16(int x, int y, int z) { return x * 100 - y * 50 - z * 300 - 1000; }
double valueF32(int x, int y, int z) { return x * 0.5 - y * 0.25 + z * 100.0 + 0.125; }

// Reads the whole stack in two chunks (the reader must stream) and checks every voxel.
template <typename T>
void expectVoxels(io::SliceSource& src, const ValueFn& value) {
  const auto& info = src.info();
  std::vector<T> buf(static_cast<std::size_t>(info.voxelCount()));
  const std::int64_t half = info.dims[2] / 2;
  src.readSlices(0, half, buf.data());
  src.readSlices(half, info.dims[2] - half, buf.data() + half * info.sliceVoxels());
  std::size_t i = 0, bad = 0;
  for (int z = 0; z < info.dims[2]; ++z)
    for (int y = 0; y < info.dims[1]; ++y)
      for (int x = 0; x < info.dims[0]; ++x, ++i)
        if (buf[i] != static_cast<T>(value(x, y, z)) && bad++ < 5)
          ADD_FAILURE() << "voxel " << x << "," << y << "," << z << " is " << +buf[i] << ", expected " << value(x, y, z);
  EXPECT_EQ(bad, 0u);
}

// Runs open + a full read and returns the InputError message ("" if none was thrown).
std::string errorOf(const std::string& path) {
  try {
    auto src = io::openTiffStack(path);
    std::vector<unsigned char> buf(static_cast<std::size_t>(src->info().totalBytes()));
    src->readSlices(0, src->info().dims[2], buf.data());
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TiffStack, FolderOfSlicesInNaturalOrder) {
  test::TempDir dir;
  for (int i = 1; i <= 12; ++i) writeTiff(dir.file("slice" + std::to_string(i) + ".tif"), TiffSpec{}, value8, 1, i - 1);
  test::writeText(dir.file("notes.txt"), "not a slice");
  test::writeText(dir.file("._slice1.tif"), "macOS resource fork");
  auto src = io::openTiffStack(dir.path());
  EXPECT_EQ(src->info().dims, (std::array<std::int64_t, 3>{5, 4, 12}));
  EXPECT_EQ(src->info().type, io::VoxelType::UInt8);
  EXPECT_EQ(src->info().spacing, (std::array<double, 3>{1, 1, 1}));
  expectVoxels<std::uint8_t>(*src, value8);
}

TEST(TiffStack, FolderOfMultiPageFilesTakesEveryPage) {
  test::TempDir dir;
  writeTiff(dir.file("b_2.TIFF"), TiffSpec{}, value8, 2, 2);
  writeTiff(dir.file("b_1.TIF"), TiffSpec{}, value8, 2, 0);
  auto src = io::openTiffStack(dir.path());
  EXPECT_EQ(src->info().dims[2], 4);
  expectVoxels<std::uint8_t>(*src, value8);
}

TEST(TiffStack, MultiPage16BitFileAndRestart) {
  test::TempDir dir;
  TiffSpec s;
  s.width = 7, s.height = 5, s.bits = 16;
  writeTiff(dir.file("stack.tif"), s, value16, 6);
  auto src = io::openTiffStack(dir.file("stack.tif"));
  EXPECT_EQ(src->info().dims, (std::array<std::int64_t, 3>{7, 5, 6}));
  EXPECT_EQ(src->info().type, io::VoxelType::UInt16);
  expectVoxels<std::uint16_t>(*src, value16);
  expectVoxels<std::uint16_t>(*src, value16);  // z0 == 0 restarts
}

TEST(TiffStack, Int16) {
  test::TempDir dir;
  TiffSpec s;
  s.bits = 16, s.format = SAMPLEFORMAT_INT;
  writeTiff(dir.file("signed.tiff"), s, valueI16, 3);
  auto src = io::openTiffStack(dir.file("signed.tiff"));
  EXPECT_EQ(src->info().type, io::VoxelType::Int16);
  expectVoxels<std::int16_t>(*src, valueI16);
}

TEST(TiffStack, Float32) {
  test::TempDir dir;
  TiffSpec s;
  s.bits = 32, s.format = SAMPLEFORMAT_IEEEFP;
  writeTiff(dir.file("float.tif"), s, valueF32, 3);
  auto src = io::openTiffStack(dir.file("float.tif"));
  EXPECT_EQ(src->info().type, io::VoxelType::Float32);
  expectVoxels<float>(*src, valueF32);
}

TEST(TiffStack, TiledWithPartialTiles) {
  test::TempDir dir;
  TiffSpec s;
  s.width = 37, s.height = 21, s.bits = 16, s.tileW = 16, s.tileH = 16;
  writeTiff(dir.file("tiled.tif"), s, value16, 3);
  auto src = io::openTiffStack(dir.file("tiled.tif"));
  EXPECT_EQ(src->info().dims, (std::array<std::int64_t, 3>{37, 21, 3}));
  expectVoxels<std::uint16_t>(*src, value16);
}

TEST(TiffStack, DeflateCompressed) {
  test::TempDir dir;
  TiffSpec s;
  s.width = 33, s.height = 9, s.bits = 16, s.compression = COMPRESSION_ADOBE_DEFLATE, s.rowsPerStrip = 4;
  writeTiff(dir.file("deflate.tif"), s, value16, 4);
  auto src = io::openTiffStack(dir.file("deflate.tif"));
  expectVoxels<std::uint16_t>(*src, value16);
}

TEST(TiffStack, MinIsWhiteIsInverted) {
  test::TempDir dir;
  TiffSpec s;
  s.photometric = PHOTOMETRIC_MINISWHITE;
  writeTiff(dir.file("white.tif"), s, value8, 2);
  auto src = io::openTiffStack(dir.file("white.tif"));
  expectVoxels<std::uint8_t>(*src, [](int x, int y, int z) { return 255 - value8(x, y, z); });
}

TEST(TiffStack, ImageJSpacing) {
  test::TempDir dir;
  TiffSpec s;
  s.description = "ImageJ=1.53t\nimages=2\nslices=2\nunit=mm\nspacing=0.2\n";
  TIFF* tif = TIFFOpen(dir.file("ij.tif").c_str(), "w");
  ASSERT_NE(tif, nullptr);
  TIFFSetField(tif, TIFFTAG_XRESOLUTION, 20.0f);
  TIFFSetField(tif, TIFFTAG_YRESOLUTION, 10.0f);
  writePage(tif, s, pagePixels(s, value8, 0));
  TIFFClose(tif);
  auto src = io::openTiffStack(dir.file("ij.tif"));
  EXPECT_NEAR(src->info().spacing[0], 0.05, 1e-6);
  EXPECT_NEAR(src->info().spacing[1], 0.1, 1e-6);
  EXPECT_NEAR(src->info().spacing[2], 0.2, 1e-9);
  EXPECT_EQ(src->info().units, "mm");
}

TEST(TiffStack, TruncatedFileIsAnError) {
  test::TempDir dir;
  TiffSpec s;
  s.width = 64, s.height = 64;
  writeTiff(dir.file("cut.tif"), s, value8, 3);
  const auto bytes = test::readBytes(dir.file("cut.tif"));
  test::writeBytes(dir.file("cut.tif"), bytes.data(), bytes.size() / 2);  // libtiff puts IFDs after the data
  const std::string msg = errorOf(dir.file("cut.tif"));
  EXPECT_NE(msg.find("cut.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated or corrupt"), std::string::npos) << msg;
}

// A hand-made TIFF with its directory first and the pixel data cut short: opening works, reading fails.
TEST(TiffStack, TruncatedPixelDataIsAnError) {
  auto put16 = [](std::vector<unsigned char>& b, std::uint16_t v) {
    b.push_back(static_cast<unsigned char>(v & 255));
    b.push_back(static_cast<unsigned char>(v >> 8));
  };
  auto put32 = [&](std::vector<unsigned char>& b, std::uint32_t v) { put16(b, static_cast<std::uint16_t>(v & 0xFFFF)); put16(b, static_cast<std::uint16_t>(v >> 16)); };
  const std::uint32_t w = 16, h = 16, entries = 8, dataAt = 8 + 2 + entries * 12 + 4;
  std::vector<unsigned char> b = {'I', 'I', 42, 0};
  put32(b, 8);
  put16(b, entries);
  auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t value) {
    put16(b, tag), put16(b, type), put32(b, 1);
    if (type == 3) put16(b, static_cast<std::uint16_t>(value)), put16(b, 0);
    else put32(b, value);
  };
  entry(256, 4, w), entry(257, 4, h), entry(258, 3, 8), entry(259, 3, 1), entry(262, 3, 1);
  entry(273, 4, dataAt), entry(278, 4, h), entry(279, 4, w * h);
  put32(b, 0);
  b.resize(dataAt + w * h / 2, 7);  // half the pixels
  test::TempDir dir;
  test::writeBytes(dir.file("short.tif"), b.data(), b.size());
  const std::string msg = errorOf(dir.file("short.tif"));
  EXPECT_NE(msg.find("short.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated or corrupt"), std::string::npos) << msg;
}

TEST(TiffStack, SliceSizeMismatchNamesTheSlice) {
  test::TempDir dir;
  TiffSpec s, odd;
  odd.height = 3;
  writeTiff(dir.file("s1.tif"), s, value8, 1);
  writeTiff(dir.file("s2.tif"), s, value8, 1);
  writeTiff(dir.file("s3.tif"), odd, value8, 1);
  const std::string msg = errorOf(dir.path());
  EXPECT_NE(msg.find("s3.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("slice 2 is 5x3, the first slice is 5x4"), std::string::npos) << msg;
}

TEST(TiffStack, PageSizeMismatchInMultiPageFile) {
  test::TempDir dir;
  TIFF* tif = TIFFOpen(dir.file("mixed.tif").c_str(), "w");
  ASSERT_NE(tif, nullptr);
  TiffSpec s, odd;
  odd.width = 6;
  writePage(tif, s, pagePixels(s, value8, 0));
  writePage(tif, odd, pagePixels(odd, value8, 1));
  TIFFClose(tif);
  const std::string msg = errorOf(dir.file("mixed.tif"));
  EXPECT_NE(msg.find("mixed.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("slice 1 is 6x4"), std::string::npos) << msg;
}

TEST(TiffStack, RgbIsUnsupported) {
  test::TempDir dir;
  TiffSpec s;
  s.samples = 3, s.photometric = PHOTOMETRIC_RGB;
  writeTiff(dir.file("colour.tif"), s, value8, 1);
  const std::string msg = errorOf(dir.file("colour.tif"));
  EXPECT_NE(msg.find("colour.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unsupported RGB"), std::string::npos) << msg;
}

TEST(TiffStack, EmptyFolderIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("readme.txt"), "no slices here");
  const std::string msg = errorOf(dir.path());
  EXPECT_NE(msg.find(dir.path()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no TIFF slices in folder"), std::string::npos) << msg;
}

TEST(TiffStack, MissingFileIsAnError) {
  test::TempDir dir;
  const std::string msg = errorOf(dir.file("absent.tif"));
  EXPECT_NE(msg.find("absent.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(TiffStack, NonTiffFileIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("fake.tif"), "this is plain text, not an image");
  const std::string msg = errorOf(dir.file("fake.tif"));
  EXPECT_NE(msg.find("fake.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a TIFF file"), std::string::npos) << msg;
}

// Files written by another writer (tifffile: big-endian, tiled, zlib), if python3 has it.
TEST(TiffStack, ReadsTifffileOutput) {
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import numpy, tifffile' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) { python = candidate; break; }
  }
  if (python.empty()) GTEST_SKIP() << "python3 with numpy and tifffile is not available";
  test::TempDir dir;
  test::writeText(dir.file("gen.py"),
                  "import sys, numpy as np, tifffile\n"
                  "z, y, x = np.mgrid[0:5, 0:19, 0:23]\n"
                  "v = (x * 1000 + y * 37 + z * 11 + 300).astype('>u2')\n"
                  "tifffile.imwrite(sys.argv[1] + '/be.tif', v, byteorder='>', tile=(16, 16), compression='zlib')\n"
                  "for i in range(5):\n"
                  "    tifffile.imwrite(sys.argv[1] + '/f/img_%d.tif' % (i + 1), v[i].astype('<f4'))\n");
  std::filesystem::create_directory(dir.file("f"));
  ASSERT_EQ(std::system((python + " " + dir.file("gen.py") + " " + dir.path()).c_str()), 0);
  auto be = io::openTiffStack(dir.file("be.tif"));
  EXPECT_EQ(be->info().dims, (std::array<std::int64_t, 3>{23, 19, 5}));
  EXPECT_EQ(be->info().type, io::VoxelType::UInt16);
  expectVoxels<std::uint16_t>(*be, value16);
  auto folder = io::openTiffStack(dir.file("f"));
  EXPECT_EQ(folder->info().type, io::VoxelType::Float32);
  expectVoxels<float>(*folder, value16);
}
