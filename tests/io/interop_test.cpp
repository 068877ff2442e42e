// Files written by other tools (teem's unu, VTK, tifffile) read to the same voxels as the raw
// they were made from. Each test skips when its tool is not installed.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "io/open_scan.h"
#include "tests/test_support.h"

using namespace ctvdb;
using ctvdb::test::TempDir;

namespace {

constexpr int kX = 23, kY = 17, kZ = 11;

std::vector<std::uint16_t> makeVoxels() {
  std::vector<std::uint16_t> v(kX * kY * kZ);
  for (int z = 0; z < kZ; ++z)
    for (int y = 0; y < kY; ++y)
      for (int x = 0; x < kX; ++x) v[(z * kY + y) * kX + x] = static_cast<std::uint16_t>(x * 1000 + y * 37 + z * 5 + 1);
  return v;
}

bool run(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; }

void expectSameVoxels(const std::string& path, const std::vector<std::uint16_t>& ref, std::array<double, 3> spacing) {
  auto source = io::openScan(path);
  const auto& info = source->info();
  ASSERT_EQ(info.dims[0], kX);
  ASSERT_EQ(info.dims[1], kY);
  ASSERT_EQ(info.dims[2], kZ);
  ASSERT_EQ(info.type, io::VoxelType::UInt16);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(info.spacing[a], spacing[a], 1e-9) << path;
  std::vector<std::uint16_t> got(ref.size());
  for (int z = 0; z < kZ; ++z) source->readSlices(z, 1, got.data() + z * kX * kY);
  EXPECT_EQ(got, ref) << path;
}

const char* kVtkScript =
    "import sys, vtk\n"
    "r = vtk.vtkImageReader2(); r.SetFileName(sys.argv[1]); r.SetDataScalarTypeToUnsignedShort()\n"
    "r.SetDataByteOrderToLittleEndian(); r.SetDataExtent(0, 22, 0, 16, 0, 10); r.SetDataSpacing(0.5, 0.25, 2.0)\n"
    "r.SetFileDimensionality(3); r.FileLowerLeftOn(); r.Update()\n"
    "for name, comp in ((sys.argv[2], False), (sys.argv[3], True)):\n"
    "    w = vtk.vtkMetaImageWriter(); w.SetInputConnection(r.GetOutputPort()); w.SetFileName(name)\n"
    "    w.SetCompression(comp); w.Write()\n"
    "w = vtk.vtkNrrdWriter() if hasattr(vtk, 'vtkNrrdWriter') else None\n";

}  // namespace

TEST(Interop, TeemUnuNrrdRawAndGzip) {
  if (!run("teem-unu --version") && !run("teem-unu about")) GTEST_SKIP() << "teem-unu (Debian teem-apps) not installed";
  TempDir tmp;
  const auto v = makeVoxels();
  test::writeBytes(tmp.file("in.raw"), v.data(), v.size() * 2);
  for (const char* enc : {"raw", "gzip"}) {
    const std::string out = tmp.file(std::string("unu_") + enc + ".nrrd");
    ASSERT_TRUE(run("teem-unu make -i " + tmp.file("in.raw") + " -t ushort -s 23 17 11 -sp 0.5 0.25 2 -en little -e " +
                    enc + " -o " + out));
    expectSameVoxels(out, v, {0.5, 0.25, 2.0});
  }
  // A detached header.
  // Relative names, as unu writes "data file" relative to the header.
  ASSERT_TRUE(run("cd " + tmp.path() + " && teem-unu make -i in.raw -t ushort -s 23 17 11 -sp 0.5 0.25 2 -en little -h -o detached.nhdr"));
  expectSameVoxels(tmp.file("detached.nhdr"), v, {0.5, 0.25, 2.0});
}

TEST(Interop, VtkMetaImageWriterPlainAndCompressed) {
  if (!run("/usr/bin/python3 -c 'import vtk'")) GTEST_SKIP() << "VTK's Python module (python3-vtk9) not installed";
  TempDir tmp;
  const auto v = makeVoxels();
  test::writeBytes(tmp.file("in.raw"), v.data(), v.size() * 2);
  test::writeText(tmp.file("w.py"), kVtkScript);
  ASSERT_TRUE(run("/usr/bin/python3 " + tmp.file("w.py") + " " + tmp.file("in.raw") + " " + tmp.file("vtk.mhd") + " " +
                  tmp.file("vtkz.mha")));
  expectSameVoxels(tmp.file("vtk.mhd"), v, {0.5, 0.25, 2.0});
  expectSameVoxels(tmp.file("vtkz.mha"), v, {0.5, 0.25, 2.0});
}
