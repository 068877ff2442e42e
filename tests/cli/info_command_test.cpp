// `ctvdb info` on the real scans in ../shared/data and on generated raw files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"
#include "tests/prerequisites.h"

using namespace ctvdb::test;

namespace {
const std::string kEngine = std::string(CTVDB_SHARED_DATA) + "/engine/engine_256x256x128_uint8.raw";
const std::string kWalnut = std::string(CTVDB_SHARED_DATA) + "/walnut/walnut_128x96x114_uint16.raw";
const std::string kHead = std::string(CTVDB_SHARED_DATA) + "/headsq/headsq_64x64x93_int16.raw";

nlohmann::json infoJson(const std::string& args) {
  const RunResult r = runCtvdb("info --json " + args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return nlohmann::json::parse(r.out);
}
}  // namespace

TEST(InfoCommand, EngineJsonHasTheRequiredKeys) {
  if (!sharedDataPresent(kEngine)) GTEST_SKIP() << "no " << kEngine;
  const auto j = infoJson(kEngine);
  EXPECT_EQ(j["dims"], nlohmann::json({256, 256, 128}));
  EXPECT_EQ(j["type"], "uint8");
  EXPECT_EQ(j["spacing"], nlohmann::json({1.0, 1.0, 1.0}));
  EXPECT_EQ(j["min"], 0.0);
  EXPECT_EQ(j["max"], 255.0);
  EXPECT_EQ(j["dense_bytes"], 256 * 256 * 128);
  // The engine's air is exactly 0: those blocks are not stored.
  EXPECT_LT(j["leaves"].get<std::int64_t>(), j["blocks"].get<std::int64_t>());
  EXPECT_LE(j["leaves"].get<std::int64_t>(), j["active_leaves"].get<std::int64_t>());
  EXPECT_LT(j["memory_bytes"].get<std::int64_t>(), j["dense_bytes"].get<std::int64_t>());
  EXPECT_EQ(j["lossy"], false);
}

TEST(InfoCommand, Int16ReportsValuesAsReadAndSpacing) {
  if (!sharedDataPresent(kHead)) GTEST_SKIP() << "no " << kHead;
  const auto j = infoJson(kHead + " --spacing 3.2 3.2 1.5");
  EXPECT_EQ(j["type"], "int16");
  EXPECT_EQ(j["stored_as"], "uint16");
  EXPECT_EQ(j["spacing"], nlohmann::json({3.2, 3.2, 1.5}));
  EXPECT_GE(j["min"].get<double>(), -32768.0);
  EXPECT_LT(j["max"].get<double>(), 32768.0);
}

TEST(InfoCommand, Int16NegativeValuesSurviveTheOffset) {
  TempDir tmp;
  std::vector<std::int16_t> v(9 * 10 * 11);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::int16_t>(-32768 + static_cast<int>(i) * 61);
  const std::string path = tmp.file("neg_9x10x11_int16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  const auto j = infoJson(path);
  EXPECT_EQ(j["min"], -32768.0);
  EXPECT_EQ(j["max"], -32768.0 + (v.size() - 1) * 61.0);
}

TEST(InfoCommand, AirOptionIsReportedAsLossy) {
  if (!sharedDataPresent(kWalnut)) GTEST_SKIP() << "no " << kWalnut;
  const auto lossless = infoJson(kWalnut);
  const auto lossy = infoJson(kWalnut + " --air 5000");
  EXPECT_EQ(lossy["lossy"], true);
  EXPECT_EQ(lossy["air_below"], 5000.0);
  EXPECT_LE(lossy["leaves"].get<std::int64_t>(), lossless["leaves"].get<std::int64_t>());
  const RunResult human = runCtvdb("info " + kWalnut + " --air 5000");
  EXPECT_NE(human.out.find("LOSSY"), std::string::npos);
}

TEST(InfoCommand, HelpListsTheCommands) {
  const RunResult r = runCtvdb("--help");
  EXPECT_EQ(r.exitCode, 0);
  for (const char* c : {"info", "convert", "histogram", "phantom", "bench", "--threads"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(InfoCommand, QuantizeReportsTheErrorAndKeepsTheRange) {
  TempDir tmp;
  std::vector<float> v(17 * 9 * 8);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = -2.5f + 0.00731f * static_cast<float>(i * 37 % v.size());
  const std::string path = tmp.file("f_17x9x8_float32.raw");
  writeBytes(path, v.data(), v.size() * 4);
  const auto exact = infoJson(path);
  EXPECT_EQ(exact["stored_as"], "float");
  EXPECT_EQ(exact["quantized"], false);
  const auto q = infoJson(path + " --quantize");
  EXPECT_EQ(q["stored_as"], "uint16");
  EXPECT_EQ(q["quantized"], true);
  EXPECT_EQ(q["lossy"], true);
  const double step = (exact["max"].get<double>() - exact["min"].get<double>()) / 65535.0;
  EXPECT_NEAR(q["quantization_step"].get<double>(), step, 1e-12);
  EXPECT_GT(q["quantization_error"].get<double>(), 0.0);
  EXPECT_LE(q["quantization_error"].get<double>(), 0.5 * step * 1.0001);
  EXPECT_NEAR(q["min"].get<double>(), exact["min"].get<double>(), 1e-6);
  EXPECT_NEAR(q["max"].get<double>(), exact["max"].get<double>(), 1e-6);
  // The quantized scan converts back to a float .vdb within the error.
  ASSERT_EQ(runCtvdb("convert " + path + " --quantize --float " + tmp.file("q.vdb")).exitCode, 0);
  const auto back = infoJson(tmp.file("q.vdb"));
  EXPECT_NEAR(back["max"].get<double>(), exact["max"].get<double>(), step);
}

// The levels of detail the GL raycaster can fall back to: level 0 is the scan, each next one
// halves the dims (rounded up), down to one brick of 32^3.
TEST(InfoCommand, PrintsTheLevelsOfDetail) {
  if (!sharedDataPresent(kEngine)) GTEST_SKIP() << "no " << kEngine;
  const nlohmann::json j = infoJson(kEngine);
  ASSERT_TRUE(j.contains("levels"));
  const auto& l = j["levels"];
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0]["dims"], nlohmann::json({256, 256, 128}));
  EXPECT_EQ(l[0]["bricks_32"], 8 * 8 * 4);
  EXPECT_EQ(l[1]["dims"], nlohmann::json({128, 128, 64}));
  EXPECT_EQ(l[3]["dims"], nlohmann::json({32, 32, 16}));
  EXPECT_EQ(l[3]["bricks_32"], 1);
  EXPECT_EQ(l[0]["cached"], true);
}
