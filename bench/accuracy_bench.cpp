// ctvdb bench accuracy SCAN: what accuracy costs in time. For each knob a Markdown table of
// setting, time (ms, median of 3, all from this one run), the error measure's name and its value:
// - sampling step (dvr-shaded and dvr): stepVoxels 4 ... 0.25 against the CPU reference at step
//   0.0625; PSNR (dB, RGB) and mean |difference| (grey levels, RGB); the CPU reference's time and,
//   when a GL 4.5 context can be made, the GL raycaster's (frame with read-back);
// - texture precision: the scan as read against an 8-bit requantized copy (dvr-shaded, step 1),
//   PSNR against the as-read reference at step 0.0625 (skipped for 8-bit scans);
// - LH step x max steps: sparse::computeLh / sparse::lhError as `ctvdb bench lh` uses them, mean
//   |LH - reference LH| in % of the value range, reference step 0.1 and 200 steps;
// - gradient operator (dvr-shaded, step 1): central differences and Sobel, against the fine-step
//   references of both operators;
// - pre-integrated vs post-classified (dvr, dvr-shaded): steps 4 ... 0.5 against the post-classified
//   CPU reference at step 0.0625.
// --plot PREFIX writes PREFIX_step.png (PSNR against log10 ms for the step knob, legend in
// PREFIX_step_legend.txt) and PREFIX_accuracy.csv with every row (bench/accuracy_report.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/accuracy_report.h"
#include "bench/benchmarks.h"
#include "bench/process_memory.h"
#include "gpu/egl_context.h"
#include "gpu/gl_raycaster.h"
#include "gpu/reference_raycaster.h"
#include "io/memory_source.h"
#include "io/transfer_function_1d.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/scan_cache.h"

namespace ctvdb::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kReferenceStep = 0.0625;
constexpr double kDefaultStep = 1.0;  // render::RenderParams' and `ctvdb render`'s default
constexpr double kLhReferenceStep = 0.1;
constexpr int kLhReferenceMaxSteps = 200;
constexpr double kSteps[] = {4.0, 2.0, 1.0, 0.5, 0.25};
constexpr double kPreSteps[] = {4.0, 2.0, 1.0, 0.5};
const char* const kGlTimeNote = "GL time is a frame with read-back (llvmpipe here, not a GPU).";

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double meanAbsDifference(const gpu::Image& a, const gpu::Image& b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c, ++n) sum += std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c]));
  return n ? sum / double(n) : 0.0;
}

// An 8-bit copy of the scan: values as read mapped linearly from [vmin, vmax] to 0..255, rounded.
sparse::Volume requantize8(const sparse::Volume& v) {
  const auto& info = v.info();
  io::ScanInfo s = v.scan();
  s.type = io::VoxelType::UInt8;
  const double lo = info.minValue, range = info.maxValue - info.minValue;
  std::vector<std::uint8_t> voxels(static_cast<std::size_t>(s.voxelCount()));
  std::size_t n = 0;
  for (std::int64_t z = 0; z < s.dims[2]; ++z)
    for (std::int64_t y = 0; y < s.dims[1]; ++y)
      for (std::int64_t x = 0; x < s.dims[0]; ++x) {
        const double t = range > 0 ? (v.value(x, y, z) - lo) / range : 0.0;
        voxels[n++] = static_cast<std::uint8_t>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
      }
  io::MemorySource<std::uint8_t> source(s, std::move(voxels), "<8-bit copy>");
  return sparse::ingest(source);
}

// What every knob's table needs: the scan and its analysis, the TF, the frame, the GL raycaster
// when a context could be made (else why not), the fine-step dvr-shaded reference (made by the
// step knob, used by the later ones), the report and the step knob's plot series.
struct AccuracyRun {
  const sparse::Volume& v;
  const sparse::ScanAnalysis& analysis;
  io::TransferFunction1D tf;
  render::RenderParams base;
  AccuracyReport& report;
  std::unique_ptr<gpu::EglContext> context;
  std::unique_ptr<gpu::GlRaycaster> gl;
  std::string glNote;
  gpu::Image shadedReference;
  std::vector<StepSeries> plot;

  render::RenderParams params(render::RenderMode mode, double step) const {
    render::RenderParams p = base;
    p.mode = mode;
    p.stepVoxels = step;
    return p;
  }
  gpu::Image cpu(const render::RenderParams& p) const { return gpu::renderReference(v, tf, analysis.stats.gradientMax, p); }
  // A warm-up frame, then the median time of kAccuracyRepeats; `img` keeps the last frame.
  double timeCpu(const render::RenderParams& p, gpu::Image& img) const {
    img = cpu(p);
    return medianMs([&] { img = cpu(p); });
  }
  double timeGl(const render::RenderParams& p, gpu::Image& img) const {
    img = gl->render(p);  // warm-up: shader compile, active leaves, tables
    return medianMs([&] { img = gl->render(p); });
  }
};

// The GL raycaster on a headless context, or the note that says why its rows are missing.
void openGl(AccuracyRun& run, bool noGl) {
  if (noGl) {
    run.glNote = "GL rows skipped: --no-gl";
  } else {
    try {
      run.context = std::make_unique<gpu::EglContext>();
      run.gl = std::make_unique<gpu::GlRaycaster>(run.v, run.analysis.stats);
      run.gl->setTransferFunction(run.tf);
      run.report.header("gl", run.context->description());
      return;
    } catch (const gpu::GlUnavailable& e) {
      run.gl.reset();
      run.context.reset();
      run.glNote = std::string("GL rows skipped: ") + e.what();
    }
  }
  run.report.header("gl", run.glNote);
}

// Sampling step, one mode: CPU and GL rows per step against the CPU reference at step 0.0625.
void stepTable(AccuracyRun& run, render::RenderMode mode) {
  const std::string m = render::toString(mode), knob = "step " + m;
  const std::string psnr = "PSNR (dB, RGB) vs CPU step 0.0625", diff = "mean abs diff (grey levels, RGB) vs CPU step 0.0625";
  const auto t0 = Clock::now();
  const gpu::Image ref = run.cpu(run.params(mode, kReferenceStep));
  const double refMs = msSince(t0);
  if (mode == render::RenderMode::DvrShaded) run.shadedReference = ref;
  std::vector<AccuracyRow> rows;
  StepSeries cpuSeries{m + " CPU reference", {}}, glSeries{m + " GL", {}};
  std::vector<std::array<double, 2>> cpuCurve;
  bool monotone = true, glMonotone = true;
  double lastPsnr = -INFINITY, lastGlPsnr = -INFINITY;
  for (double step : kSteps) {
    const render::RenderParams p = run.params(mode, step);
    const std::string setting = "step " + stepName(step) + (step == kDefaultStep ? " (default)" : "");
    gpu::Image img;
    const double ms = run.timeCpu(p, img);
    const double db = gpu::psnr(img, ref);
    rows.push_back({knob, setting + ", CPU", ms, psnr, db});
    rows.push_back({knob, setting + ", CPU", ms, diff, meanAbsDifference(img, ref)});
    cpuSeries.msPsnr.push_back({ms, db});
    cpuCurve.push_back({std::log10(std::max(ms, 1e-3)), std::isinf(db) ? 200.0 : db});
    monotone = monotone && db > lastPsnr;
    lastPsnr = db;
    if (!run.gl) continue;
    const double gms = run.timeGl(p, img);
    const double gdb = gpu::psnr(img, ref);
    rows.push_back({knob, setting + ", GL", gms, psnr, gdb});
    rows.push_back({knob, setting + ", GL", gms, diff, meanAbsDifference(img, ref)});
    glSeries.msPsnr.push_back({gms, gdb});
    glMonotone = glMonotone && gdb >= lastGlPsnr - 0.05;
    lastGlPsnr = gdb;
  }
  std::vector<std::string> notes{"Reference: CPU renderer, step 0.0625, " + fmt("%.0f", refMs) + " ms (one frame).",
                                 std::string("CPU PSNR monotone (rises as the step falls): ") + (monotone ? "yes" : "NO")};
  notes.push_back(run.gl ? std::string("GL PSNR monotone (within 0.05 dB): ") + (glMonotone ? "yes" : "NO") + "; " + kGlTimeNote
                         : run.glNote);
  if (auto b = bend(cpuCurve))
    notes.push_back("Bend of the CPU curve (farthest from the chord in log time x PSNR): step " + stepName(kSteps[*b]) +
                    "; default step " + stepName(kDefaultStep) + ".");
  run.report.table(knob, "Sampling step, " + m, rows, notes);
  run.plot.push_back(cpuSeries);
  if (run.gl) run.plot.push_back(glSeries);
}

// Texture precision: the scan as read against an 8-bit requantized copy, dvr-shaded at step 1.
void precisionTable(AccuracyRun& run) {
  std::vector<AccuracyRow> rows;
  std::vector<std::string> notes;
  const std::string measure = "PSNR (dB, RGB) vs as-read CPU step 0.0625";
  if (run.v.info().scan.type == io::VoxelType::UInt8) {
    rows.push_back({"precision", "8-bit scan: skipped", NAN, measure, NAN});
    run.report.table("precision", "Texture precision", rows, {"The scan is already 8-bit: nothing to requantize."});
    return;
  }
  const render::RenderParams p = run.params(render::RenderMode::DvrShaded, kDefaultStep);
  const std::string asRead = std::string(io::toString(run.v.info().scan.type)) + " (as read)";
  gpu::Image img;
  double ms = run.timeCpu(p, img);
  rows.push_back({"precision", asRead + ", CPU", ms, measure, gpu::psnr(img, run.shadedReference)});
  const auto t0 = Clock::now();
  const sparse::Volume v8 = requantize8(run.v);
  const double qMs = msSince(t0);
  const sparse::LeafStats stats8 = sparse::computeLeafStats(v8);
  img = gpu::renderReference(v8, run.tf, stats8.gradientMax, p);
  ms = medianMs([&] { img = gpu::renderReference(v8, run.tf, stats8.gradientMax, p); });
  rows.push_back({"precision", "8-bit requantized, CPU", ms, measure, gpu::psnr(img, run.shadedReference)});
  if (run.context) {
    gpu::GlRaycaster gl8(v8, stats8);
    gl8.setTransferFunction(run.tf);
    ms = run.timeGl(p, img);
    rows.push_back({"precision", asRead + ", GL", ms, measure, gpu::psnr(img, run.shadedReference)});
    img = gl8.render(p);
    ms = medianMs([&] { img = gl8.render(p); });
    rows.push_back({"precision", "8-bit requantized, GL", ms, measure, gpu::psnr(img, run.shadedReference)});
  }
  notes.push_back("dvr-shaded, step 1. The 8-bit copy maps [min, max] as read linearly to 0..255 (made in " +
                  fmt("%.0f", qMs) + " ms, not timed in the rows); the TF is in normalized space, so both see it alike.");
  run.report.table("precision", "Texture precision", rows, notes);
}

// LH step x max steps: the same calls as `ctvdb bench lh`, against step 0.1 x 200 steps.
void lhTable(AccuracyRun& run) {
  sparse::LhOptions o;
  o.homogeneityThreshold = sparse::deriveHomogeneityThreshold(run.v, run.analysis.histograms);
  const double range = run.v.info().maxValue - run.v.info().minValue;
  sparse::LhOptions refOptions = o;
  refOptions.stepSize = kLhReferenceStep;
  refOptions.maxSteps = kLhReferenceMaxSteps;
  const auto t0 = Clock::now();
  const sparse::LhVolume ref = sparse::computeLh(run.v, refOptions);
  const double refMs = msSince(t0);
  std::vector<AccuracyRow> rows;
  bool monotone = true;
  const sparse::LhOptions defaults;
  for (double step : {1.0, 0.5, 0.25}) {
    double lastPct = INFINITY;
    for (int maxSteps : {8, 16, 32}) {
      sparse::LhOptions r = o;
      r.stepSize = step;
      r.maxSteps = maxSteps;
      sparse::LhVolume test;  // warmed up by the reference run above
      const double ms = medianMs([&] { test = sparse::computeLh(run.v, r); });
      const sparse::LhError e = sparse::lhError(test, ref, run.v);
      const double pct = range > 0 ? 100.0 * e.meanAbs / range : 0.0;
      const bool isDefault = step == defaults.stepSize && maxSteps == defaults.maxSteps;
      rows.push_back({"lh", "step " + stepName(step) + " x " + std::to_string(maxSteps) + " steps" + (isDefault ? " (default)" : ""),
                      ms, "mean abs(LH - ref LH) (% of range) vs step 0.1 x 200 steps", pct});
      // Reach (step x maxSteps) grows along a row: the error should not grow.
      monotone = monotone && !(pct > lastPct * 1.02 + 1e-9);
      lastPct = pct;
    }
  }
  run.report.table("lh", "LH step x max steps", rows,
                   {"Reference: step 0.1, 200 steps, " + fmt("%.0f", refMs) + " ms. Threshold " +
                        fmt("%g", o.homogeneityThreshold) +
                        ". Mean over both values of the voxels whose reference pair is not (v,v), as `ctvdb bench lh`.",
                    std::string("Error non-increasing in max steps for each step (2% slack): ") + (monotone ? "yes" : "NO")});
}

// Gradient operator: dvr-shaded at the default step, each operator, against the central-
// difference reference at the fine step (the step rows' reference) and against a Sobel one.
// Precomputed central differences are a GL path only (the CPU's are central's).
void gradientTable(AccuracyRun& run) {
  render::RenderParams rp = run.params(render::RenderMode::DvrShaded, kReferenceStep);
  rp.gradient = render::GradientOperator::Sobel;
  const gpu::Image sobelReference = run.cpu(rp);
  const std::string vsCentral = "PSNR (dB, RGB) vs CPU central step 0.0625", vsSobel = "PSNR (dB, RGB) vs CPU sobel step 0.0625";
  std::vector<AccuracyRow> rows;
  for (render::GradientOperator op : {render::GradientOperator::Central, render::GradientOperator::Precomputed,
                                      render::GradientOperator::Sobel}) {
    render::RenderParams p = run.params(render::RenderMode::DvrShaded, kDefaultStep);
    p.gradient = op;
    const std::string name = std::string(render::toString(op)) + (op == render::GradientOperator::Central ? " (default)" : "");
    gpu::Image img;
    double ms = 0.0;
    if (op != render::GradientOperator::Precomputed) {
      ms = run.timeCpu(p, img);
      rows.push_back({"gradient", name + ", CPU", ms, vsCentral, gpu::psnr(img, run.shadedReference)});
      rows.push_back({"gradient", name + ", CPU", ms, vsSobel, gpu::psnr(img, sobelReference)});
    }
    if (!run.gl) continue;
    ms = run.timeGl(p, img);
    rows.push_back({"gradient", name + ", GL", ms, vsCentral, gpu::psnr(img, run.shadedReference)});
    rows.push_back({"gradient", name + ", GL", ms, vsSobel, gpu::psnr(img, sobelReference)});
  }
  run.report.table("gradient",
                   "Gradient operator (central differences, the same precomputed per voxel, 3x3x3 Sobel), "
                   "dvr-shaded, step 1",
                   rows,
                   {"Precomputed reads one trilinear sample of a second atlas (RGBA16F, 8 bytes a voxel more GPU "
                    "memory) instead of 6: the same central differences up to half-float rounding. "
                    "Sobel reads 26 trilinear samples a gradient instead of 6 and smooths the normals; there is no "
                    "ground-truth normal for a scan, so each operator is measured against both fine-step references. "
                    "Central differences stay the default: cheaper, and Sobel's smoothing is a change of look, not a "
                    "smaller error against the central reference.",
                    run.gl ? kGlTimeNote : run.glNote});
}

// Pre-integrated against post-classified, one dvr mode, per step, against the post-classified CPU
// reference at step 0.0625 (which approximates the ray integral both try to reach).
void preintegrationTable(AccuracyRun& run, render::RenderMode mode) {
  const std::string m = render::toString(mode), knob = "preintegration " + m, measure = "PSNR (dB, RGB) vs CPU step 0.0625";
  const gpu::Image ref =
      mode == render::RenderMode::DvrShaded ? run.shadedReference : run.cpu(run.params(mode, kReferenceStep));
  std::vector<AccuracyRow> rows;
  bool preMonotone = true, preBetter = true;
  double lastPre = -INFINITY;
  std::vector<std::array<double, 2>> curve;
  for (double step : kPreSteps) {
    double postDb = NAN;
    for (bool pre : {false, true}) {
      render::RenderParams p = run.params(mode, step);
      p.preintegrated = pre;
      const std::string setting = "step " + stepName(step) + (pre ? ", pre-integrated" : ", post-classified") +
                                  (step == kDefaultStep && !pre ? " (default)" : "");
      gpu::Image img;
      double ms = run.timeCpu(p, img);
      const double db = gpu::psnr(img, ref);
      rows.push_back({knob, setting + ", CPU", ms, measure, db});
      if (pre) {
        preMonotone = preMonotone && db > lastPre;
        lastPre = db;
        preBetter = preBetter && !(step >= 1.0 && !(db >= postDb - 0.05));
        curve.push_back({std::log10(std::max(ms, 1e-3)), std::isinf(db) ? 200.0 : db});
      } else {
        postDb = db;
      }
      if (!run.gl) continue;
      ms = run.timeGl(p, img);
      rows.push_back({knob, setting + ", GL", ms, measure, gpu::psnr(img, ref)});
    }
  }
  std::vector<std::string> notes{
      "Reference: the post-classified CPU renderer at step 0.0625. The table (256 x 256, gpu/preintegration.h) is "
      "rebuilt when the TF or the step changes; its build is in the first (warm-up) frame, not in the times.",
      std::string("Pre-integrated PSNR monotone (rises as the step falls): ") + (preMonotone ? "yes" : "NO"),
      std::string("Pre-integrated at least as good as post-classified at steps >= 1 (0.05 dB slack): ") +
          (preBetter ? "yes" : "NO")};
  if (auto b = bend(curve)) notes.push_back("Bend of the pre-integrated CPU curve: step " + stepName(kPreSteps[*b]) + ".");
  if (!run.gl) notes.push_back(run.glNote);
  run.report.table(knob, "Pre-integrated vs post-classified TF, " + m, rows, notes);
}

}  // namespace

void benchAccuracy(const AccuracyBenchArgs& a) {
  if (a.size.size() != 2 || a.size[0] < 1 || a.size[1] < 1) throw std::invalid_argument("the frame size must be positive");
  const sparse::Volume v = sparse::loadVolume(a.scan);
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(v, sparse::scanCache(a.scan));
  AccuracyReport report(a.json);
  report.header("scan", a.scan.path);
  report.header("size", nlohmann::json::array({a.size[0], a.size[1]}));
  report.header("preset", a.preset);
  report.header("timing", "all times from this run, median of 3 after one warm-up");
  report.header("threads", threadsInForce());
  AccuracyRun run{v, analysis, io::transferFunctionPreset(a.preset), {}, report, {}, {}, {}, {}, {}};
  run.base.width = a.size[0];
  run.base.height = a.size[1];
  openGl(run, a.noGl);
  for (render::RenderMode mode : {render::RenderMode::DvrShaded, render::RenderMode::Dvr}) stepTable(run, mode);
  precisionTable(run);
  lhTable(run);
  gradientTable(run);
  for (render::RenderMode mode : {render::RenderMode::Dvr, render::RenderMode::DvrShaded}) preintegrationTable(run, mode);
  if (!a.plot.empty()) {
    writeAccuracyPlot(a.plot, run.plot, report.rows(), a.scan.path);
    report.header("plot", a.plot + "_step.png, " + a.plot + "_step_legend.txt, " + a.plot + "_accuracy.csv");
  }
  report.finish();
}

}  // namespace ctvdb::bench
