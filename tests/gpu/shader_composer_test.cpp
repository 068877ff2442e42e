// The shader composer's hook points (gpu/shader_composer.h) on units written for the test, the
// raycaster's recipes for every mode and feature, and, with GL: the texture units assigned at
// link, the units' C++ parts setting every uniform, and compile errors that name the unit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "gpu/gl_raycaster.h"
#include "gpu/program_cache.h"
#include "gpu/raycast_program.h"
#include "gpu/shader_composer.h"
#include "io/memory_source.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "tests/gpu/gl_test_fixture.h"
#include "tests/test_support.h"

namespace ctvdb::gpu {
namespace {

// $CTVDB_SHADERS pointed at `dir` while the object lives.
class ShaderFolder {
 public:
  explicit ShaderFolder(const std::string& dir) { setenv("CTVDB_SHADERS", dir.c_str(), 1); }
  ~ShaderFolder() { unsetenv("CTVDB_SHADERS"); }
};

// A copy of the real shaders/ in `dir`.
void copyShaders(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(shaderDirectory()))
    std::filesystem::copy_file(e.path(), dir + "/" + e.path().filename().string());
}

// Replaces the first `what` in file `path` by `with`; false when it is not there.
bool replaceIn(const std::string& path, const std::string& what, const std::string& with) {
  std::string text = test::readText(path);
  const auto at = text.find(what);
  if (at == std::string::npos) return false;
  text.replace(at, what.size(), with);
  test::writeText(path, text);
  return true;
}

// The line (1-based) of the first line of `path` holding `what`.
int lineOf(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(what) != std::string::npos) return n;
  return -1;
}

// Units for the hook tests: a template with two hooks, one of them indented, and two units.
void writeToyUnits(const test::TempDir& dir) {
  test::writeText(dir.file("version.glsl"), "#version 450 core\n");
  test::writeText(dir.file("raycast_main.frag.glsl"), "// the real template's name marks a shader folder\n");
  test::writeText(dir.file("main.glsl"),
                  "void main() {\n"            // 1
                  "  #pragma ctvdb hook setup\n"  // 2
                  "  body();\n"                 // 3
                  "  #pragma ctvdb hook post\n"   // 4
                  "}\n");                       // 5
  test::writeText(dir.file("a.glsl"),
                  "float a() { return 1.0; }\n"   // 1
                  "#pragma ctvdb section post\n"  // 2
                  "afterA();\n"                   // 3
                  "#pragma ctvdb section setup\n" // 4
                  "setupA();\n"                   // 5
                  "\n");                          // 6 (trailing blank lines are dropped)
  test::writeText(dir.file("b.glsl"),
                  "float b() { return 2.0; }\n"   // 1
                  "#pragma ctvdb section setup  // a comment may follow\n"
                  "setupB();\n");                 // 3
}

// A `#pragma ctvdb` line left in composed source (not one in a comment).
bool hasPragma(const std::string& src) {
  std::istringstream in(src);
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t") != std::string::npos && line.compare(line.find_first_not_of(" \t"), 13, "#pragma ctvdb") == 0)
      return true;
  return false;
}

ShaderRecipe toyRecipe() { return ShaderRecipe{{"X 1"}, {{"a.glsl"}, {"b.glsl"}, {"main.glsl"}}, {}}; }

TEST(ShaderComposer, FillsTheHooksInUnitOrderWithTheUnitsLines) {
  test::TempDir dir;
  writeToyUnits(dir);
  ShaderFolder folder(dir.path());
  const ComposedShader s = composeShader(toyRecipe());
  EXPECT_EQ(s.sourceNames, (std::vector<std::string>{"(version and defines)", "a.glsl", "b.glsl", "main.glsl"}));
  const std::string expected =
      "#version 450 core\n"
      "#define X 1\n"
      "// unit: a.glsl\n#line 10001 1\nfloat a() { return 1.0; }\n"
      "// unit: b.glsl\n#line 20001 2\nfloat b() { return 2.0; }\n"
      "// unit: main.glsl\n#line 30001 3\nvoid main() {\n"
      "  // a.glsl: section setup\n#line 10005 1\n  setupA();\n"
      "  // b.glsl: section setup\n#line 20003 2\n  setupB();\n"
      "#line 30003 3\n  body();\n"
      "  // a.glsl: section post\n#line 10003 1\n  afterA();\n"
      "#line 30005 3\n}\n";
  EXPECT_EQ(s.source, expected);
  EXPECT_FALSE(hasPragma(s.source));
}

TEST(ShaderComposer, RefusesSectionsWithoutAHookAndHooksPlacedTwice) {
  test::TempDir dir;
  writeToyUnits(dir);
  ShaderFolder folder(dir.path());
  test::writeText(dir.file("c.glsl"), "#pragma ctvdb section shade\nc();\n");
  ShaderRecipe r = toyRecipe();
  r.units.insert(r.units.begin(), ShaderUnitUse{"c.glsl"});
  try {
    composeShader(r);
    ADD_FAILURE() << "a section no hook takes was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "shader unit c.glsl: section shade fills no hook of this shader");
  }
  // A unit that only lends its functions: its sections are left out.
  r.units[0].fillsHooks = false;
  EXPECT_EQ(composeShader(r).source.find("c();"), std::string::npos);
  EXPECT_NE(composeShader(r).source.find("// unit: c.glsl"), std::string::npos);

  test::writeText(dir.file("main.glsl"), "#pragma ctvdb hook post\n#pragma ctvdb hook post\n");
  EXPECT_THROW(composeShader(toyRecipe()), std::runtime_error);
  test::writeText(dir.file("main.glsl"), "#pragma ctvdb hok post\n");
  try {
    composeShader(toyRecipe());
    ADD_FAILURE() << "a malformed pragma was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shader unit main.glsl:1: expected `#pragma ctvdb hook NAME`"), std::string::npos)
        << e.what();
  }
}

TEST(ShaderComposer, NamesTheUnitsInACompilerLog) {
  const std::vector<std::string> names = {"(version and defines)", "a.glsl", "b.glsl"};
  EXPECT_EQ(nameUnitsInLog("2:20012(5): error: syntax error\n", names), "b.glsl:12(5): error: syntax error\n");
  // Mesa reports some errors in source string 0; the line still tells the unit.
  EXPECT_EQ(nameUnitsInLog("0:10008(9): error: no function with name 'f'\n", names),
            "a.glsl:8(9): error: no function with name 'f'\n");
  EXPECT_EQ(nameUnitsInLog("0:3(1): error: x\n", names), "(version and defines):3(1): error: x\n");
  EXPECT_EQ(nameUnitsInLog("1(10007) : error C0000: y\n", names), "a.glsl:7 : error C0000: y\n");
  EXPECT_EQ(nameUnitsInLog("warning: z\n", names), "warning: z\n");
}

// Every mode with every feature: the frames the raycaster can be asked for.
std::vector<render::RenderParams> everyCombination() {
  std::vector<render::RenderParams> all;
  for (const auto& m : render::renderModes())
    for (int features = 0; features < 32; ++features) {
      render::RenderParams p;
      p.mode = m.mode;
      p.skipping = features & 1;
      p.jitter = features & 2;
      p.clip.enabled = features & 4;
      p.clip.max = {10, 10, 10};
      p.preintegrated = features & 8;
      p.gradient = features & 16 ? render::GradientOperator::Sobel : render::GradientOperator::Central;
      all.push_back(p);
    }
  return all;
}

TEST(RaycastRecipes, EveryModeAndFeatureComposesWithItsHooksFilled) {
  std::set<std::string> keys;
  for (const auto& p : everyCombination()) {
    const std::string what = std::string(render::toString(p.mode)) + " " + raycastFragmentRecipe(p).key();
    const ShaderRecipe r = raycastFragmentRecipe(p);
    const std::string src = composeShader(r).source;
    keys.insert(r.key());
    EXPECT_FALSE(hasPragma(src)) << what;
    EXPECT_EQ(src.find("layout(binding"), std::string::npos) << what << ": a hand-numbered texture unit";
    EXPECT_EQ(r.units.back().file, "raycast_main.frag.glsl");
    EXPECT_EQ(std::set<std::string>(r.samplers.begin(), r.samplers.end()).size(), r.samplers.size()) << what;
    const render::RenderModeInfo& m = render::modeInfo(p.mode);
    const bool iso = m.classification == render::Classification::IsoSurface;
    // Each sample is classified; lit where the mode is shaded (iso after the loop), modulated
    // where it is gm-modulated; composited but for iso.
    EXPECT_NE(src.find(": section classify"), std::string::npos) << what;
    EXPECT_EQ(src.find("shade_phong.glsl: section shade") != std::string::npos, m.shaded && !iso) << what;
    EXPECT_EQ(src.find("gm_modulation.glsl: section shade") != std::string::npos, m.gmModulated) << what;
    EXPECT_EQ(src.find(": section composite") != std::string::npos, !iso) << what;
    EXPECT_EQ(src.find("iso_refine.glsl: section post") != std::string::npos, iso) << what;
    EXPECT_EQ(src.find("clip_box.glsl: section layer_normal") != std::string::npos, p.clip.enabled && m.shaded) << what;
    EXPECT_EQ(src.find("occupancy_skip.glsl: section sample") != std::string::npos, p.skipping) << what;
    EXPECT_EQ(src.find("jitter.glsl: section setup") != std::string::npos, p.jitter) << what;
    EXPECT_EQ(src.find("classify_preint.glsl: section composite") != std::string::npos, p.preintegrated && m.preintegrable)
        << what;
  }
  EXPECT_GT(keys.size(), 100u);  // the features and modes make distinct programs
}

using ShaderGlTest = GlContextTest;

// A small part: a block of material with a soft edge, LH pairs and size bins made up for it.
struct Scene {
  sparse::Volume volume;
  sparse::LeafStats stats;
  LhPairVolume lh;
  SizeBinVolume bins;
};

Scene makeScene() {
  io::ScanInfo info;
  info.dims = {40, 36, 30};
  info.type = io::VoxelType::UInt16;
  std::vector<std::uint16_t> v(static_cast<std::size_t>(info.voxelCount()));
  Scene s{sparse::Volume{}, {}, {info.dims, {}}, {info.dims, {}}};
  for (int z = 0; z < 30; ++z)
    for (int y = 0; y < 36; ++y)
      for (int x = 0; x < 40; ++x) {
        const double d = std::max({8.0 - x, x - 31.0, 8.0 - y, y - 27.0, 6.0 - z, z - 23.0});
        const auto value = static_cast<std::uint16_t>(1000.0 + 30000.0 * (0.5 - 0.5 * std::tanh(d / 1.5)));
        v[(static_cast<std::size_t>(z) * 36 + y) * 40 + x] = value;
        s.lh.values.push_back(float(value) * 0.9f);
        s.lh.values.push_back(float(value));
        s.bins.bins.push_back(static_cast<std::uint8_t>(d < -3 && (x + y + z) % 7 == 0 ? 20 : 0));
      }
  io::MemorySource<std::uint16_t> source(info, std::move(v), "composer-scene");
  s.volume = sparse::ingest(source);
  s.stats = sparse::computeLeafStats(s.volume);
  return s;
}

io::TransferFunction2D wideTf2d() {
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 30, 0, 226, 256, {0.8, 0.5, 0.2, 0.4})};
  return tf;
}

// Every mode with no feature, each feature alone, and all of them: the GL tests' frames.
std::vector<render::RenderParams> someCombinations() {
  std::vector<render::RenderParams> some;
  for (const auto& p : everyCombination()) {
    const int features = p.skipping + p.jitter + p.clip.enabled + p.preintegrated + (p.gradient == render::GradientOperator::Sobel);
    if (features <= 1 || features == 5) some.push_back(p);
  }
  return some;
}

// Every frame's units set every active uniform (else draw() throws naming it) and give each
// sampler the texture unit of the recipe (checked on the linked program); the part shows.
TEST_F(ShaderGlTest, TheUnitsSetEveryUniformAndSamplerOfEveryMode) {
  const Scene s = makeScene();
  GlRaycaster gl(s.volume, s.stats, 16);
  gl.setTransferFunction(io::transferFunctionPreset("part-translucent"));
  gl.setTransferFunction2D(wideTf2d());
  gl.setLhVolume(s.lh);
  gl.setFeatureSize(s.bins);
  std::size_t samplers = 0;
  for (const auto& q : someCombinations()) {
    render::RenderParams p = q;
    p.width = p.height = 24;
    p.isoValue = 16000;
    p.clip.min = {4, 4, 4};
    p.clip.max = {30, 30, 20};
    const ShaderRecipe r = raycastFragmentRecipe(p);
    const std::string what = std::string(render::toString(p.mode)) + " " + r.key();
    Image img;
    ASSERT_NO_THROW(img = gl.render(p)) << what;
    std::size_t lit = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) lit += img.rgba[i] || img.rgba[i + 1] || img.rgba[i + 2];
    EXPECT_GT(lit, 24u * 24u / 10) << what;
    const LinkedProgram& prog = gl.programs().linked(raycastVertexRecipe(), r);  // the frame's, cached
    std::set<int> units;
    for (const auto& name : prog.samplers) {
      const int unit = samplerTextureUnit(prog, name);
      EXPECT_EQ(unit, r.textureUnit(name)) << name << " in " << what;
      units.insert(unit);
      ++samplers;
    }
    EXPECT_EQ(units.size(), prog.samplers.size()) << "two samplers share a texture unit in " << what;
    EXPECT_GE(prog.samplers.size(), 2u) << what;  // the atlas and its page table at least
  }
  EXPECT_GT(samplers, 3 * someCombinations().size());
}

// A uniform a unit's GLSL declares but its C++ part does not set, and a sampler no C++ part
// declares: both are errors that name them, not a silent zero.
TEST_F(ShaderGlTest, AUniformOrSamplerNoUnitSetsIsAnError) {
  const Scene s = makeScene();
  test::TempDir dir;
  copyShaders(dir.path());
  ShaderFolder folder(dir.path());
  ASSERT_TRUE(replaceIn(dir.file("composite.glsl"), "uniform float uStepVoxels;", "uniform float uStepVoxels, uForgotten;"));
  ASSERT_TRUE(replaceIn(dir.file("composite.glsl"), "compositeSample(acc, c.rgb, c.a);", "compositeSample(acc, c.rgb, c.a * uForgotten);"));
  render::RenderParams p;
  p.mode = render::RenderMode::Dvr;
  p.width = p.height = 16;
  {
    GlRaycaster gl(s.volume, s.stats, 16);
    try {
      gl.render(p);
      ADD_FAILURE() << "a uniform no unit sets went unnoticed";
    } catch (const std::logic_error& e) {
      EXPECT_STREQ(e.what(), "uniform uForgotten of the raycast program is set by no unit");
    }
  }
  ASSERT_TRUE(replaceIn(dir.file("composite.glsl"), "uniform float uStepVoxels, uForgotten;", "uniform float uStepVoxels;\nuniform sampler1D uStray;"));
  ASSERT_TRUE(replaceIn(dir.file("composite.glsl"), "c.a * uForgotten", "c.a * texture(uStray, 0.5).a"));
  GlRaycaster gl(s.volume, s.stats, 16);
  try {
    gl.render(p);
    ADD_FAILURE() << "a sampler without a texture unit went unnoticed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sampler uStray has no texture unit"), std::string::npos) << e.what();
  }
}

// A deliberately broken unit: the compile error names its file and the line in it.
TEST_F(ShaderGlTest, ACompileErrorNamesTheUnitAndItsLine) {
  test::TempDir dir;
  copyShaders(dir.path());
  ShaderFolder folder(dir.path());
  ASSERT_TRUE(replaceIn(dir.file("classify_1d.glsl"), "c = classify(texel);", "c = classify(texel) +;"));
  ASSERT_TRUE(replaceIn(dir.file("gradient.glsl"), "return vec3(", "return vec3x("));
  const int broken = lineOf(dir.file("classify_1d.glsl"), "classify(texel) +;");
  const int gradientLine = lineOf(dir.file("gradient.glsl"), "return vec3x(");
  ASSERT_GT(broken, 0);
  render::RenderParams p;
  p.mode = render::RenderMode::DvrShaded;
  ProgramCache cache;
  try {
    cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p));
    ADD_FAILURE() << "a broken unit compiled";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("classify_1d.glsl:" + std::to_string(broken) + "("), std::string::npos) << e.what();
  }
  ASSERT_TRUE(replaceIn(dir.file("classify_1d.glsl"), "classify(texel) +;", "classify(texel);"));
  try {
    cache.program(raycastVertexRecipe(), raycastFragmentRecipe(p));
    ADD_FAILURE() << "a broken unit compiled";
  } catch (const std::runtime_error& e) {  // Mesa reports an unknown function in source string 0
    EXPECT_NE(std::string(e.what()).find("gradient.glsl:" + std::to_string(gradientLine) + "("), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctvdb::gpu
