// `ctvdb pores`: the CSV, JSON and .vdb outputs on a phantom, the derived thresholds in the log,
// identical output for 1 and 2 threads, option errors and failed writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

// A small phantom (64^3, the minimum of 12 pores) in `dir`.
std::string makePhantom(const TempDir& dir) {
  const std::string mhd = dir.file("casting.mhd");
  const RunResult r = runCtvdb("phantom " + mhd + " --dims 64 64 64 --seed 2");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return mhd;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  for (auto& l : split(text, '\n'))
    if (!l.empty()) out.push_back(l);
  return out;
}

const char* kPythonCheck = R"PY(
import sys
import pyopenvdb as vdb
path, rows, voxel = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
grids, meta = vdb.readAll(path)
by = {g.name: g for g in grids}
for name, kind in (("pore_id", vdb.FloatGrid), ("feature_size", vdb.FloatGrid), ("pores", vdb.BoolGrid)):
    assert name in by, "missing grid " + name
    g = by[name]
    assert isinstance(g, kind), name + " is " + type(g).__name__
    vs = g.transform.voxelSize()
    assert all(abs(v - voxel) < 1e-9 for v in vs), name + " voxel size " + str(vs)
    assert "ctvdb_version" in g.metadata, name + " has no ctvdb_version"
ids = set()
for item in by["pore_id"].citerOnValues():
    if item.value != 0:
        ids.add(item.value)
assert len(ids) == rows, "pore ids %d, CSV rows %d" % (len(ids), rows)
assert ids == set(float(i) for i in range(1, rows + 1)), "ids not 1..N"
active = by["pores"].activeVoxelCount()
assert active == by["pore_id"].activeVoxelCount(), "pores mask and pore_id differ"
print("ok", len(ids), active)
)PY";

}  // namespace

TEST(PoresCommand, WritesCsvJsonAndVdb) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string vdb = tmp.file("p.vdb"), csv = tmp.file("p.csv"), json = tmp.file("p.json");
  const RunResult r = runCtvdb("pores " + scan + " --vdb " + vdb + " --csv " + csv + " --json " + json);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("derived:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("using:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pore threshold"), std::string::npos) << r.err;

  const auto rows = lines(readText(csv));
  ASSERT_GE(rows.size(), 2u) << "no pores found";
  const auto header = split(rows[0], ',');
  for (const char* column :
       {"id", "voxels", "volume", "equivalent_diameter", "centroid_x", "centroid_y", "centroid_z", "surface_area",
        "sphericity", "compactness", "feret_max", "feret_min", "major_length", "middle_length", "minor_length", "axis_x",
        "axis_y", "axis_z", "elongation", "flatness", "projected_size_x", "projected_size_y", "projected_size_z",
        "density_mean", "density_std", "local_material_level", "cnr", "significance", "probability", "open_to_surface",
        "distance_to_surface"})
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  EXPECT_EQ(header[0], "id");
  const std::size_t n = rows.size() - 1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto cells = split(rows[i], ',');
    ASSERT_EQ(cells.size(), header.size()) << rows[i];
    EXPECT_EQ(std::stoi(cells[0]), static_cast<int>(i));
    EXPECT_GT(std::stod(cells[1]), 0.0);
  }

  const nlohmann::json j = nlohmann::json::parse(readText(json));
  ASSERT_TRUE(j.contains("pores"));
  ASSERT_EQ(j["pores"].size(), n);
  ASSERT_TRUE(j.contains("settings"));
  for (const char* key : {"class_thresholds", "min_pore_voxels", "max_pore_voxels", "connectivity", "explanation"})
    EXPECT_TRUE(j["settings"].contains(key)) << key;
  EXPECT_EQ(j["settings"]["connectivity"], 6);
  EXPECT_TRUE(j.contains("ctvdb_version"));
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(j["pores"][i]["id"], static_cast<int>(i) + 1);
    EXPECT_EQ(j["pores"][i]["voxels"].get<long long>(), std::stoll(split(rows[i + 1], ',')[1]));
  }
  const auto bytes = readBytes(vdb);
  ASSERT_GT(bytes.size(), 8u);
}

TEST(PoresCommand, VdbGridsReadByPyopenvdb) {
  if (std::system("/usr/bin/python3 -c 'import pyopenvdb' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import pyopenvdb (Debian python3-openvdb)";
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string vdb = tmp.file("p.vdb"), csv = tmp.file("p.csv");
  const RunResult r = runCtvdb("pores " + scan + " --vdb " + vdb + " --csv " + csv);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::size_t rows = lines(readText(csv)).size() - 1;
  ASSERT_GT(rows, 0u);
  const std::string script = tmp.file("check.py");
  writeText(script, kPythonCheck);
  const std::string out = tmp.file("py.txt");
  const int rc = std::system(("/usr/bin/python3 " + script + " " + vdb + " " + std::to_string(rows) + " 1.0 > " + out +
                              " 2>&1")
                                 .c_str());
  EXPECT_EQ(rc, 0) << readText(out);
}

// Byte-identical pores (.vdb, CSV, JSON) and feature-size histogram (CSV, PNG) for 1, 2 and 16
// threads.
TEST(PoresCommand, IdenticalForOneTwoAndSixteenThreads) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  std::vector<std::vector<unsigned char>> first;
  for (int threads : {1, 2, 16}) {
    const std::string t = tmp.file("t" + std::to_string(threads));
    const RunResult r = runCtvdb("--threads " + std::to_string(threads) + " pores " + scan + " --no-cache --csv " + t +
                                 ".csv --json " + t + ".json --vdb " + t + ".vdb --histogram " + t);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::vector<std::vector<unsigned char>> outputs;
    for (const char* ext : {".csv", ".json", ".vdb", "_fs.csv", "_fs.png"}) outputs.push_back(readBytes(t + ext));
    if (threads == 1) {
      first = outputs;
      EXPECT_GE(lines(readText(t + ".csv")).size(), 2u);
    } else {
      for (std::size_t i = 0; i < outputs.size(); ++i) EXPECT_TRUE(outputs[i] == first[i]) << threads << " threads, output " << i;
    }
  }
}

TEST(PoresCommand, HugeMinimumGivesNoPores) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string csv = tmp.file("p.csv"), json = tmp.file("p.json");
  const RunResult r = runCtvdb("pores " + scan + " --min-pore-voxels 1000000 --max-pore-voxels 2000000 --csv " + csv +
                               " --json " + json);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = lines(readText(csv));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(split(rows[0], ',')[0], "id");
  const auto j = nlohmann::json::parse(readText(json));
  EXPECT_EQ(j["pores"].size(), 0u);
  EXPECT_EQ(j["settings"]["min_pore_voxels"], 1000000);
  EXPECT_NE(r.err.find("min pore voxels 1000000"), std::string::npos) << r.err;
}

// --min-pore-voxels alone, above the derived maximum (10240 here): still 0 pores, not an error.
TEST(PoresCommand, MinimumAboveTheDerivedMaximumGivesNoPores) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string csv = tmp.file("p.csv");
  const RunResult r = runCtvdb("pores " + scan + " --min-pore-voxels 1000000 --csv " + csv);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(lines(readText(csv)).size(), 1u);
}

TEST(PoresCommand, BadOptionsFail) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string csv = tmp.file("p.csv");
  expectBadInput(runCtvdb("pores " + scan + " --connectivity 7 --csv " + csv), "--connectivity: ");
  expectBadInput(runCtvdb("pores " + scan), "pores: give at least one of");  // no outputs
  expectBadInput(runCtvdb("pores " + scan + " --min-pore-voxels 0 --csv " + csv), "--min-pore-voxels: ");
  expectBadInput(runCtvdb("pores " + scan + " --max-pore-voxels -5 --csv " + csv), "--max-pore-voxels: ");
  expectBadInput(runCtvdb("pores " + tmp.file("missing.mhd") + " --csv " + csv), tmp.file("missing.mhd"));
  EXPECT_FALSE(fileExists(csv));
  // 26 is accepted.
  const RunResult ok = runCtvdb("pores " + scan + " --connectivity 26 --csv " + csv);
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_NE(ok.err.find("26-connected"), std::string::npos) << ok.err;
}

TEST(PoresCommand, FailedWriteExitsNonZeroAndLeavesNoFile) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string csv = tmp.file("no_such_folder/p.csv");
  const RunResult r = runCtvdb("pores " + scan + " --csv " + csv);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_FALSE(r.err.empty());
  EXPECT_FALSE(fileExists(csv));
  EXPECT_FALSE(fileExists(tmp.file("no_such_folder")));
  // A folder that exists but cannot hold the JSON: the CSV written before it is fine, the JSON not.
  const std::string json = tmp.file("no_such_folder/p.json"), csv2 = tmp.file("ok.csv");
  const RunResult r2 = runCtvdb("pores " + scan + " --csv " + csv2 + " --json " + json);
  EXPECT_NE(r2.exitCode, 0);
  EXPECT_FALSE(fileExists(json));
}

// --regions and --distribution: the whole scan as a region has the part's porosity, an empty
// corner none; the distribution's counts add up to the pores; the JSON holds the noise model,
// the null and the cut; a broken regions file is bad input.
TEST(PoresCommand, RegionsDistributionAndSignificanceInTheJson) {
  TempDir tmp;
  const std::string scan = makePhantom(tmp);
  const std::string regions = tmp.file("regions.json"), json = tmp.file("p.json"), dist = tmp.file("d.csv");
  writeText(regions, R"({"regions": [{"name": "all", "box": [0, 0, 0, 63, 63, 63]},
                                     {"name": "corner", "box_world": [0, 0, 0, 3, 3, 3]}]})");
  const RunResult r = runCtvdb("pores " + scan + " --regions " + regions + " --json " + json + " --distribution " + dist);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("expected false pores:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("region all:"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(readText(json));
  const std::size_t n = j["pores"].size();
  ASSERT_GT(n, 0u);
  ASSERT_EQ(j["regions"].size(), 2u);
  EXPECT_EQ(j["regions"][0]["name"], "all");
  EXPECT_DOUBLE_EQ(j["regions"][0]["porosity_percent"].get<double>(), j["porosity"]["porosity_percent"].get<double>());
  EXPECT_EQ(j["regions"][0]["pore_count"].get<std::size_t>(), n);
  EXPECT_EQ(j["regions"][1]["pore_count"], 0);
  EXPECT_EQ(j["regions"][1]["porosity_percent"], 0.0);
  double volume = 0;
  for (const auto& p : j["pores"]) volume += p["volume"].get<double>();
  EXPECT_NEAR(j["porosity"]["pore_volume"].get<double>(), volume, 1e-6 * volume);
  EXPECT_NEAR(j["porosity"]["porosity_percent"].get<double>(), 100 * volume / j["porosity"]["part_volume"].get<double>(), 1e-9);
  for (const char* key : {"noise_sigma", "correlation_volume", "min_significance", "expected_false_pores", "candidates"})
    EXPECT_TRUE(j["significance"].contains(key)) << key;
  EXPECT_LE(j["significance"]["expected_false_pores"].get<double>(), 0.5 + 1e-9);
  // The empirical null itself: one significance per noise cluster (bright and surface, the 1000
  // most significant), descending.
  const auto& null = j["significance"]["noise_cluster_significances"];
  ASSERT_TRUE(null.is_array());
  EXPECT_EQ(null.size(), std::min<std::size_t>(1000, j["significance"]["noise_clusters_bright"].get<std::size_t>() +
                                                         j["significance"]["noise_clusters_surface"].get<std::size_t>()));
  for (std::size_t k = 1; k < null.size(); ++k) EXPECT_GE(null[k - 1].get<double>(), null[k].get<double>());
  for (const auto& p : j["pores"]) {
    EXPECT_GE(p["significance"].get<double>(), j["significance"]["min_significance"].get<double>());
    EXPECT_GT(p["probability"].get<double>(), 0.0);
    EXPECT_LE(p["probability"].get<double>(), 1.0);
  }
  const auto rows = lines(readText(dist));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], "diameter_min,diameter_max,count,volume,cumulative_count_fraction,cumulative_volume_fraction");
  std::size_t counted = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) counted += std::stoul(split(rows[i], ',')[2]);
  EXPECT_EQ(counted, n);
  EXPECT_EQ(split(rows.back(), ',')[5], "1.000000");

  // Bad regions: exit 2, the file named, nothing written.
  writeText(regions, R"({"regions": [{"name": "x", "box": [1, 2, 3]}]})");
  const std::string json2 = tmp.file("q.json");
  const RunResult bad = runCtvdb("pores " + scan + " --regions " + regions + " --json " + json2);
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("error: " + regions + ": region x"), std::string::npos) << bad.err;
  EXPECT_FALSE(fileExists(json2));
}
