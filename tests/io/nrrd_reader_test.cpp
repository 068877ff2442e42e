#include "io/nrrd_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <type_traits>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

constexpr int NX = 13, NY = 7, NZ = 5;

template <class T>
std::vector<T> volume(int nx = NX, int ny = NY, int nz = NZ) {
  std::vector<T> v;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const double value = x * 7 + y * 131 - z * 1031 + (std::is_same_v<T, float> ? 0.25 : 0.0);
        if constexpr (std::is_same_v<T, std::uint8_t>) v.push_back(static_cast<T>((x + 3 * y + 5 * z) & 0xff));
        else if constexpr (std::is_same_v<T, std::uint16_t>) v.push_back(static_cast<T>(value + 20000));
        else v.push_back(static_cast<T>(value));
      }
  return v;
}

// The voxels as file bytes, little or big endian.
template <class T>
std::string toBytes(const std::vector<T>& v, bool bigEndian = false) {
  std::string out(v.size() * sizeof(T), '\0');
  std::memcpy(out.data(), v.data(), out.size());
  if (bigEndian)
    for (std::size_t i = 0; i < out.size(); i += sizeof(T)) std::reverse(out.begin() + i, out.begin() + i + sizeof(T));
  return out;
}

// zlib (windowBits 15) or gzip (31) stream.
std::string deflateBytes(const std::string& raw, int windowBits = 15) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, windowBits, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, raw.size()) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// Reads the scan two slices at a time, as ingest does.
template <class T>
std::vector<T> readAll(io::SliceSource& src) {
  const auto& info = src.info();
  std::vector<T> out(static_cast<std::size_t>(info.voxelCount()));
  for (std::int64_t z = 0; z < info.dims[2]; z += 2) {
    const std::int64_t n = std::min<std::int64_t>(2, info.dims[2] - z);
    src.readSlices(z, n, out.data() + z * info.sliceVoxels());
  }
  return out;
}

// A NRRD header ending with its empty line; `extra` adds fields (e.g. "data file: x.raw"). For an
// attached file the caller appends the voxel bytes.
std::string header(const std::string& type, const std::string& extra = "", const std::string& sizes = "",
                   const std::string& encoding = "raw") {
  return "NRRD0004\n# a comment\ntype: " + type + "\ndimension: 3\nsizes: " +
         (sizes.empty() ? std::to_string(NX) + " " + std::to_string(NY) + " " + std::to_string(NZ) : sizes) +
         "\nspacings: 0.5 0.25 2\nencoding: " + encoding + "\nendian: little\nkey:=value\n" + extra + "\n";
}

void expectInputError(const std::function<void()>& f, const std::string& file, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one about " << word;
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(word), std::string::npos) << msg;
  }
}

void openAndRead(const std::string& path) {
  auto src = io::openNrrd(path);
  std::vector<unsigned char> buf(static_cast<std::size_t>(src->info().totalBytes()));
  for (std::int64_t z = 0; z < src->info().dims[2]; ++z)
    src->readSlices(z, 1, buf.data() + z * src->info().sliceBytes());
}

}  // namespace

TEST(NrrdReader, AttachedUInt16) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("scan.nrrd"), header("unsigned short") + toBytes(v));
  auto src = io::openNrrd(dir.file("scan.nrrd"));
  const auto& info = src->info();
  EXPECT_EQ(info.dims[0], NX);
  EXPECT_EQ(info.dims[1], NY);
  EXPECT_EQ(info.dims[2], NZ);
  EXPECT_EQ(info.type, io::VoxelType::UInt16);
  EXPECT_DOUBLE_EQ(info.spacing[1], 0.25);
  EXPECT_DOUBLE_EQ(info.spacing[2], 2.0);
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(NrrdReader, DetachedBigEndianInt16WithSpaceDirections) {
  test::TempDir dir;
  const auto v = volume<std::int16_t>();
  test::writeText(dir.file("scan.nhdr"),
                  "NRRD0005\ntype: short\ndimension: 3\nsizes: 13 7 5\nspace: left-posterior-superior\n"
                  "space directions: (0.5,0,0) (0, 0.25, 0) (0,0,2)\nspace origin: (1,-2,3.5)\n"
                  "space units: \"um\" \"um\" \"um\"\nencoding: raw\nendian: big\ndata file: scan.raw\n");
  test::writeText(dir.file("scan.raw"), toBytes(v, /*bigEndian=*/true));
  auto src = io::openNrrd(dir.file("scan.nhdr"));
  const auto& info = src->info();
  EXPECT_DOUBLE_EQ(info.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(info.spacing[1], 0.25);
  EXPECT_DOUBLE_EQ(info.spacing[2], 2.0);
  EXPECT_DOUBLE_EQ(info.origin[0], 1.0);
  EXPECT_DOUBLE_EQ(info.origin[1], -2.0);
  EXPECT_DOUBLE_EQ(info.origin[2], 3.5);
  EXPECT_EQ(info.units, "um");
  EXPECT_EQ(readAll<std::int16_t>(*src), v);
}

TEST(NrrdReader, AttachedUInt8AndFloat) {
  test::TempDir dir;
  const auto u8 = volume<std::uint8_t>();
  test::writeText(dir.file("u8.nrrd"), header("uchar") + toBytes(u8));
  auto a = io::openNrrd(dir.file("u8.nrrd"));
  EXPECT_EQ(readAll<std::uint8_t>(*a), u8);
  const auto f = volume<float>();
  test::writeText(dir.file("f.nrrd"), header("float") + toBytes(f));
  auto b = io::openNrrd(dir.file("f.nrrd"));
  EXPECT_EQ(b->info().type, io::VoxelType::Float32);
  EXPECT_EQ(readAll<float>(*b), f);
}

TEST(NrrdReader, FourDimensionsWithOneSample) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("scan.nrrd"),
                  "NRRD0004\ntype: uint16\ndimension: 4\nsizes: 1 13 7 5\nspacings: nan 0.5 0.25 2\n"
                  "encoding: raw\nendian: little\n\n" + toBytes(v));
  auto src = io::openNrrd(dir.file("scan.nrrd"));
  EXPECT_EQ(src->info().dims[0], NX);
  EXPECT_DOUBLE_EQ(src->info().spacing[0], 0.5);
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(NrrdReader, GzipAttachedRestartsAtZeroSlice) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("scan.nrrd"), header("ushort", "", "", "gzip") + deflateBytes(toBytes(v), 31));
  auto src = io::openNrrd(dir.file("scan.nrrd"));
  std::vector<std::uint16_t> partial(static_cast<std::size_t>(src->info().sliceVoxels() * 3));
  src->readSlices(0, 3, partial.data());
  EXPECT_TRUE(std::equal(partial.begin(), partial.end(), v.begin()));
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(NrrdReader, GzipDetachedWithByteSkip) {
  test::TempDir dir;
  const auto v = volume<std::int16_t>();
  test::writeText(dir.file("scan.nhdr"), header("int16", "byte skip: 4\ndata file: scan.raw.gz", "", "gz"));
  test::writeText(dir.file("scan.raw.gz"), deflateBytes("skip" + toBytes(v), 31));
  auto src = io::openNrrd(dir.file("scan.nhdr"));
  EXPECT_EQ(readAll<std::int16_t>(*src), v);
}

TEST(NrrdReader, RawByteSkipMinusOneAndLineSkip) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("a.nhdr"), header("ushort", "byte skip: -1\ndata file: a.raw"));
  test::writeText(dir.file("a.raw"), "preamble of unknown length" + toBytes(v));
  auto a = io::openNrrd(dir.file("a.nhdr"));
  EXPECT_EQ(readAll<std::uint16_t>(*a), v);
  test::writeText(dir.file("b.nhdr"), header("ushort", "line skip: 2\nbyte skip: 3\ndata file: b.raw"));
  test::writeText(dir.file("b.raw"), "line one\nline two\nxyz" + toBytes(v));
  auto b = io::openNrrd(dir.file("b.nhdr"));
  EXPECT_EQ(readAll<std::uint16_t>(*b), v);
}

TEST(NrrdReader, ListOfSliceFilesAndPattern) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  const std::string bytes = toBytes(v);
  const std::size_t slice = bytes.size() / NZ;
  std::string list;
  for (int z = 0; z < NZ; ++z) {
    const std::string name = "slice" + std::to_string(z) + ".raw";
    test::writeText(dir.file(name), bytes.substr(z * slice, slice));
    list += name + "\n";
  }
  test::writeText(dir.file("list.nhdr"), header("ushort", "data file: LIST\n" + list));
  auto a = io::openNrrd(dir.file("list.nhdr"));
  EXPECT_EQ(readAll<std::uint16_t>(*a), v);
  test::writeText(dir.file("pattern.nhdr"), header("ushort", "data file: slice%d.raw 0 4 1 2"));
  auto b = io::openNrrd(dir.file("pattern.nhdr"));
  EXPECT_EQ(readAll<std::uint16_t>(*b), v);
}

TEST(NrrdReader, WrongMagic) {
  test::TempDir dir;
  test::writeText(dir.file("scan.nrrd"), "NRRX0004\ntype: uchar\n");
  expectInputError([&] { openAndRead(dir.file("scan.nrrd")); }, "scan.nrrd", "wrong magic");
  test::writeText(dir.file("bin.nrrd"), std::string("\0\1\2\3", 4));
  expectInputError([&] { openAndRead(dir.file("bin.nrrd")); }, "bin.nrrd", "wrong magic");
}

TEST(NrrdReader, UnsupportedTypeAndEncoding) {
  test::TempDir dir;
  test::writeText(dir.file("t.nrrd"), header("double"));
  expectInputError([&] { openAndRead(dir.file("t.nrrd")); }, "t.nrrd", "unsupported type");
  test::writeText(dir.file("e.nrrd"), header("uchar", "", "", "ascii"));
  expectInputError([&] { openAndRead(dir.file("e.nrrd")); }, "e.nrrd", "unsupported encoding");
  test::writeText(dir.file("b.nrrd"), header("uchar", "", "", "bzip2"));
  expectInputError([&] { openAndRead(dir.file("b.nrrd")); }, "b.nrrd", "unsupported encoding");
}

TEST(NrrdReader, MissingEndianForMultiByteType) {
  test::TempDir dir;
  test::writeText(dir.file("scan.nrrd"), "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n12345678");
  expectInputError([&] { openAndRead(dir.file("scan.nrrd")); }, "scan.nrrd", "endian");
}

TEST(NrrdReader, TruncatedRaw) {
  test::TempDir dir;
  test::writeText(dir.file("scan.nrrd"), header("ushort") + toBytes(volume<std::uint16_t>()).substr(7));
  expectInputError([&] { openAndRead(dir.file("scan.nrrd")); }, "scan.nrrd", "truncated");
}

TEST(NrrdReader, RawLongerThanHeaderSays) {
  test::TempDir dir;
  test::writeText(dir.file("scan.nhdr"), header("ushort", "data file: scan.raw"));
  test::writeText(dir.file("scan.raw"), toBytes(volume<std::uint16_t>()) + "x");
  expectInputError([&] { openAndRead(dir.file("scan.nhdr")); }, "scan.raw", "disagree");
}

TEST(NrrdReader, GzipShortAndLong) {
  test::TempDir dir;
  const std::string raw = toBytes(volume<std::uint16_t>());
  test::writeText(dir.file("short.nrrd"), header("ushort", "", "", "gzip") + deflateBytes(raw.substr(10), 31));
  expectInputError([&] { openAndRead(dir.file("short.nrrd")); }, "short.nrrd", "truncated");
  const std::string gz = deflateBytes(raw, 31);
  test::writeText(dir.file("cut.nrrd"), header("ushort", "", "", "gzip") + gz.substr(0, gz.size() - 20));
  expectInputError([&] { openAndRead(dir.file("cut.nrrd")); }, "cut.nrrd", "truncated");
  test::writeText(dir.file("long.nrrd"), header("ushort", "", "", "gzip") + deflateBytes(raw + "more", 31));
  expectInputError([&] { openAndRead(dir.file("long.nrrd")); }, "long.nrrd", "disagree");
}

TEST(NrrdReader, CorruptGzipStream) {
  test::TempDir dir;
  std::string gz = deflateBytes(toBytes(volume<std::uint16_t>()), 31);
  for (std::size_t i = 12; i < gz.size(); i += 3) gz[i] = static_cast<char>(gz[i] ^ 0x5a);
  test::writeText(dir.file("scan.nhdr"), header("ushort", "data file: scan.raw.gz", "", "gzip"));
  test::writeText(dir.file("scan.raw.gz"), gz);
  expectInputError([&] { openAndRead(dir.file("scan.nhdr")); }, "scan.raw.gz", "corrupt");
}

TEST(NrrdReader, ImpossibleDims) {
  test::TempDir dir;
  test::writeText(dir.file("scan.raw"), "");
  for (const char* sizes : {"13 0 5", "13 7 -5", "4000000000 4000000000 4000000000", "2000000000 2000000000 2000000000"}) {
    test::writeText(dir.file("scan.nhdr"), header("uchar", "data file: scan.raw", sizes));
    expectInputError([&] { openAndRead(dir.file("scan.nhdr")); }, "scan.nhdr", "dimensions");
  }
  test::writeText(dir.file("scan.nhdr"), header("uchar", "data file: scan.raw", "13 seven 5"));
  expectInputError([&] { openAndRead(dir.file("scan.nhdr")); }, "scan.nhdr", "sizes");
}

TEST(NrrdReader, MissingDataFile) {
  test::TempDir dir;
  test::writeText(dir.file("scan.nhdr"), header("uchar", "data file: gone.raw"));
  expectInputError([&] { openAndRead(dir.file("scan.nhdr")); }, "gone.raw", "cannot open");
  expectInputError([&] { openAndRead(dir.file("absent.nrrd")); }, "absent.nrrd", "cannot open");
}
