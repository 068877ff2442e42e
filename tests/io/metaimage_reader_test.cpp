#include "io/metaimage_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <type_traits>
#include <unistd.h>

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

std::string header(const std::string& dims, const std::string& type, const std::string& dataFile,
                   const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = " + type +
         "\nElementSpacing = 0.5 0.25 2\nOffset = 1 -2 3.5\nBinaryData = True\n" + extra +
         "ElementDataFile = " + dataFile + "\n";
}
const std::string kDims = std::to_string(NX) + " " + std::to_string(NY) + " " + std::to_string(NZ);

// Runs f (open and read everything) and checks that it throws an InputError naming `file` and `word`.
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
  auto src = io::openMetaImage(path);
  std::vector<unsigned char> buf(static_cast<std::size_t>(src->info().totalBytes()));
  for (std::int64_t z = 0; z < src->info().dims[2]; ++z)
    src->readSlices(z, 1, buf.data() + z * src->info().sliceBytes());
}

}  // namespace

TEST(MetaImageReader, DetachedUInt16WithGeometry) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.raw", "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"));
  test::writeText(dir.file("scan.raw"), toBytes(v));
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  const auto& info = src->info();
  EXPECT_EQ(info.dims[0], NX);
  EXPECT_EQ(info.dims[1], NY);
  EXPECT_EQ(info.dims[2], NZ);
  EXPECT_EQ(info.type, io::VoxelType::UInt16);
  EXPECT_DOUBLE_EQ(info.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(info.spacing[1], 0.25);
  EXPECT_DOUBLE_EQ(info.spacing[2], 2.0);
  EXPECT_DOUBLE_EQ(info.origin[1], -2.0);
  EXPECT_DOUBLE_EQ(info.origin[2], 3.5);
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(MetaImageReader, LocalInt16Mha) {
  test::TempDir dir;
  const auto v = volume<std::int16_t>();
  test::writeText(dir.file("scan.mha"), header(kDims, "MET_SHORT", "LOCAL") + toBytes(v));
  auto src = io::openMetaImage(dir.file("scan.mha"));
  EXPECT_EQ(src->info().type, io::VoxelType::Int16);
  EXPECT_EQ(readAll<std::int16_t>(*src), v);
}

TEST(MetaImageReader, LocalUInt8LowerCaseKeys) {
  test::TempDir dir;
  const auto v = volume<std::uint8_t>();
  test::writeText(dir.file("scan.mha"), "ndims = 3\r\ndimsize = " + kDims +
                                            "\r\nelementtype = MET_UCHAR\r\nelementdatafile = LOCAL\r\n" + toBytes(v));
  auto src = io::openMetaImage(dir.file("scan.mha"));
  EXPECT_EQ(readAll<std::uint8_t>(*src), v);
}

TEST(MetaImageReader, BigEndianFloat) {
  test::TempDir dir;
  const auto v = volume<float>();
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_FLOAT", "scan.raw", "BinaryDataByteOrderMSB = True\n"));
  test::writeText(dir.file("scan.raw"), toBytes(v, /*bigEndian=*/true));
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  EXPECT_EQ(src->info().type, io::VoxelType::Float32);
  EXPECT_EQ(readAll<float>(*src), v);
}

TEST(MetaImageReader, CompressedLocalRestartsAtZeroSlice) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  const std::string z = deflateBytes(toBytes(v));
  test::writeText(dir.file("scan.mha"), header(kDims, "MET_USHORT", "LOCAL",
                                               "CompressedData = True\nCompressedDataSize = " + std::to_string(z.size()) + "\n") + z);
  auto src = io::openMetaImage(dir.file("scan.mha"));
  std::vector<std::uint16_t> partial(static_cast<std::size_t>(src->info().sliceVoxels() * 2));
  src->readSlices(0, 2, partial.data());
  EXPECT_TRUE(std::equal(partial.begin(), partial.end(), v.begin()));
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);  // starts again at z = 0
}

TEST(MetaImageReader, CompressedDetachedGzipBigEndian) {
  test::TempDir dir;
  const auto v = volume<std::int16_t>();
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_SHORT", "scan.zraw",
                                               "CompressedData = True\nElementByteOrderMSB = True\n"));
  test::writeText(dir.file("scan.zraw"), deflateBytes(toBytes(v, true), 31));
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  EXPECT_EQ(readAll<std::int16_t>(*src), v);
}

TEST(MetaImageReader, ListOfSliceFiles) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  const std::string bytes = toBytes(v);
  const std::size_t slice = bytes.size() / NZ;
  std::string list;
  for (int z = 0; z < NZ; ++z) {
    const std::string name = "slice_" + std::to_string(z) + ".raw";
    test::writeText(dir.file(name), bytes.substr(z * slice, slice));
    list += name + "\n";
  }
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "LIST 2D") + list);
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(MetaImageReader, FileNamePattern) {
  test::TempDir dir;
  const auto v = volume<std::uint8_t>();
  const std::string bytes = toBytes(v);
  const std::size_t slice = bytes.size() / NZ;
  for (int z = 0; z < NZ; ++z) {
    char name[32];
    std::snprintf(name, sizeof name, "s%03d.raw", 10 + 2 * z);
    test::writeText(dir.file(name), bytes.substr(z * slice, slice));
  }
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_UCHAR", "s%03d.raw 10 18 2"));
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  EXPECT_EQ(readAll<std::uint8_t>(*src), v);
}

TEST(MetaImageReader, HeaderSizeMinusOneReadsTheEnd) {
  test::TempDir dir;
  const auto v = volume<std::uint16_t>();
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.raw", "HeaderSize = -1\n"));
  test::writeText(dir.file("scan.raw"), "some vendor preamble" + toBytes(v));
  auto src = io::openMetaImage(dir.file("scan.mhd"));
  EXPECT_EQ(readAll<std::uint16_t>(*src), v);
}

TEST(MetaImageReader, MoreThan2GigaVoxels) {
  test::TempDir dir;
  // 2048 x 2048 x 1025 uint8 = 4.3e9 voxels, as a sparse file.
  test::writeText(dir.file("big.mhd"), header("2048 2048 1025", "MET_UCHAR", "big.raw"));
  test::writeText(dir.file("big.raw"), "");
  ASSERT_EQ(::truncate(dir.file("big.raw").c_str(), 2048LL * 2048 * 1025), 0);
  auto src = io::openMetaImage(dir.file("big.mhd"));
  EXPECT_EQ(src->info().voxelCount(), 2048LL * 2048 * 1025);
  std::vector<std::uint8_t> slice(2048 * 2048, 7);
  src->readSlices(1024, 1, slice.data());
  EXPECT_EQ(slice.back(), 0);
}

TEST(MetaImageReader, TruncatedRaw) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.raw"));
  test::writeText(dir.file("scan.raw"), toBytes(volume<std::uint16_t>()).substr(100));
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.raw", "truncated");
}

TEST(MetaImageReader, RawLongerThanHeaderSays) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.raw"));
  test::writeText(dir.file("scan.raw"), toBytes(volume<std::uint16_t>()) + "xx");
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.raw", "disagree");
}

TEST(MetaImageReader, ImpossibleDims) {
  test::TempDir dir;
  test::writeText(dir.file("scan.raw"), "");
  for (const char* dims : {"13 0 5", "13 -7 5", "4000000000 4000000000 4000000000", "2000000000 2000000000 2000000000"}) {
    test::writeText(dir.file("scan.mhd"), header(dims, "MET_UCHAR", "scan.raw"));
    expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.mhd", "dimensions");
  }
}

TEST(MetaImageReader, BadNumberNamesTheKey) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header("13 x 5", "MET_UCHAR", "scan.raw"));
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.mhd", "DimSize");
}

TEST(MetaImageReader, UnsupportedElementType) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_DOUBLE", "scan.raw"));
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.mhd", "unsupported element type MET_DOUBLE");
}

TEST(MetaImageReader, MissingDataFile) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_UCHAR", "nowhere.raw"));
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "nowhere.raw", "cannot open");
  expectInputError([&] { openAndRead(dir.file("absent.mhd")); }, "absent.mhd", "cannot open");
}

TEST(MetaImageReader, CorruptCompressedStream) {
  test::TempDir dir;
  std::string z = deflateBytes(toBytes(volume<std::uint16_t>()));
  for (std::size_t i = 2; i < z.size(); i += 3) z[i] = static_cast<char>(z[i] ^ 0x5a);
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.zraw", "CompressedData = True\n"));
  test::writeText(dir.file("scan.zraw"), z);
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.zraw", "corrupt");
}

TEST(MetaImageReader, CompressedStreamEndsEarly) {
  test::TempDir dir;
  const std::string raw = toBytes(volume<std::uint16_t>());
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.zraw", "CompressedData = True\n"));
  test::writeText(dir.file("scan.zraw"), deflateBytes(raw.substr(0, raw.size() - 300)));  // complete but short
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.zraw", "truncated");
  const std::string z = deflateBytes(raw);
  test::writeText(dir.file("scan.zraw"), z.substr(0, z.size() / 2));  // cut off
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.zraw", "truncated");
}

TEST(MetaImageReader, CompressedStreamLongerThanHeaderSays) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.zraw", "CompressedData = True\n"));
  test::writeText(dir.file("scan.zraw"), deflateBytes(toBytes(volume<std::uint16_t>()) + "extra"));
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.zraw", "disagree");
}

TEST(MetaImageReader, CompressedDataSizeMismatch) {
  test::TempDir dir;
  const std::string z = deflateBytes(toBytes(volume<std::uint16_t>()));
  test::writeText(dir.file("scan.mhd"), header(kDims, "MET_USHORT", "scan.zraw",
                                               "CompressedData = True\nCompressedDataSize = " + std::to_string(z.size() + 9) + "\n"));
  test::writeText(dir.file("scan.zraw"), z);
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.zraw", "disagree");
}

TEST(MetaImageReader, NotAHeader) {
  test::TempDir dir;
  test::writeText(dir.file("scan.mhd"), "just some text\nwithout keys\n");
  expectInputError([&] { openAndRead(dir.file("scan.mhd")); }, "scan.mhd", "MetaImage");
}
