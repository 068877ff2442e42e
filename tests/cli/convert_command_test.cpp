// `ctvdb convert`: ctvdb's own .vdb reads back to the same scan; --float writes a standard
// FloatGrid that Debian's pyopenvdb opens with the same voxels.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {
std::string makeScan(const TempDir& dir) {
  std::vector<std::int16_t> v(21 * 13 * 9);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::int16_t>((i % 7 == 0) ? 0 : -1000 + int(i % 311) * 17);
  const std::string path = dir.file("part_21x13x9_int16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}
bool havePyopenvdb() { return std::system("/usr/bin/python3 -c 'import pyopenvdb' >/dev/null 2>&1") == 0; }
}  // namespace

TEST(ConvertCommand, NativeVdbKeepsInfoAndHistograms) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  ASSERT_EQ(runCtvdb("convert " + scan + " --spacing 0.5 0.5 2 " + tmp.file("a.vdb")).exitCode, 0);
  const auto a = nlohmann::json::parse(runCtvdb("info --json " + scan + " --spacing 0.5 0.5 2").out);
  const auto b = nlohmann::json::parse(runCtvdb("info --json " + tmp.file("a.vdb")).out);
  for (const char* key : {"dims", "type", "spacing", "min", "max", "leaves", "active_leaves", "dense_bytes"})
    EXPECT_EQ(a[key], b[key]) << key;
  ASSERT_EQ(runCtvdb("histogram --no-cache " + scan + " --spacing 0.5 0.5 2 --out " + tmp.file("ha")).exitCode, 0);
  ASSERT_EQ(runCtvdb("histogram --no-cache " + tmp.file("a.vdb") + " --out " + tmp.file("hb")).exitCode, 0);
  EXPECT_EQ(readText(tmp.file("ha_2d.csv")), readText(tmp.file("hb_2d.csv")));
}

TEST(ConvertCommand, FloatVdbReadsInPyopenvdbWithTheSameVoxels) {
  if (!havePyopenvdb()) GTEST_SKIP() << "Debian's python3-openvdb is not installed";
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  const RunResult r = runCtvdb("convert " + scan + " --float " + tmp.file("f.vdb"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string script = tmp.file("check.py");
  writeText(script,
            "import sys, numpy as np, pyopenvdb as vdb\n"
            "g = vdb.read(sys.argv[1], 'density')\n"
            "assert type(g).__name__ == 'FloatGrid', type(g)\n"
            "a = np.zeros((21, 13, 9), dtype=np.float32)\n"
            "g.copyToArray(a, ijk=(0, 0, 0))\n"
            "ref = np.fromfile(sys.argv[2], dtype='<i2').reshape(9, 13, 21).transpose(2, 1, 0)\n"
            "assert np.array_equal(a, ref.astype(np.float32)), 'voxels differ'\n"
            "print('ok', g['ctvdb_source_type'])\n");
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + tmp.file("f.vdb") + " " + scan + " > " + tmp.file("py.out")).c_str()), 0)
      << readText(tmp.file("py.out"));
  EXPECT_NE(readText(tmp.file("py.out")).find("ok int16"), std::string::npos);
  // The float file reads back into ctvdb too.
  const auto info = nlohmann::json::parse(runCtvdb("info --json " + tmp.file("f.vdb")).out);
  EXPECT_EQ(info["dims"], nlohmann::json({21, 13, 9}));
  EXPECT_EQ(info["min"], -1000.0 + 0.0 * 17);
}
