// Regression inputs for the header fields the fuzzers aim at (fuzz/): offsets near 2^63 in every
// reader must be input errors, not signed overflow (UBSan aborts on that in the fuzz and ASan
// builds).
#include <gtest/gtest.h>

#include <functional>

#include "io/input_error.h"
#include "io/metaimage_reader.h"
#include "io/nrrd_reader.h"
#include "io/raw_reader.h"
#include "io/vgi_reader.h"
#include "tests/test_support.h"

namespace ctvdb {
namespace {

void expectInputError(const std::function<void()>& f, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one about " << word;
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << word << ": " << e.what();
  }
}

TEST(HostileHeaders, HugeOffsetsAreInputErrors) {
  test::TempDir dir;
  test::writeText(dir.file("d.raw"), std::string(64, 'x'));
  test::writeText(dir.file("a.mhd"), "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nHeaderSize = 9223372036854775807\n"
                                     "ElementDataFile = d.raw\n");
  expectInputError([&] { io::openMetaImage(dir.file("a.mhd")); }, "header size");
  test::writeText(dir.file("a.nhdr"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n"
                                      "byte skip: 9223372036854775807\ndata file: d.raw\n\n");
  expectInputError([&] { io::openNrrd(dir.file("a.nhdr")); }, "header size");
  test::writeText(dir.file("a.vgi"), "{volume1}\n[file1]\nsize = 4 4 4\ndatatype = unsigned integer\nbitsperelement = 8\n"
                                     "SkipHeader = 9223372036854775807\nname = d.raw\n");
  expectInputError([&] { io::openVgi(dir.file("a.vgi")); }, "header size");
  io::RawOptions o;
  o.dims = std::array<std::int64_t, 3>{4, 4, 4};
  o.type = io::VoxelType::UInt8;
  o.headerBytes = 9223372036854775807;
  expectInputError([&] { io::openRaw(dir.file("d.raw"), o); }, "header size");
}

}  // namespace
}  // namespace ctvdb
