// ctvdb render SCAN --mode M --out IMG.png: one frame through the GL raycaster (headless EGL),
// or through the CPU reference with --reference. --mode gm2d [--shaded] classifies by density and
// gradient magnitude with the 2D transfer function of --tf2d (a .tf2d, or a .tf1d converted exactly;
// without --tf2d: the 1D TF of --tf / --preset, converted). --mode lh [--shaded] computes the LH
// volume (default LhOptions) and classifies by (first, second) with --tf2d (required); --mode fs
// [--shaded] computes the feature size (derived pore settings) and classifies pores by --tf2d
// (density x size bin, required) and the rest by the 1D TF of --tf / --preset (default "part").
//
// Every option is checked before the scan is loaded (a bad one is `error: OPTION: PROBLEM` or
// `error: FILE: PROBLEM`, exit code 2), and an option the mode cannot use is an error, never
// dropped. A frame that shows nothing (the clip box or the TF leaves no block visible) is written
// with a warning that says why, and exits 0.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "gpu/banded_render.h"
#include "gpu/egl_context.h"
#include "gpu/gl_raycaster.h"
#include "gpu/reference_raycaster.h"
#include "io/png_writer.h"
#include "sparse/feature_size.h"
#include "sparse/lh.h"
#include "sparse/lod_cache.h"
#include "sparse/pore_defaults.h"
#include "ui/cli/commands.h"
#include "ui/cli/render_options.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

struct RenderCommandArgs {
  std::string mode = "dvr-shaded";
  std::vector<double> clip;
  double clipLayer = 0.0;
  bool jitter = false, noSkipping = false, reference = false, dumpShader = false, shaded = false;
  std::string tf2dPath;
  std::string gradient = "central";
  bool preintegrated = false;
  std::optional<double> atlasBudgetMb;
  std::string out;
};

// What the options ask for, checked before the scan is loaded.
struct RenderChoice {
  render::RenderMode mode = render::RenderMode::DvrShaded;
  bool gm2d = false, lh = false, fs = false;
  bool usesTf1d = true;     // the mode classifies (some samples) by the 1D TF of --tf / --preset
  io::TransferFunction1D tf;  // when usesTf1d
};

// The modes of the table (render/render_params.h) that `keep` takes, as "a, b or c".
template <typename Keep>
std::string modeList(Keep keep) {
  std::vector<std::string> names;
  for (const auto& m : render::renderModes())
    if (keep(m)) names.push_back(m.name);
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

std::string modeHelp() {
  std::string help = "Render mode (default dvr-shaded):";
  for (const auto& m : render::renderModes()) help += std::string("\n  ") + m.name + ": " + m.summary;
  return help;
}

bool takesShaded(const render::RenderModeInfo& m) { return m.shadedVariant && !m.shaded; }

// --shaded picks the shaded variant of the modes that have one (the table's shadedVariant).
render::RenderMode modeOf(const RenderCommandArgs& a) {
  render::RenderMode mode = render::RenderMode::DvrShaded;
  render::parseRenderMode(a.mode, &mode);
  if (!a.shaded) return mode;
  const char* shaded = render::modeInfo(mode).shadedVariant;
  if (!shaded) throw CLI::ValidationError("--shaded", "only with --mode " + modeList(takesShaded));
  render::parseRenderMode(shaded, &mode);
  return mode;
}

RenderChoice checkOptions(const CLI::App& cmd, const RenderCommandArgs& a, const render::RenderRequest& frame) {
  if (a.out.empty() && !a.dumpShader) throw CLI::RequiredError("--out");
  checkRenderSize(frame);
  RenderChoice c;
  c.mode = modeOf(a);
  c.gm2d = render::isGm2d(c.mode);
  c.lh = render::isLh(c.mode);
  c.fs = render::isFs(c.mode);
  if (!a.tf2dPath.empty() && !c.gm2d && !c.lh && !c.fs) throw CLI::ValidationError("--tf2d", "only with --mode gm2d, lh or fs");
  if ((c.lh || c.fs) && a.tf2dPath.empty() && !a.dumpShader) throw CLI::RequiredError("--tf2d (with --mode lh / fs)");
  if (a.preintegrated && !render::supportsPreintegration(c.mode))
    throw CLI::ValidationError("--preintegrated", "only with --mode " + modeList([](const render::RenderModeInfo& m) {
                                 return m.preintegrable;
                               }));
  // lh classifies by --tf2d alone; gm2d with --tf2d by it alone.
  c.usesTf1d = !c.lh && !(c.gm2d && !a.tf2dPath.empty());
  if (!c.usesTf1d)
    for (const char* option : {"--tf", "--preset"})
      if (cmd.count(option) > 0)
        throw CLI::ValidationError(option, std::string("not used by --mode ") + render::toString(c.mode) +
                                               (c.lh ? " (it classifies by --tf2d only)" : " with --tf2d (the 2D TF classifies)"));
  if (c.usesTf1d) c.tf = transferFunctionOption(frame);
  if (!a.tf2dPath.empty()) (void)io::loadTransferFunction2D(a.tf2dPath, 0.0, 1.0);  // throws io::InputError naming it
  return c;
}

render::RenderParams frameParams(const RenderCommandArgs& a, const RenderChoice& c, const render::RenderRequest& frame,
                                 const sparse::ScanAnalysis& analysis) {
  render::RenderParams p = render::renderParams(frame, analysis);
  p.mode = c.mode;
  p.preintegrated = a.preintegrated;
  render::parseGradientOperator(a.gradient, &p.gradient);
  p.jitter = a.jitter;
  p.skipping = !a.noSkipping;
  if (a.clip.size() == 6) {
    p.clip.enabled = true;
    p.clip.min = {a.clip[0], a.clip[1], a.clip[2]};
    p.clip.max = {a.clip[3], a.clip[4], a.clip[5]};
    p.clip.layer = a.clipLayer;
  }
  return p;
}

// The LH pair (lh modes) and the size bins (fs modes), computed for this render.
struct AuxData {
  gpu::LhPairVolume lhPair;
  gpu::SizeBinVolume sizeBins;
};

void computeAux(const sparse::Volume& v, const sparse::ScanAnalysis& analysis, const RenderChoice& c, io::Interrupter* progress,
                AuxData& out) {
  if (c.lh) {
    const sparse::LhVolume lhVolume = sparse::computeLh(v, sparse::LhOptions{}, progress, &analysis.histograms);
    std::fprintf(stderr, "lh: homogeneity threshold %g (derived), step %g, max steps %d, %lld traced voxels\n",
                 lhVolume.threshold(), lhVolume.stepSize(), lhVolume.maxSteps(), static_cast<long long>(lhVolume.tracedVoxels()));
    out.lhPair = gpu::denseLhPair(lhVolume);
  }
  if (c.fs) {
    const sparse::PoreSettings s = sparse::derivePoreSettings(analysis.histograms, v.scan().voxelCount());
    std::fprintf(stderr, "fs: derived %s\n", s.explanation.c_str());
    std::fprintf(stderr, "fs: pore threshold %.6g, min pore voxels %lld, max pore voxels %lld, %d-connected\n",
                 s.features.thresholds.empty() ? 0.0 : s.features.thresholds[0], static_cast<long long>(s.features.minSize),
                 static_cast<long long>(s.features.maxSize), s.features.connectivity26 ? 26 : 6);
    const sparse::FeatureSize featureSize = sparse::computeFeatureSize(v, analysis.stats, s.features, progress);
    std::fprintf(stderr, "fs: %zu regions\n", featureSize.regions().size());
    out.sizeBins = gpu::denseSizeBins(featureSize);
  }
}

// What `render` prints about the GL raycaster's GPU memory: bricks, budget, levels, aux, totals.
void reportGpuMemory(const gpu::GlRaycaster& gl, bool budgetGiven) {
  const auto& s = gl.atlas().stats();
  std::fprintf(stderr, "atlas: %lld of %lld bricks resident, %.1f MB (%.0f%% over the %lld active leaves)\n",
               static_cast<long long>(s.residentBricks),
               static_cast<long long>(gl.atlas().bricks()[0]) * gl.atlas().bricks()[1] * gl.atlas().bricks()[2],
               s.atlasBytes / 1e6, 100.0 * s.overhead(), static_cast<long long>(s.activeLeaves));
  const render::GpuMemoryInfo& mem = gl.gpuMemory();
  std::string levels;
  for (std::size_t l = 0; l < s.bricksAtLevel.size(); ++l)
    if (s.bricksAtLevel[l] > 0)
      levels += (levels.empty() ? "" : ", ") + std::to_string(s.bricksAtLevel[l]) + " at level " + std::to_string(l) + " (" +
                std::to_string(1 << l) + "x)";
  std::fprintf(stderr, "atlas budget: %.1f MB (%s%s), %lld active bricks shown: %s\n", gl.atlasBudget() / 1e6,
               budgetGiven ? "--atlas-budget-mb" : "default",
               mem.freeBytes ? (", driver: " + mem.source).c_str() : ", the driver does not tell free memory",
               static_cast<long long>(s.activeBricks), levels.empty() ? "none" : levels.c_str());
  if (const gpu::AuxTextureInfo& aux = gl.auxTexture(); aux.kind != gpu::AuxKind::None) {
    char error[96] = "";
    if (aux.maxError > 0) std::snprintf(error, sizeof(error), ", quantization error <= %.3g", aux.maxError);
    std::fprintf(stderr, "aux: %s %s at level %d (%dx), %lldx%lldx%lld texels, %.2f MB%s\n",
                 aux.kind == gpu::AuxKind::LhPair ? "LH pair" : "size bins", gpu::toString(aux.format), aux.level, 1 << aux.level,
                 static_cast<long long>(aux.dims[0]), static_cast<long long>(aux.dims[1]), static_cast<long long>(aux.dims[2]),
                 aux.bytes / 1e6, error);
  }
  const gpu::GpuMemoryStats m = gl.memoryStats();
  std::fprintf(stderr, "gpu memory: %.2f MB (atlas %.2f, page table and occupancy %.2f, lookup tables %.2f, aux %.2f)%s\n",
               m.total() / 1e6, m.atlas / 1e6, (m.pageTable + m.occupancy) / 1e6, m.lookupTables / 1e6, m.aux / 1e6,
               m.budget > 0 && m.total() > m.budget ? ", over the budget: the least it can draw with" : "");
}

// The frame through the GL raycaster, with the levels of detail from the cache (and those it
// builds stored there, unless --no-cache or --no-lod). activeLeaves: the blocks the TF and the
// clip box leave visible.
gpu::Image renderGl(const sparse::Volume& v, const sparse::ScanAnalysis& analysis, const sparse::ScanCache& cache,
                    const RenderCommandArgs& a, const RenderChoice& c, const io::TransferFunction2D& tf2d, const AuxData& aux,
                    const render::RenderParams& p, io::Interrupter* progress, std::string* engine,
                    std::int64_t* activeLeaves) {
  gpu::EglContext context;
  gpu::GlRaycaster gl(v, analysis.stats);
  if (a.atlasBudgetMb) gl.setAtlasBudget(static_cast<std::int64_t>(*a.atlasBudgetMb * 1048576.0));
  gl.atlas().setLevels(sparse::loadLodLevels(cache, v));  // coarser levels stored by the analysis
  const int cachedLevels = gl.atlas().levelsBuilt();
  if (cachedLevels > 1) std::fprintf(stderr, "levels of detail: 1..%d from the cache\n", cachedLevels - 1);
  gl.setTransferFunction(c.tf);
  if (c.gm2d || c.lh || c.fs) gl.setTransferFunction2D(tf2d);
  if (c.lh) gl.setLhVolume(aux.lhPair);
  if (c.fs) gl.setFeatureSize(aux.sizeBins);
  gpu::Image image = gpu::renderInterruptible(gl, p, progress);  // a bar on long frames
  *engine = context.description();
  *activeLeaves = gl.atlas().stats().activeLeaves;
  if (gl.atlas().levelsBuilt() > cachedLevels) {
    std::fprintf(stderr, "levels of detail: built %d..%d (%s)\n", cachedLevels, gl.atlas().levelsBuilt() - 1,
                 cache.levels() ? "stored in the cache" : "not stored: --no-cache or --no-lod");
    if (cache.levels())
      for (int l = cachedLevels; l < gl.atlas().levelsBuilt(); ++l) sparse::storeLodLevel(cache, v, l, gl.atlas().level(l));
  }
  reportGpuMemory(gl, a.atlasBudgetMb.has_value());
  return image;
}

// Why a frame that shows nothing is empty: the clip box misses the scan, or nothing the TF (or
// the iso value) makes visible lies in it.
std::string emptyReason(const sparse::Volume& v, const render::RenderParams& p) {
  if (p.clip.enabled)
    for (int a = 0; a < 3; ++a) {
      const double lo = std::min(p.clip.min[a], p.clip.max[a]), hi = std::max(p.clip.min[a], p.clip.max[a]);
      if (hi < 0 || lo > static_cast<double>(v.scan().dims[a] - 1))
        return "the clip box lies outside the scan (" + std::to_string(v.scan().dims[a]) + " voxels along " + "xyz"[a] + ")";
    }
  const std::string what = p.mode == render::RenderMode::Iso ? "the iso value" : "the transfer function";
  return what + " makes no block visible" + (p.clip.enabled ? " inside the clip box" : "");
}

bool showsOnlyBackground(const gpu::Image& image, const render::RenderParams& p) {
  std::uint8_t bg[4];
  for (int c = 0; c < 4; ++c) bg[c] = static_cast<std::uint8_t>(std::lround(std::clamp(p.background[c], 0.0f, 1.0f) * 255.0f));
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c)
      if (image.rgba[i + c] != bg[c]) return false;
  return true;
}

io::RgbImage toRgb(const gpu::Image& image) {
  io::RgbImage rgb;
  rgb.resize(image.width, image.height);
  for (std::size_t i = 0; i < static_cast<std::size_t>(image.width) * image.height; ++i)
    for (int c = 0; c < 3; ++c) rgb.rgb[i * 3 + c] = image.rgba[i * 4 + c];
  return rgb;
}

void runRender(const CLI::App& cmd, const sparse::ScanRequest& scan, const render::RenderRequest& frame,
               const RenderCommandArgs& a) {
  const RenderChoice c = checkOptions(cmd, a, frame);
  const sparse::Volume v = sparse::loadVolume(scan);
  io::ProgressBar progress(io::progressEnabled());
  const sparse::ScanCache cache = sparse::scanCache(scan);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(v, cache, &progress);
  if (analysis.levelsStored > 0) std::fprintf(stderr, "stored %d levels of detail in the cache\n", analysis.levelsStored);
  const render::RenderParams p = frameParams(a, c, frame, analysis);
  if (a.dumpShader) std::cout << gpu::composedShaderSource(p);
  if (a.out.empty()) return;
  const double vmin = v.info().minValue, vmax = v.info().maxValue;
  io::TransferFunction2D tf2d;
  if (c.gm2d || c.lh || c.fs)
    tf2d = a.tf2dPath.empty() ? io::fromTransferFunction1D(c.tf, vmin, vmax) : io::loadTransferFunction2D(a.tf2dPath, vmin, vmax);
  AuxData aux;
  computeAux(v, analysis, c, &progress, aux);
  gpu::AuxVolumes auxVolumes;
  if (c.lh) auxVolumes.lh = &aux.lhPair;
  if (c.fs) auxVolumes.sizeBins = &aux.sizeBins;
  const auto t0 = std::chrono::steady_clock::now();
  gpu::Image image;
  std::string engine = "CPU reference";
  std::int64_t activeLeaves = -1;  // unknown for the reference: it samples every block
  if (a.reference) image = gpu::renderReference(v, c.tf, tf2d, analysis.stats.gradientMax, p, auxVolumes);
  else image = renderGl(v, analysis, cache, a, c, tf2d, aux, p, &progress, &engine, &activeLeaves);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  io::writePng(a.out, toRgb(image));
  std::fprintf(stderr, "wrote %s (%dx%d, %s, iso %g, %.0f ms with setup, %s)\n", a.out.c_str(), p.width, p.height,
               render::toString(p.mode), p.isoValue, ms, engine.c_str());
  if (activeLeaves == 0 || showsOnlyBackground(image, p))
    std::fprintf(stderr, "warning: %s is empty (only the background): %s\n", a.out.c_str(), emptyReason(v, p).c_str());
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto scan = std::make_shared<sparse::ScanRequest>();
  auto frame = std::make_shared<render::RenderRequest>();
  auto a = std::make_shared<RenderCommandArgs>();
  auto* cmd = app.add_subcommand("render", "Render one frame (GL raycaster, headless) into a PNG");
  addScanOptions(*cmd, *scan);
  addLodOption(*cmd, *scan);
  addRenderOptions(*cmd, *frame);
  std::vector<std::string> modes;
  for (const auto& m : render::renderModes()) modes.push_back(m.name);
  cmd->add_option("--mode", a->mode, modeHelp())->check(CLI::IsMember(modes));
  cmd->add_flag("--shaded", a->shaded,
                modeList(takesShaded) + ": Phong-shaded (the same as --mode " +
                    modeList([](const render::RenderModeInfo& m) { return m.shaded && m.shadedVariant; }) + ")");
  cmd->add_option("--tf2d", a->tf2dPath,
                  "gm2d: 2D transfer function, density x gradient magnitude (.tf2d, or a .tf1d converted); "
                  "lh: first x second LH value; fs: density x feature-size bin (required for lh and fs)");
  auto* clip =
      cmd->add_option("--clip", a->clip, "X0 Y0 Z0 X1 Y1 Z1: clip box in voxels (inclusive)")->expected(6)->allow_extra_args(false);
  cmd->add_option("--clip-layer", a->clipLayer, "Illuminated layer behind the clip faces, world units (needs --clip)")
      ->check(CLI::NonNegativeNumber)
      ->needs(clip);
  cmd->add_flag("--jitter", a->jitter, "Jitter the ray starts per pixel");
  cmd->add_flag("--no-skipping", a->noSkipping, "Sample the empty space too (same image, slower)");
  cmd->add_flag("--reference", a->reference, "Render with the CPU reference raycaster instead of GL");
  cmd->add_flag("--dump-shader", a->dumpShader, "Print the composed fragment shader to stdout");
  cmd->add_option("--gradient", a->gradient,
                  "Gradient operator: central (default), precomputed (the same central differences stored per "
                  "voxel: one fetch a sample, 8 bytes a voxel more of GPU memory) or sobel (3x3x3)")
      ->check(CLI::IsMember({"central", "precomputed", "sobel"}));
  cmd->add_flag("--preintegrated", a->preintegrated, "dvr, dvr-shaded: pre-integrated 1D transfer function (Engel et al. 2001)");
  cmd->add_option("--atlas-budget-mb", a->atlasBudgetMb,
                  "GPU memory for the brick atlas, MiB (default: 3/4 of the free memory where the driver tells it, "
                  "else 512); coarser levels of detail stand in when the visible bricks do not fit")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", a->out, "Output PNG");
  cmd->callback([cmd, scan, frame, a] { runRender(*cmd, *scan, *frame, *a); });
}

}  // namespace ctvdb::cli
