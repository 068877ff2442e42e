// The vendors' formats as independent tools write them (pydicom, DCMTK's img2dcm and its
// compressors, Pillow, tifffile, numpy: tests/io/tools/make_format_samples.py), read to exactly
// the dims, type, spacing, origin and voxels the tool wrote. The tools are in .ci/packages: a
// missing one fails the test.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "io/input_error.h"
#include "io/open_scan.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

void make(const test::TempDir& dir, const std::string& sample) {
  const std::string cmd = "/usr/bin/python3 " CTVDB_SOURCE_DIR "/tests/io/tools/make_format_samples.py " + sample + " " +
                          dir.path() + " > " + dir.file(sample + ".log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::readText(dir.file(sample + ".log"));
}

std::vector<unsigned char> readAll(io::SliceSource& s) {
  std::vector<unsigned char> v(static_cast<std::size_t>(s.info().totalBytes()));
  const std::int64_t nz = s.info().dims[2];
  for (std::int64_t z = 0; z < nz; z += 2) s.readSlices(z, std::min<std::int64_t>(2, nz - z), v.data() + z * s.info().sliceBytes());
  return v;
}

// Reads CASE.expected.* and compares the scan at its path.
void expectSample(const test::TempDir& dir, const std::string& name, const io::SourceOptions& options = {}) {
  const auto meta = nlohmann::json::parse(test::readText(dir.file(name + ".expected.json")));
  const auto source = io::openScan(dir.file(meta["path"].get<std::string>()), {}, options);
  const io::ScanInfo& info = source->info();
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(info.dims[a], meta["dims"][a].get<std::int64_t>()) << name << " axis " << a;
    EXPECT_NEAR(info.spacing[a], meta["spacing"][a].get<double>(), 1e-9) << name << " axis " << a;
    EXPECT_NEAR(info.origin[a], meta["origin"][a].get<double>(), 1e-9) << name << " axis " << a;
  }
  EXPECT_STREQ(io::toString(info.type), meta["type"].get<std::string>().c_str()) << name;
  const auto expected = test::readBytes(dir.file(name + ".expected.raw"));
  ASSERT_EQ(static_cast<std::int64_t>(expected.size()), info.totalBytes()) << name;
  EXPECT_TRUE(readAll(*source) == expected) << name << ": the voxels differ";
}

void expectError(const std::function<void()>& f, const std::string& file, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << words;
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(DicomReader, PydicomSeriesWithInterceptAsInt16) {
  test::TempDir dir;
  make(dir, "dicom_ct");
  expectSample(dir, "dicom_ct");
  const auto s = io::openScan(dir.file("dicom_ct"));
  ASSERT_TRUE(s->info().source.find("voltage_kv"));
  EXPECT_EQ(*s->info().source.find("voltage_kv"), "160");
  EXPECT_EQ(io::detectScanFormat(dir.file("dicom_ct")), io::ScanFormat::Dicom);
}

TEST(DicomReader, ReverseSliceOrderIsSortedAlongTheNormal) {
  test::TempDir dir;
  make(dir, "dicom_reverse");
  expectSample(dir, "dicom_reverse");
}

TEST(DicomReader, SlopeNotOneGivesFloat32) {
  test::TempDir dir;
  make(dir, "dicom_slope");
  expectSample(dir, "dicom_slope");
}

TEST(DicomReader, MultiFrameWithPerFramePositions) {
  test::TempDir dir;
  make(dir, "dicom_multiframe");
  expectSample(dir, "dicom_multiframe");
}

TEST(DicomReader, Img2dcmSlicesInReverseOrder) {
  test::TempDir dir;
  make(dir, "dicom_img2dcm");
  expectSample(dir, "dicom_img2dcm");
}

TEST(DicomReader, CompressedTransferSyntaxes) {
  for (const char* codec : {"jpeg", "jpegls", "rle", "deflate"}) {
    test::TempDir dir;
    make(dir, std::string("dicom_codec_") + codec);
    expectSample(dir, std::string("dicom_codec_") + codec);
  }
}

// DCMTK's RLE decoder reads out of bounds on segment offsets outside the fragment (fuzz_dicom):
// the reader checks each fragment's RLE header first and names the file and the segment.
TEST(DicomReader, RleSegmentOffsetOutsideItsFragmentIsAnError) {
  test::TempDir dir;
  make(dir, "dicom_codec_rle");
  std::string first;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("dicom_codec_rle")))
    if (first.empty() || e.path().string() < first) first = e.path().string();
  std::vector<unsigned char> bytes = test::readBytes(first);
  const unsigned char header[] = {2, 0, 0, 0, 64, 0, 0, 0};  // 2 segments (16-bit), the first at 64
  const auto at = std::search(bytes.begin(), bytes.end(), std::begin(header), std::end(header));
  ASSERT_NE(at, bytes.end()) << "no RLE header in " << first;
  const std::size_t second = static_cast<std::size_t>(at - bytes.begin()) + 8;
  for (int b = 0; b < 4; ++b) bytes[second + b] = 0xF0;  // segment 2 at 4042322160
  test::writeBytes(first, bytes.data(), bytes.size());
  expectError([&] { readAll(*io::openScan(dir.file("dicom_codec_rle"))); }, first,
              ": segment 2 starts at 4042322160, outside the fragment's");
}

TEST(DicomReader, GapIsAnErrorNamingTheFile) {
  test::TempDir dir;
  make(dir, "dicom_gap");
  expectError([&] { readAll(*io::openScan(dir.file("dicom_gap"))); }, "IM", "a gap in the series");
}

TEST(DicomReader, SeveralSeriesTheLargestByDefaultAndSeriesPicksOne) {
  test::TempDir dir;
  make(dir, "dicom_two_series");
  expectSample(dir, "dicom_two_series");
  io::SourceOptions o;
  o.series = "1.2.826.0.1.3680043.2.1125.2";
  const auto other = io::openScan(dir.file("dicom_two_series"), {}, o);
  EXPECT_EQ(other->info().dims[2], 2);
  EXPECT_EQ(*other->info().source.find("series_count"), "2");
  o.series = "9.9";
  expectError([&] { io::openScan(dir.file("dicom_two_series"), {}, o); }, "dicom_two_series", "no series 9.9");
}

TEST(DicomReader, PatientFieldsAreMarkedPersonal) {
  test::TempDir dir;
  make(dir, "dicom_ct");
  const auto s = io::openScan(dir.file("dicom_ct"));
  bool found = false;
  for (const auto& f : s->info().source.fields)
    if (f.key == "patient_name") {
      found = true;
      EXPECT_TRUE(f.personal);
      EXPECT_EQ(f.value, "Casting^Part 7");
    }
  EXPECT_TRUE(found);
}

TEST(SkyScanReader, BmpStackWithItsLog) {
  test::TempDir dir;
  make(dir, "skyscan_bmp");
  expectSample(dir, "skyscan_bmp");
  const auto s = io::openScan(dir.file("skyscan_bmp"));  // the folder
  EXPECT_EQ(*s->info().source.find("voltage_kv"), "100");
  EXPECT_EQ(io::detectScanFormat(dir.file("skyscan_bmp")), io::ScanFormat::SkyScan);
}

TEST(SkyScanReader, SixteenBitPng) {
  test::TempDir dir;
  make(dir, "skyscan_png16");
  expectSample(dir, "skyscan_png16");
}

TEST(SkyScanReader, MissingSliceIsNamed) {
  test::TempDir dir;
  make(dir, "skyscan_bmp");
  std::remove(dir.file("skyscan_bmp/part_rec00000042.bmp").c_str());
  expectError([&] { io::openScan(dir.file("skyscan_bmp/part_rec.log")); }, "part_rec.log", "slice 42");
}

TEST(NikonReader, FloatVolAndSixteenBitToldFromTheSize) {
  test::TempDir dir;
  make(dir, "nikon");
  expectSample(dir, "nikon");
  expectSample(dir, "nikon16");
  EXPECT_EQ(*io::openScan(dir.file("part.xtekct"))->info().source.find("voltage_kv"), "160");
}

TEST(NikonReader, ShortDataFileNamesBothFiles) {
  test::TempDir dir;
  make(dir, "nikon");
  test::writeText(dir.file("part.vol"), "short");
  expectError([&] { io::openScan(dir.file("part.xtekct")); }, "part.xtekct", "part.vol");
}

// Found by fuzz_nikon: dims whose voxel count fits but whose float32 bytes overflow.
TEST(NikonReader, DimsWhoseBytesOverflowAreRefused) {
  test::TempDir dir;
  test::writeText(dir.file("huge.xtekct"), "[XTekCT]\nVoxelsX=931982412\nVoxelsY=4\nVoxelsZ=931982412\n");
  test::writeText(dir.file("huge.vol"), "x");
  expectError([&] { io::openScan(dir.file("huge.xtekct")); }, "huge.xtekct", "the voxel count overflows");
}

TEST(NsiReader, HeaderPairWithTwoDataFiles) {
  test::TempDir dir;
  make(dir, "nsi");
  expectSample(dir, "nsi");
}

TEST(NsiReader, SliceCountsThatDisagreeAreAnError) {
  test::TempDir dir;
  make(dir, "nsi");
  std::string h = test::readText(dir.file("vol.nsihdr"));
  h.replace(h.find("<NbSlices> 2"), 12, "<NbSlices> 4");
  test::writeText(dir.file("vol.nsihdr"), h);
  expectError([&] { io::openScan(dir.file("vol.nsihdr")); }, "vol.nsihdr", "disagree");
}

TEST(ScvReader, Uint16Scv) {
  test::TempDir dir;
  make(dir, "scv");
  expectSample(dir, "scv");
}

TEST(VglReader, CompressedProjectWithAWindowsPath) {
  test::TempDir dir;
  make(dir, "vgl");
  expectSample(dir, "vgl");
}

TEST(VglReader, NotGzipIsAnError) {
  test::TempDir dir;
  test::writeText(dir.file("bad.vgl"), "<project/>");
  expectError([&] { io::openScan(dir.file("bad.vgl")); }, "bad.vgl", "no raw volume");
}

TEST(TiffReader, BigTiffWrittenByTifffile) {
  test::TempDir dir;
  make(dir, "bigtiff");
  expectSample(dir, "bigtiff");
}
