// The native side of ctvdb.render (python/ctvdb/render.py wraps it): one frame through the GL
// raycaster, headless on EGL, as `ctvdb render` draws it (ui/cli/render_command.cpp): the scan's
// analysis, render::renderParams, the 1D and 2D transfer functions, the LH volume or the
// feature-size bins of the lh / fs modes, the cached levels of detail. The fs modes take the
// pores of a find_pores (only the pores that passed the significance cut are coloured) or
// compute the feature size with the derived settings as the CLI does.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <stdexcept>

#include "gpu/aux_volumes.h"
#include "gpu/banded_render.h"
#include "gpu/egl_context.h"
#include "gpu/gl_raycaster.h"
#include "native_pores.h"
#include "released_call.h"
#include "render/render_request.h"
#include "sparse/feature_size.h"
#include "sparse/lh.h"
#include "sparse/lod_cache.h"
#include "sparse/pore_defaults.h"

namespace py = pybind11;

namespace ctvdb::python {
namespace {

struct FrameArgs {
  render::RenderRequest request;
  std::string mode = "dvr-shaded";
  bool shaded = false;
  std::string tf2dPath;
  std::vector<double> clip;
  double clipLayer = 0.0;
  std::string gradient = "central";
  bool preintegrated = false, jitter = false;
  std::optional<double> atlasBudgetMb;
  std::vector<float> background;
  std::shared_ptr<NativePores> pores;
};

render::RenderMode shadedMode(render::RenderMode mode) {
  if (mode == render::RenderMode::Gm2d) return render::RenderMode::Gm2dShaded;
  if (mode == render::RenderMode::Lh) return render::RenderMode::LhShaded;
  if (mode == render::RenderMode::Fs) return render::RenderMode::FsShaded;
  if (render::isGm2d(mode) || render::isLh(mode) || render::isFs(mode)) return mode;
  throw std::invalid_argument("shaded: only with mode gm2d, lh or fs");
}

// The frame's parameters, checked as the CLI checks its options.
render::RenderParams paramsFor(const FrameArgs& a, const sparse::ScanAnalysis& analysis) {
  render::RenderParams p = render::renderParams(a.request, analysis);
  if (!render::parseRenderMode(a.mode, &p.mode)) throw std::invalid_argument("mode: unknown render mode \"" + a.mode + "\"");
  if (a.shaded) p.mode = shadedMode(p.mode);
  const bool twoD = render::isGm2d(p.mode) || render::isLh(p.mode) || render::isFs(p.mode);
  if (!a.tf2dPath.empty() && !twoD) throw std::invalid_argument("tf2d: only with mode gm2d, lh or fs");
  if ((render::isLh(p.mode) || render::isFs(p.mode)) && a.tf2dPath.empty())
    throw std::invalid_argument("tf2d: required with mode lh and fs");
  if (a.pores && !render::isFs(p.mode)) throw std::invalid_argument("pores: only with mode fs");
  if (a.preintegrated && !render::supportsPreintegration(p.mode))
    throw std::invalid_argument("preintegrated: only with mode dvr or dvr-shaded");
  if (!render::parseGradientOperator(a.gradient, &p.gradient))
    throw std::invalid_argument("gradient: central, precomputed or sobel");
  p.preintegrated = a.preintegrated;
  p.jitter = a.jitter;
  if (!a.clip.empty()) {
    if (a.clip.size() != 6) throw std::invalid_argument("clip: give six numbers, X0 Y0 Z0 X1 Y1 Z1");
    p.clip.enabled = true;
    p.clip.min = {a.clip[0], a.clip[1], a.clip[2]};
    p.clip.max = {a.clip[3], a.clip[4], a.clip[5]};
    p.clip.layer = a.clipLayer;
  }
  if (!a.background.empty()) {
    if (a.background.size() != 4) throw std::invalid_argument("background: give four numbers, R G B A in [0, 1]");
    p.background = {a.background[0], a.background[1], a.background[2], a.background[3]};
  }
  return p;
}

gpu::SizeBinVolume sizeBinsFor(const FrameArgs& a, const sparse::Volume& v, const sparse::ScanAnalysis& analysis,
                               io::Interrupter* progress) {
  if (a.pores) return gpu::denseSizeBins(a.pores->search.features, a.pores->search.pores);
  const sparse::PoreSettings s = sparse::derivePoreSettings(analysis.histograms, v.scan().voxelCount());
  return gpu::denseSizeBins(sparse::computeFeatureSize(v, analysis.stats, s.features, progress));
}

gpu::Image renderFrame(NativeScan& scan, const FrameArgs& a, io::Interrupter* progress) {
  std::lock_guard lock(scan.mutex());
  const sparse::ScanAnalysis& analysis = scan.analysis(progress);
  const render::RenderParams p = paramsFor(a, analysis);
  const sparse::Volume v = scan.wholeVolume(progress);
  const bool gm2d = render::isGm2d(p.mode), lh = render::isLh(p.mode), fs = render::isFs(p.mode);
  const double vmin = v.info().minValue, vmax = v.info().maxValue;
  const io::TransferFunction1D tf =
      (gm2d && !a.tf2dPath.empty()) || lh ? io::TransferFunction1D{} : render::renderTransferFunction(a.request);
  io::TransferFunction2D tf2d;
  if (gm2d || lh || fs)
    tf2d = a.tf2dPath.empty() ? io::fromTransferFunction1D(tf, vmin, vmax) : io::loadTransferFunction2D(a.tf2dPath, vmin, vmax);
  gpu::EglContext context;
  gpu::GlRaycaster gl(v, analysis.stats);
  if (a.atlasBudgetMb) gl.setAtlasBudget(static_cast<std::int64_t>(*a.atlasBudgetMb * 1048576.0));
  gl.atlas().setLevels(sparse::loadLodLevels(sparse::scanCache(scan.request()), v));
  gl.setTransferFunction(tf);
  if (gm2d || lh || fs) gl.setTransferFunction2D(tf2d);
  if (lh) gl.setLhVolume(sparse::computeLh(v, sparse::LhOptions{}, progress, &analysis.histograms));
  if (fs) gl.setFeatureSize(sizeBinsFor(a, v, analysis, progress));
  return gpu::renderInterruptible(gl, p, progress);  // Ctrl-C stops it within a band
}

py::array_t<std::uint8_t> render(const std::shared_ptr<NativeScan>& scan, const std::string& mode,
                                 const std::string& tf, const std::string& preset, const std::string& tf2d,
                                 const std::vector<double>& clip, double clipLayer, const std::vector<double>& camera,
                                 const std::vector<int>& size, double step, std::optional<double> iso, bool shaded,
                                 const std::string& gradient, bool preintegrated, bool jitter,
                                 std::optional<double> atlasBudgetMb, const std::vector<float>& background,
                                 const std::shared_ptr<NativePores>& pores, const py::object& progress) {
  FrameArgs a;
  a.request.tfPath = tf;
  a.request.preset = preset;
  a.request.iso = iso;
  if (!camera.empty() && camera.size() != 3) throw std::invalid_argument("camera: give three numbers, AZIMUTH ELEVATION DISTANCE");
  a.request.camera = camera;
  if (size.size() != 2 || size[0] < 1 || size[1] < 1) throw std::invalid_argument("size: give two positive numbers, W H");
  a.request.size = size;
  if (!(step > 0)) throw std::invalid_argument("step: must be positive");
  a.request.step = step;
  a.mode = mode;
  a.shaded = shaded;
  a.tf2dPath = tf2d;
  a.clip = clip;
  a.clipLayer = clipLayer;
  a.gradient = gradient;
  a.preintegrated = preintegrated;
  a.jitter = jitter;
  a.atlasBudgetMb = atlasBudgetMb;
  a.background = background;
  a.pores = pores;
  if (pores && pores->scan != scan) throw std::invalid_argument("pores: found in another scan");
  gpu::Image image;
  runReleased(progress, [&](io::Interrupter* p) { image = renderFrame(*scan, a, p); });
  py::array_t<std::uint8_t> out({image.height, image.width, 4});
  std::memcpy(out.mutable_data(), image.rgba.data(), image.rgba.size());
  return out;
}

}  // namespace

void bindRender(py::module_& m) {
  m.def("render", &render, py::arg("scan"), py::arg("mode"), py::arg("tf"), py::arg("preset"), py::arg("tf2d"),
        py::arg("clip"), py::arg("clip_layer"), py::arg("camera"), py::arg("size"), py::arg("step"), py::arg("iso"),
        py::arg("shaded"), py::arg("gradient"), py::arg("preintegrated"), py::arg("jitter"),
        py::arg("atlas_budget_mb"), py::arg("background"), py::arg("pores"), py::arg("progress"));
}

}  // namespace ctvdb::python
