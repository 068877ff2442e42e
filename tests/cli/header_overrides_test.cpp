// What README promises of the headers (issue 14, promises 2, 3 and 5): a MetaImage TransformMatrix
// that flips axes is applied (each voxel keeps the world position MetaIO gives it: Offset +
// matrix x index x spacing), one that rotates is refused; a short data file is named with its
// header; --spacing, --origin and --endian replace what a header says. The flipped scan is
// checked through VTK: VTK 9.1's vtkMetaImageReader ignores TransformMatrix and so gives the
// voxels as stored, from which numpy computes where each one lies; ctvdb's export of the scan
// (identity matrix) must put the same values at the same world positions.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

constexpr int kX = 5, kY = 4, kZ = 3;

// A uint16 ramp, value = x + 10 y + 100 z, under `header` lines.
std::string writeScan(const TempDir& dir, const std::string& name, const std::string& matrix) {
  std::vector<std::uint16_t> v;
  for (int z = 0; z < kZ; ++z)
    for (int y = 0; y < kY; ++y)
      for (int x = 0; x < kX; ++x) v.push_back(static_cast<std::uint16_t>(x + 10 * y + 100 * z));
  writeBytes(dir.file(name + ".raw"), v.data(), v.size() * 2);
  writeText(dir.file(name + ".mhd"), "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementType = MET_USHORT\n"
                                     "ElementSpacing = 0.5 1 2\nOffset = 10 20 30\nTransformMatrix = " + matrix +
                                         "\nElementDataFile = " + name + ".raw\n");
  return dir.file(name + ".mhd");
}

}  // namespace

TEST(HeaderOverrides, FlippedMetaImageKeepsTheWorldPositionsVtkAndMetaIoGive) {
  TempDir tmp;
  const std::string in = writeScan(tmp, "flip", "-1 0 0 0 1 0 0 0 -1");
  const RunResult r = runCtvdb("convert --no-cache " + in + " " + tmp.file("out.mha"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  writeText(tmp.file("check.py"),
            "import numpy as np, vtk, sys\n"
            "from vtk.util.numpy_support import vtk_to_numpy\n"
            "def read(p):\n"
            "    r = vtk.vtkMetaImageReader(); r.SetFileName(p); r.Update(); im = r.GetOutput()\n"
            "    a = vtk_to_numpy(im.GetPointData().GetScalars()).reshape(3, 4, 5)\n"
            "    return a, np.array(im.GetOrigin()), np.array(im.GetSpacing())\n"
            "stored, o, s = read(sys.argv[1])\n"
            "out, oo, so = read(sys.argv[2])\n"
            "d = np.array([-1.0, 1.0, -1.0])  # the TransformMatrix diagonal\n"
            "assert (so == s).all(), so\n"
            "world = {}\n"
            "for (z, y, x), v in np.ndenumerate(stored):\n"
            "    world[tuple(np.round(o + d * s * (x, y, z), 6))] = v\n"
            "for (z, y, x), v in np.ndenumerate(out):\n"
            "    p = tuple(np.round(oo + so * (x, y, z), 6))\n"
            "    assert world[p] == v, (p, world[p], v)\n"
            "assert out[0, 0, 0] == stored[2, 0, 4], out[0, 0, 0]\n");
  const std::string cmd = "/usr/bin/python3 " + tmp.file("check.py") + " " + in + " " + tmp.file("out.mha") + " > " +
                          tmp.file("check.log") + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << readText(tmp.file("check.log"));
  const auto j = nlohmann::json::parse(runCtvdb("info --json --no-cache " + in).out);
  EXPECT_EQ(j["origin"], nlohmann::json({8.0, 20.0, 26.0}));
}

TEST(HeaderOverrides, RotatingTransformMatrixIsRefused) {
  TempDir tmp;
  const std::string in = writeScan(tmp, "turned", "0 1 0 1 0 0 0 0 1");
  const RunResult r = runCtvdb("info --no-cache " + in);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("error: " + in + ": TransformMatrix 0 1 0 1 0 0 0 0 1 permutes or rotates the axes"),
            std::string::npos)
      << r.err;
}

TEST(HeaderOverrides, ShortDataFileIsNamedWithItsHeader) {
  TempDir tmp;
  const std::string in = writeScan(tmp, "big", "1 0 0 0 1 0 0 0 1");
  std::vector<char> bytes(kX * kY * 2, 0);
  writeBytes(tmp.file("w.raw"), bytes.data(), bytes.size());
  writeText(in, readText(in).replace(readText(in).find("big.raw"), 7, "w.raw"));
  const RunResult r = runCtvdb("info --no-cache " + in);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("error: " + in + ": data file w.raw is truncated: 5x4x3 uint16 needs 120 bytes, the file has 40"),
            std::string::npos)
      << r.err;
}

TEST(HeaderOverrides, SpacingOriginAndEndianReplaceTheHeaders) {
  TempDir tmp;
  const std::string in = writeScan(tmp, "scan", "1 0 0 0 1 0 0 0 1");
  const auto plain = nlohmann::json::parse(runCtvdb("info --json --no-cache " + in).out);
  EXPECT_EQ(plain["spacing"], nlohmann::json({0.5, 1.0, 2.0}));
  EXPECT_EQ(plain["max"], 234.0);
  const auto j = nlohmann::json::parse(
      runCtvdb("info --json --no-cache " + in + " --spacing 0.1 0.2 0.3 --origin 1 2 3 --endian big").out);
  EXPECT_EQ(j["spacing"], nlohmann::json({0.1, 0.2, 0.3}));
  EXPECT_EQ(j["origin"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(j["max"], 234.0 * 256);  // 234 = 0x00EA read big-endian: 0xEA00
}
