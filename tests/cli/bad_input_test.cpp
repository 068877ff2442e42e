// Bad input gives `error: FILE: PROBLEM` on stderr and exit code 2; a failed write exit code 3.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {
void expectError(const RunResult& r, const std::string& file, const std::string& problem) {
  expectBadInput(r, file + ": ");
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
}
}  // namespace

TEST(BadInput, TruncatedRaw) {
  TempDir tmp;
  const std::string path = tmp.file("cut_16x16x16_uint16.raw");
  std::vector<char> bytes(16 * 16 * 15 * 2, 1);
  writeBytes(path, bytes.data(), bytes.size());
  expectError(runCtvdb("info " + path), path, "truncated");
}

TEST(BadInput, RawSizeDisagreesWithDims) {
  TempDir tmp;
  const std::string path = tmp.file("scan.raw");
  std::vector<char> bytes(1000, 1);
  writeBytes(path, bytes.data(), bytes.size());
  expectError(runCtvdb("info " + path + " --dims 10 10 9 --type uint8"), path, "disagree");
}

TEST(BadInput, ZeroNegativeAndOverflowingDims) {
  TempDir tmp;
  const std::string path = tmp.file("scan.raw");
  writeText(path, "abcd");
  expectError(runCtvdb("info " + path + " --dims 0 10 10 --type uint8"), path, "impossible dimensions");
  expectError(runCtvdb("info " + path + " --dims 4 -2 10 --type uint8"), path, "impossible dimensions");
  expectError(runCtvdb("info " + path + " --dims 2000000000 2000000000 2000000000 --type uint16"), path,
              "impossible dimensions");
}

TEST(BadInput, UnsupportedType) {
  TempDir tmp;
  const std::string path = tmp.file("scan.raw");
  writeText(path, "abcd");
  expectError(runCtvdb("info " + path + " --dims 2 2 1 --type int64"), path, "unsupported voxel type");
}

TEST(BadInput, MissingFile) {
  TempDir tmp;
  const std::string path = tmp.file("nowhere_8x8x8_uint8.raw");
  expectError(runCtvdb("info " + path), path, "no such file");
}

TEST(BadInput, RawWithoutDims) {
  TempDir tmp;
  const std::string path = tmp.file("scan.raw");
  writeText(path, "abcd");
  expectError(runCtvdb("info " + path), path, "--dims");
}

TEST(BadInput, NaNInAFloatScanIsRefusedWithItsPlace) {
  TempDir tmp;
  std::vector<float> v(4 * 4 * 4, 1.0f);
  v[1 + 4 * 2 + 16 * 3] = std::nanf("");
  v[60] = 1.0f / 0.0f;  // (0, 3, 3): after the NaN in scan order
  const std::string path = tmp.file("nan_4x4x4_float32.raw");
  writeBytes(path, v.data(), v.size() * 4);
  const RunResult r = runCtvdb("info " + path);
  expectError(r, path, "2 voxels are NaN or Inf");
  EXPECT_NE(r.err.find("(1, 2, 3)"), std::string::npos) << r.err;
}

TEST(BadInput, BrokenVdb) {
  TempDir tmp;
  const std::string path = tmp.file("broken.vdb");
  writeText(path, "this is not an OpenVDB file");
  expectError(runCtvdb("info " + path), path, "OpenVDB");
}

TEST(BadInput, FailedOutputLeavesNoFiles) {
  TempDir tmp;
  const std::string scan = tmp.file("s_8x8x8_uint8.raw");
  std::vector<char> bytes(512, 3);
  writeBytes(scan, bytes.data(), bytes.size());
  const RunResult r = runCtvdb("histogram " + scan + " --no-cache --out " + tmp.file("missing/dir/h"));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("error: " + tmp.file("missing/dir/h_1d.csv")), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(tmp.file("missing")));
}
