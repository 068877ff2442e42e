// `ctvdb convert` picks the format by OUT's extension and refuses the ones it does not write;
// each export reads back, in independent tools, to the voxels and spacing of the scan (cropped and
// downsampled where asked): MetaImage in VTK, NRRD in teem's unu, TIFF in tifffile. Pore labels
// (`pores --labels`) equal the pore_id grid of the .vdb. `info --json` carries "source", with
// personal fields only under --show-personal. Every tool is in .ci/packages: a missing one fails.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <vector>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

constexpr int kX = 21, kY = 13, kZ = 9;

std::string makeScan(const TempDir& dir) {
  std::vector<std::uint16_t> v(kX * kY * kZ);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>((i * 2654435761u) % 60000);
  const std::string path = dir.file("part_21x13x9_uint16.raw");
  writeBytes(path, v.data(), v.size() * 2);
  return path;
}

int python(const TempDir& dir, const std::string& script) {
  writeText(dir.file("check.py"), script);
  return std::system(("/usr/bin/python3 " + dir.file("check.py") + " > " + dir.file("check.log") + " 2>&1").c_str());
}

// numpy's reference: the raw cropped to [2..18] x [1..12] x [0..8] and block-averaged by 2.
const char* kReference =
    "import numpy as np\n"
    "def reference(raw):\n"
    "    a = np.fromfile(raw, '<u2').reshape(9, 13, 21)[0:9, 1:13, 2:19].astype(np.int64)\n"
    "    shape = [(s + 1) // 2 for s in a.shape]\n"
    "    s = np.zeros(shape, np.int64); c = np.zeros(shape, np.int64)\n"
    "    for dz in (0, 1):\n"
    "        for dy in (0, 1):\n"
    "            for dx in (0, 1):\n"
    "                p = a[dz::2, dy::2, dx::2]; sl = tuple(slice(0, n) for n in p.shape)\n"
    "                s[sl] += p; c[sl] += 1\n"
    "    return ((2 * s + c) // (2 * c)).astype(np.uint16)\n";

const std::string kCrop = " --spacing 0.5 0.25 2 --crop 2 1 0 18 12 8 --downsample 2 ";

}  // namespace

TEST(ExportFormats, UnknownExtensionIsRefusedBeforeReading) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  const RunResult r = runCtvdb("convert " + scan + " " + tmp.file("out.xyz"));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("error: " + tmp.file("out.xyz") + ": ctvdb does not write .xyz files"), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(tmp.file("out.xyz")));
}

TEST(ExportFormats, MetaImageReadByVtk) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  for (const char* name : {"out.mha", "out.mhd"}) {
    const RunResult r = runCtvdb("convert " + scan + kCrop + tmp.file(name));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(python(tmp, std::string(kReference) +
                              "import vtk\nfrom vtk.util.numpy_support import vtk_to_numpy\n"
                              "r = vtk.vtkMetaImageReader(); r.SetFileName('" + tmp.file(name) + "'); r.Update()\n"
                              "o = r.GetOutput(); ref = reference('" + scan + "')\n"
                              "assert o.GetDimensions() == (9, 6, 5), o.GetDimensions()\n"
                              "assert o.GetSpacing() == (1.0, 0.5, 4.0), o.GetSpacing()\n"
                              "assert (vtk_to_numpy(o.GetPointData().GetScalars()).reshape(5, 6, 9) == ref).all()\n"),
              0)
        << name << ": " << readText(tmp.file("check.log"));
  }
}

TEST(ExportFormats, NrrdReadByTeemUnu) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  ASSERT_EQ(runCtvdb("convert " + scan + kCrop + tmp.file("out.nrrd")).exitCode, 0);
  ASSERT_EQ(std::system(("teem-unu save -i " + tmp.file("out.nrrd") + " -f nrrd -e raw -o " + tmp.file("unu.nhdr") +
                         " > /dev/null 2>&1").c_str()),
            0);
  const std::string head = readText(tmp.file("unu.nhdr"));
  EXPECT_NE(head.find("sizes: 9 6 5"), std::string::npos) << head;
  EXPECT_NE(head.find("(1,0,0) (0,0.5,0) (0,0,4)"), std::string::npos) << head;
  EXPECT_EQ(python(tmp, std::string(kReference) + "import glob\nraw = [f for f in glob.glob('" + tmp.path() +
                            "/unu.raw*')][0]\nassert (np.fromfile(raw, '<u2').reshape(5, 6, 9) == reference('" + scan +
                            "')).all()\n"),
            0)
      << readText(tmp.file("check.log"));
}

TEST(ExportFormats, TiffFileAndFolderReadByTifffile) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  ASSERT_EQ(runCtvdb("convert " + scan + kCrop + tmp.file("out.tif")).exitCode, 0);
  const RunResult folder = runCtvdb("convert " + scan + kCrop + tmp.file("slices") + "/");
  ASSERT_EQ(folder.exitCode, 0) << folder.err;
  EXPECT_EQ(python(tmp, std::string(kReference) +
                            "import tifffile, glob\nref = reference('" + scan + "')\n"
                            "with tifffile.TiffFile('" + tmp.file("out.tif") + "') as t:\n"
                            "    a = t.asarray(); p = t.pages[0]\n"
                            "    assert t.imagej_metadata['spacing'] == 4.0, t.imagej_metadata\n"
                            "    x = p.tags['XResolution'].value; assert abs(x[0] / x[1] - 1.0) < 1e-6, x\n"
                            "    y = p.tags['YResolution'].value; assert abs(y[0] / y[1] - 2.0) < 1e-6, y\n"
                            "assert a.dtype == np.uint16 and (a == ref).all(), a.shape\n"
                            "files = sorted(glob.glob('" + tmp.file("slices") + "/*.tif'))\n"
                            "assert len(files) == 5\n"
                            "assert (np.stack([tifffile.imread(f) for f in files]) == ref).all()\n"),
            0)
      << readText(tmp.file("check.log"));
  // And ctvdb reads its own TIFF back with the spacing.
  const auto j = nlohmann::json::parse(runCtvdb("info --json " + tmp.file("out.tif")).out);
  EXPECT_EQ(j["dims"], nlohmann::json({9, 6, 5}));
  EXPECT_EQ(j["spacing"], nlohmann::json({1.0, 0.5, 4.0}));
}

TEST(ExportFormats, SpacingOnATiffStackShowsInInfo) {
  TempDir tmp;
  const std::string scan = makeScan(tmp);
  ASSERT_EQ(runCtvdb("convert " + scan + " " + tmp.file("plain.tif")).exitCode, 0);
  const auto j = nlohmann::json::parse(runCtvdb("info --json " + tmp.file("plain.tif") + " --spacing 0.1 0.2 0.3").out);
  EXPECT_EQ(j["spacing"], nlohmann::json({0.1, 0.2, 0.3}));
  const auto o = nlohmann::json::parse(runCtvdb("info --json " + tmp.file("plain.tif") + " --origin 5 6 7").out);
  EXPECT_EQ(o["origin"], nlohmann::json({5.0, 6.0, 7.0}));
}

TEST(ExportFormats, PoreLabelsEqualThePoreIdGrid) {
  TempDir tmp;
  ASSERT_EQ(runCtvdb("phantom " + tmp.file("p.mhd") + " --dims 64 64 64 --seed 2").exitCode, 0);
  const RunResult r = runCtvdb("pores --no-cache " + tmp.file("p.mhd") + " --vdb " + tmp.file("p.vdb") + " --labels " +
                               tmp.file("labels.nrrd"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_EQ(runCtvdb("pores --no-cache " + tmp.file("p.mhd") + " --labels " + tmp.file("labels.mha")).exitCode, 0);
  EXPECT_EQ(python(tmp, "import numpy as np, pyopenvdb as vdb, vtk\n"
                        "from vtk.util.numpy_support import vtk_to_numpy\n"
                        "g = [x for x in vdb.readAllGridMetadata('" + tmp.file("p.vdb") + "') if x.name == 'pore_id'][0]\n"
                        "g = vdb.read('" + tmp.file("p.vdb") + "', 'pore_id')\n"
                        "ref = np.zeros((64, 64, 64), np.float32); g.copyToArray(ref, ijk=(0, 0, 0))\n"
                        "ref = ref.transpose(2, 1, 0)\n"
                        "assert ref.max() >= 2, 'fewer than two pores in the phantom'\n"
                        "head = open('" + tmp.file("labels.nrrd") + "', 'rb').read()\n"
                        "body = head[head.index(b'\\n\\n') + 2:]\n"
                        "assert b'type: uint16' in head\n"
                        "lab = np.frombuffer(body, '<u2').reshape(64, 64, 64)\n"
                        "assert (lab == ref).all()\n"
                        "r = vtk.vtkMetaImageReader(); r.SetFileName('" + tmp.file("labels.mha") + "'); r.Update()\n"
                        "m = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(64, 64, 64)\n"
                        "assert (m == ref).all()\n"),
            0)
      << readText(tmp.file("check.log"));
  const RunResult bad = runCtvdb("pores --no-cache " + tmp.file("p.mhd") + " --labels " + tmp.file("labels.png"));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("error: " + tmp.file("labels.png") + ": label images are written as .mha or .nrrd"), std::string::npos)
      << bad.err;
}

TEST(ExportFormats, SourceMetadataAndPersonalFields) {
  TempDir tmp;
  ASSERT_EQ(std::system(("/usr/bin/python3 " CTVDB_SOURCE_DIR "/tests/io/tools/make_format_samples.py dicom_ct " +
                         tmp.path() + " > /dev/null 2>&1").c_str()),
            0);
  const auto j = nlohmann::json::parse(runCtvdb("info --json --no-cache " + tmp.file("dicom_ct")).out);
  EXPECT_EQ(j["source"]["voltage_kv"], "160");
  EXPECT_EQ(j["source"]["date"], "20240102");
  EXPECT_FALSE(j["source"].contains("patient_name"));
  EXPECT_EQ(j["source"]["hidden_personal_fields"][0], "patient_name");
  const auto p = nlohmann::json::parse(runCtvdb("info --json --no-cache --show-personal " + tmp.file("dicom_ct")).out);
  EXPECT_EQ(p["source"]["patient_name"], "Casting^Part 7");
  ASSERT_EQ(runCtvdb("convert --no-cache " + tmp.file("dicom_ct") + " " + tmp.file("ct.vdb")).exitCode, 0);
  const auto v = nlohmann::json::parse(runCtvdb("info --json --no-cache " + tmp.file("ct.vdb")).out);
  EXPECT_EQ(v["source"]["voltage_kv"], "160");
  EXPECT_FALSE(v["source"].contains("patient_name"));
}
