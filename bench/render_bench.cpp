// ctvdb bench render SCAN: median milliseconds a frame of the GL raycaster for every mode, with
// empty-space skipping on and off (their frames alternating), timed in the process after warm-up
// frames (glFinish per frame). Where /usr/bin/python3 has VTK, bench/vtk_render_bench.py times
// VTK's GPU and fixed-point raycast mappers on the same scan, camera and transfer function, for
// the ratios.
#include <nlohmann/json.hpp>

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <vector>

#include "bench/benchmarks.h"
#include "bench/process_memory.h"
#include "gpu/egl_context.h"
#include "render/frame_geometry.h"
#include "gpu/gl_raycaster.h"
#include "gpu/reference_raycaster.h"
#include "io/atomic_file.h"
#include "io/transfer_function_2d.h"
#include "gpu/aux_volumes.h"
#include "sparse/feature_size.h"
#include "sparse/lh.h"
#include "sparse/pore_defaults.h"

namespace ctvdb::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct FrameTiming {
  int frames = 5;
  int warmup = 2;
};

double medianFrameMs(gpu::GlRaycaster& gl, const render::RenderParams& p, const FrameTiming& a) {
  for (int i = 0; i < a.warmup; ++i) gl.draw(p);
  glFinish();
  std::vector<double> ms;
  for (int i = 0; i < a.frames; ++i) {
    const auto t0 = Clock::now();
    gl.draw(p);
    glFinish();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// Variant i's frames (params[i], after prepare(i)) alternating with the others', warm-up frames of
// each first, so that a drift in the machine's speed moves every variant alike: each median, ms.
std::vector<double> alternatingMedianMs(gpu::GlRaycaster& gl, const std::vector<render::RenderParams>& params,
                                        const FrameTiming& a, const std::function<void(std::size_t)>& prepare) {
  for (int i = 0; i < a.warmup; ++i)
    for (std::size_t v = 0; v < params.size(); ++v) {
      prepare(v);
      gl.draw(params[v]);
    }
  glFinish();
  std::vector<std::vector<double>> ms(params.size());
  for (int i = 0; i < a.frames; ++i)
    for (std::size_t v = 0; v < params.size(); ++v) {
      prepare(v);
      const auto t0 = Clock::now();
      gl.draw(params[v]);
      glFinish();
      ms[v].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  std::vector<double> medians;
  for (auto& m : ms) {
    std::sort(m.begin(), m.end());
    medians.push_back(m[m.size() / 2]);
  }
  return medians;
}

bool vtkAvailable() { return std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") == 0; }

std::string vtkScript() {
  for (const std::string& dir : {std::string(CTVDB_SHADER_DIR) + "/../bench"})
    if (std::ifstream(dir + "/vtk_render_bench.py").good()) return dir + "/vtk_render_bench.py";
  return {};
}

// Writes the scan's voxels (X fastest) for VTK, and the frame's description beside them.
nlohmann::json vtkRun(const sparse::Volume& v, const io::TransferFunction1D& tf, const render::RenderParams& p,
                      const RenderBenchArgs& a, const std::string& script) {
  char dirTemplate[] = "/tmp/ctvdb_vtk_XXXXXX";
  if (!mkdtemp(dirTemplate)) return {{"error", "no temp folder"}};
  const std::string dir = dirTemplate;
  const auto& s = v.scan();
  const auto& info = v.info();
  // uint8 scans as they are; others as float32 values as read (no offset or scale to carry).
  const bool bytes = info.storage == sparse::StorageType::UInt8;
  {
    std::ofstream raw(dir + "/scan.raw", std::ios::binary);
    for (std::int64_t z = 0; z < s.dims[2]; ++z)
      for (std::int64_t y = 0; y < s.dims[1]; ++y)
        for (std::int64_t x = 0; x < s.dims[0]; ++x) {
          const double value = v.value(x, y, z);
          if (bytes) {
            const auto b = static_cast<std::uint8_t>(value);
            raw.write(reinterpret_cast<const char*>(&b), 1);
          } else {
            const auto f = static_cast<float>(value);
            raw.write(reinterpret_cast<const char*>(&f), 4);
          }
        }
  }
  const render::FrameGeometry g = render::frameGeometry(s, p);
  nlohmann::json j;
  j["raw"] = dir + "/scan.raw";
  j["type"] = bytes ? "uint8" : "float32";
  j["dims"] = s.dims;
  j["spacing"] = s.spacing;
  j["origin"] = s.origin;
  j["size"] = {p.width, p.height};
  j["eye"] = g.eye;
  j["focal"] = {0.5 * (g.boxMin[0] + g.boxMax[0]), 0.5 * (g.boxMin[1] + g.boxMax[1]), 0.5 * (g.boxMin[2] + g.boxMax[2])};
  j["up"] = g.up;
  j["view_angle"] = p.camera.fovYDeg;
  j["sample_distance"] = p.stepVoxels * std::min({s.spacing[0], s.spacing[1], s.spacing[2]});
  j["frames"] = a.frames;
  j["warmup"] = a.warmup;
  const double vmin = info.minValue, vmax = info.maxValue;
  nlohmann::json table = nlohmann::json::array();
  for (const auto& e : tf.lookupTable(vmin, vmax, 256)) table.push_back({e[0], e[1], e[2], e[3]});
  j["tf_table"] = table;
  j["tf_range"] = {vmin, vmax};
  j["light"] = {p.light.ka, p.light.kd, p.light.ks, p.light.shininess};
  io::writeFileAtomically(dir + "/frame.json", j.dump());
  const std::string out = dir + "/result.json";
  // -noreset: each mapper's window is its own X client, and a server that resets when the last
  // one leaves refused the next one now and then ("bad X server connection").
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x1024x24 -noreset' /usr/bin/python3 " + script + " " + dir +
                          "/frame.json " + out + " >" + dir + "/vtk.log 2>&1";
  const int rc = std::system(cmd.c_str());
  nlohmann::json result;
  std::ifstream in(out);
  if (rc == 0 && in) in >> result;
  else result = {{"error", "vtk run failed, see " + dir + "/vtk.log"}};
  if (rc == 0) std::system(("rm -rf " + dir).c_str());
  return result;
}

io::TransferFunction2D defaultLhTf() {  // the material side of a boundary warm, the air side blue
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Gauss, 150, 150, 200, 200, {1.0, 0.4, 0.2, 0.6}),
                io::Widget::make(io::WidgetKind::Gauss, -90, -90, 200, 200, {0.2, 0.4, 1.0, 0.4})};
  return tf;
}

// gm2d: the material side of the density axis at every gradient magnitude.
io::TransferFunction2D defaultGm2dTf() {
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 110, 0, 146, 256, {0.8, 0.8, 0.9, 0.3})};
  return tf;
}

// fs: every size bin (rows 1..254 of the canvas, as ui/panel's poreSizeTf2d), yellow.
io::TransferFunction2D defaultFsTf() {
  io::TransferFunction2D tf;
  tf.widgets = {io::Widget::make(io::WidgetKind::Solid, 0, 1, 256, 254, {1.0, 0.85, 0.2, 0.8})};
  return tf;
}

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

nlohmann::json timeMode(gpu::GlRaycaster& gl, render::RenderParams p, render::RenderMode mode, const FrameTiming& timing) {
  p.mode = mode;
  p.skipping = true;
  render::RenderParams noSkipping = p;
  noSkipping.skipping = false;
  // On and off frames alternate (the culling, and so the atlas, is the same for both).
  const std::vector<double> ms = alternatingMedianMs(gl, {p, noSkipping}, timing, [](std::size_t) {});
  const double on = ms[0], off = ms[1];
  const auto atlas = gl.atlas().stats();
  nlohmann::json r;
  r["ms_skipping"] = on;
  r["ms_no_skipping"] = off;
  r["speedup_skipping"] = off / on;
  r["active_leaves"] = atlas.activeLeaves;
  r["resident_bricks"] = atlas.residentBricks;
  r["atlas_bytes"] = atlas.atlasBytes;
  r["atlas_overhead"] = atlas.overhead();
  return r;
}

// The 2D TF modes, each pair after its 2D TF and aux volume; the CPU seconds of the aux volumes.
void timeTf2dModes(const sparse::Volume& v, const sparse::ScanAnalysis& analysis, gpu::GlRaycaster& gl,
                   const render::RenderParams& base, const FrameTiming& timing, nlohmann::json& j) {
  using render::RenderMode;
  gl.setTransferFunction2D(defaultGm2dTf());
  for (RenderMode m : {RenderMode::Gm2d, RenderMode::Gm2dShaded}) j[render::toString(m)] = timeMode(gl, base, m, timing);
  auto t0 = Clock::now();
  const gpu::LhPairVolume lh = gpu::denseLhPair(sparse::computeLh(v, sparse::LhOptions{}, nullptr, &analysis.histograms));
  j["lh_seconds"] = secondsSince(t0);
  gl.setTransferFunction2D(defaultLhTf());
  gl.setLhVolume(lh);
  for (RenderMode m : {RenderMode::Lh, RenderMode::LhShaded}) j[render::toString(m)] = timeMode(gl, base, m, timing);
  t0 = Clock::now();
  const sparse::PoreSettings settings = sparse::derivePoreSettings(analysis.histograms, v.scan().voxelCount());
  const gpu::SizeBinVolume bins = gpu::denseSizeBins(sparse::computeFeatureSize(v, analysis.stats, settings.features));
  j["feature_size_seconds"] = secondsSince(t0);
  gl.setTransferFunction2D(defaultFsTf());
  gl.setFeatureSize(bins);
  for (RenderMode m : {RenderMode::Fs, RenderMode::FsShaded}) j[render::toString(m)] = timeMode(gl, base, m, timing);
}

// Points CTVDB_SHADERS at `folder` (empty: unset, the shaders in use).
void useShaders(const std::string& folder) {
  if (folder.empty()) ::unsetenv("CTVDB_SHADERS");
  else ::setenv("CTVDB_SHADERS", folder.c_str(), 1);
}

// Mode m with skipping on, its frames alternating between the shaders in use (A) and those in
// `other` (B), warm-up frames for both first: each one's median, B over A, and B's frame against
// A's (PSNR, or identical).
nlohmann::json compareShaders(gpu::GlRaycaster& gl, const render::RenderParams& base, render::RenderMode m,
                              const FrameTiming& a, const std::string& other) {
  render::RenderParams p = base;
  p.mode = m;
  const char* inUse = std::getenv("CTVDB_SHADERS");
  const std::string first = inUse ? inUse : "";
  useShaders(first);
  const gpu::Image imageA = gl.render(p);
  useShaders(other);
  const gpu::Image imageB = gl.render(p);
  const std::vector<double> ms =
      alternatingMedianMs(gl, {p, p}, a, [&](std::size_t which) { useShaders(which == 0 ? first : other); });
  useShaders(first);
  nlohmann::json r;
  r["ms_a"] = ms[0];
  r["ms_b"] = ms[1];
  r["b_over_a"] = r["ms_b"].get<double>() / r["ms_a"].get<double>();
  const double psnr = gpu::psnr(imageB, imageA);
  r["identical_images"] = !std::isfinite(psnr);
  if (std::isfinite(psnr)) r["psnr_b_against_a"] = psnr;
  return r;
}

void printShaderComparison(const nlohmann::json& j, const RenderBenchArgs& a) {
  std::printf("shaders A (in use) against B (%s), skipping on, frames alternating\n", a.compareShaders.c_str());
  std::printf("%-14s %10s %10s %8s %14s\n", "mode", "ms A", "ms B", "B/A", "PSNR B vs A");
  for (const char* mode : {"iso", "dvr", "dvr-shaded", "gm-modulated"}) {
    const auto& r = j["compare_shaders"][mode];
    const std::string psnr = r["identical_images"].get<bool>()
                                 ? std::string("identical")
                                 : std::to_string(r["psnr_b_against_a"].get<double>()).substr(0, 5) + " dB";
    std::printf("%-14s %10.1f %10.1f %8.3f %14s\n", mode, r["ms_a"].get<double>(), r["ms_b"].get<double>(),
                r["b_over_a"].get<double>(), psnr.c_str());
  }
}

}  // namespace

void benchRender(const RenderBenchArgs& a) {
  const sparse::Volume v = sparse::loadVolume(a.scan);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(v, sparse::scanCache(a.scan));
  const io::TransferFunction1D tf = render::renderTransferFunction(a.frame);
  render::RenderParams base = render::renderParams(a.frame, analysis);
  base.gradient = a.gradient;
  const FrameTiming timing{a.frames, a.warmup};
  gpu::EglContext context;
  gpu::GlRaycaster gl(v, analysis.stats);
  gl.setTransferFunction(tf);
  nlohmann::json j;
  j["scan"] = a.scan.path;
  j["gl"] = context.description();
  j["threads"] = threadsInForce();
  j["gradient"] = render::toString(a.gradient);
  j["size"] = {base.width, base.height};
  j["step_voxels"] = base.stepVoxels;
  j["frames"] = a.frames;
  if (!a.compareShaders.empty()) {
    for (render::RenderMode m :
         {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated})
      j["compare_shaders"][render::toString(m)] = compareShaders(gl, base, m, timing, a.compareShaders);
    if (a.json) std::cout << j.dump(2) << std::endl;
    else printShaderComparison(j, a);
    return;
  }
  for (render::RenderMode m :
       {render::RenderMode::Iso, render::RenderMode::Dvr, render::RenderMode::DvrShaded, render::RenderMode::GmModulated})
    j[render::toString(m)] = timeMode(gl, base, m, timing);
  if (a.allModes) timeTf2dModes(v, analysis, gl, base, timing, j);
  const std::string script = vtkScript();
  if (!a.noVtk && !script.empty() && vtkAvailable()) {
    nlohmann::json vtk = vtkRun(v, tf, base, a, script);
    for (const char* mode : {"dvr", "dvr-shaded"}) {
      if (!vtk.contains(mode)) continue;
      const double ours = j[mode]["ms_skipping"].get<double>();
      for (const char* mapper : {"gpu_ms", "fixed_point_ms"})
        if (vtk[mode].contains(mapper))
          vtk[mode][std::string("ratio_vtk_") + mapper + "_over_ours"] = vtk[mode][mapper].get<double>() / ours;
    }
    j["vtk"] = vtk;
  } else {
    j["vtk"] = "not run (no VTK in /usr/bin/python3, or --no-vtk)";
  }
  if (a.json) {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  std::printf("%s, %dx%d, step %g, %s, %d threads\n", a.scan.path.c_str(), base.width, base.height, base.stepVoxels,
              j["gl"].get<std::string>().c_str(), threadsInForce());
  std::printf("%-14s %12s %12s %9s\n", "mode", "ms skipping", "ms no skip", "speedup");
  for (const char* mode : {"iso", "dvr", "dvr-shaded", "gm-modulated", "gm2d", "gm2d-shaded", "lh", "lh-shaded", "fs", "fs-shaded"})
    if (j.contains(mode))
      std::printf("%-14s %12.1f %12.1f %8.2fx\n", mode, j[mode]["ms_skipping"].get<double>(),
                  j[mode]["ms_no_skipping"].get<double>(), j[mode]["speedup_skipping"].get<double>());
  std::printf("vtk: %s\n", j["vtk"].dump().c_str());
}

// ctvdb bench render-budget SCAN: image error and frame time against the GPU budget, dvr-shaded
// and lh side by side, for the whole view and a zoomed-in one (frustum culling on and off): PSNR
// against the unbudgeted frame of the same view, median ms a frame, the levels the atlas shows,
// the aux texture's level and format, the GPU total.
void benchRenderBudget(const RenderBudgetBenchArgs& a) {
  const sparse::Volume v = sparse::loadVolume(a.scan);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(v, sparse::scanCache(a.scan));
  const io::TransferFunction1D tf = render::renderTransferFunction(a.frame);
  const double vmin = v.info().minValue, vmax = v.info().maxValue;
  const io::TransferFunction2D tf2d = a.tf2dPath.empty() ? defaultLhTf() : io::loadTransferFunction2D(a.tf2dPath, vmin, vmax);
  const gpu::LhPairVolume lh =
      gpu::denseLhPair(sparse::computeLh(v, sparse::LhOptions{}, nullptr, &analysis.histograms));
  render::RenderParams base = render::renderParams(a.frame, analysis);
  gpu::EglContext context;
  const FrameTiming timing{a.frames, 1};
  struct View {
    const char* name;
    render::Camera camera;
    bool frustum;
  };
  render::Camera zoom = base.camera;
  zoom.distance = 0.5;
  zoom.fovYDeg = 25;
  const View views[] = {{"whole", base.camera, true}, {"zoomed", zoom, true}, {"zoomed-nofc", zoom, false}};
  std::printf("%s, %dx%d, step %g, %s, %d threads\n", a.scan.path.c_str(), base.width, base.height, base.stepVoxels,
              context.description().c_str(), threadsInForce());
  std::printf("%-10s %-11s %7s %9s %8s %6s %7s %-14s %9s %9s\n", "mode", "view", "budget", "gpu MB", "bricks", "culled",
              "levels", "aux", "PSNR dB", "ms/frame");
  for (render::RenderMode mode : {render::RenderMode::DvrShaded, render::RenderMode::Lh}) {
    for (const View& view : views) {
      render::RenderParams p = base;
      p.mode = mode;
      p.camera = view.camera;
      const auto make = [&](std::int64_t budget) {
        auto gl = std::make_unique<gpu::GlRaycaster>(v, analysis.stats);
        gl->setAtlasBudget(budget);
        gl->setFrustumCulling(view.frustum);
        gl->setTransferFunction(mode == render::RenderMode::Lh ? io::TransferFunction1D{} : tf);
        if (mode == render::RenderMode::Lh) {
          gl->setTransferFunction2D(tf2d);
          gl->setLhVolume(lh);
        }
        return gl;
      };
      const gpu::Image reference = make(0)->render(p);
      for (double mb : a.budgetsMb) {
        auto gl = make(static_cast<std::int64_t>(mb * 1048576.0));
        const gpu::Image img = gl->render(p);
        const double ms = medianFrameMs(*gl, p, timing);
        const auto& st = gl->atlas().stats();
        const gpu::GpuMemoryStats m = gl->memoryStats();
        const gpu::AuxTextureInfo& aux = gl->auxTexture();
        char levels[32], auxText[32];
        std::snprintf(levels, sizeof(levels), "%d..%d", st.finestLevel(), st.coarsestLevel());
        if (aux.kind == gpu::AuxKind::None) std::snprintf(auxText, sizeof(auxText), "-");
        else std::snprintf(auxText, sizeof(auxText), "%s L%d %.1fMB", gpu::toString(aux.format), aux.level, aux.bytes / 1048576.0);
        std::printf("%-10s %-11s %7.0f %9.1f %8lld %6lld %7s %-14s %9.2f %9.1f\n", render::toString(mode), view.name, mb,
                    m.total() / 1048576.0, static_cast<long long>(st.activeBricks), static_cast<long long>(st.culledBricks),
                    levels, auxText, gpu::psnr(img, reference), ms);
        std::fflush(stdout);
      }
    }
  }
}

}  // namespace ctvdb::bench
