// The benchmarks behind `ctvdb bench ...`: speed and memory measurements, printed as tables or
// one JSON object. Each takes a plain argument struct; ui/cli/bench_command.cpp binds the
// command line's options to them. Targets live here, never in timed tests. No CLI11, nothing of ui/.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "render/render_params.h"
#include "render/render_request.h"
#include "sparse/scan_request.h"

namespace ctvdb::bench {

// bench ingest: ingest throughput from the page cache and peak memory against the tree.
struct IngestBenchArgs {
  sparse::ScanRequest scan;
  bool json = false;
};
void benchIngest(const IngestBenchArgs& a);

// bench histogram: leaf statistics and the 2D histogram, next to a dense single-threaded loop.
struct HistogramBenchArgs {
  sparse::ScanRequest scan;
  bool json = false;
  bool skipDense = false;  // no dense baseline (it needs the scan densely in memory)
};
void benchHistogram(const HistogramBenchArgs& a);

// bench lh: mirrored LH values, speed, and accuracy against time for step x max steps.
struct LhBenchArgs {
  sparse::ScanRequest scan;
  bool json = false;
  double step = 0.5;   // for the timed run
  int maxSteps = 16;
};
void benchLh(const LhBenchArgs& a);

// bench pores-accuracy: recall, precision and volume error of pores on phantoms, by size.
struct PoreAccuracyBenchArgs {
  std::vector<std::int64_t> dims{128, 128, 128};
  int seeds = 2;                                            // per noise level
  std::vector<std::string> presets{"low", "medium", "high"};  // CT noise levels (io/ct_scan_options.h)
  double photons = 0;                                       // > 0: overrides the presets' photon counts
  int views = 0;                                            // > 0: overrides the views (360)
  bool analytic = false;                                    // the analytic phantom instead of CT scans
  double noise = 900.0;                                     // its noise sigma
  int connectivity = 6;                                     // 6 or 26
  double thresholdShift = 0.05;                             // of the air-material gap
  std::string plot;  // PREFIX for PREFIX_pod.png, PREFIX_pod_legend.txt and PREFIX_pod.csv
};
void benchPoreAccuracy(const PoreAccuracyBenchArgs& a);

// bench pores: LH, feature size (max 3072 and 10240) and pore measurement times.
struct PoresBenchArgs {
  sparse::ScanRequest scan;
  bool json = false;
  bool skipLh = false;
};
void benchPores(const PoresBenchArgs& a);

// bench render: GL raycaster frame times per mode, skipping on and off (and VTK's mappers).
struct RenderBenchArgs {
  sparse::ScanRequest scan;
  render::RenderRequest frame;
  int frames = 5;
  int warmup = 2;
  bool json = false;
  bool noVtk = false;
  render::GradientOperator gradient = render::GradientOperator::Central;  // of the modes that use one
  // Also the 2D TF modes: gm2d and gm2d-shaded, lh and lh-shaded (the LH values computed first),
  // fs and fs-shaded (the feature size computed first), each with a 2D TF of its own.
  bool allModes = false;
  // Another shader folder: each mode's frames (skipping on) alternate between the shaders in use
  // and this folder's, in one process, for the ratio of two shader variants on a noisy machine.
  std::string compareShaders;
};
void benchRender(const RenderBenchArgs& a);

// bench render-budget: image error (PSNR against the unbudgeted frame) and frame time against
// the GPU budget, dvr-shaded and lh, whole and zoomed-in views.
struct RenderBudgetBenchArgs {
  sparse::ScanRequest scan;
  render::RenderRequest frame;
  std::vector<double> budgetsMb{512, 64, 32, 16, 8, 4};
  std::string tf2dPath;  // lh: first x second LH value; empty: two Gaussians
  int frames = 3;
};
void benchRenderBudget(const RenderBudgetBenchArgs& a);

// bench accuracy: error against time per knob (step, precision, LH). Throws
// std::invalid_argument for a size that is not positive.
struct AccuracyBenchArgs {
  sparse::ScanRequest scan;
  std::vector<int> size{160, 160};
  std::string preset = "part";
  std::string plot;  // PREFIX for PREFIX_step.png, PREFIX_step_legend.txt, PREFIX_accuracy.csv
  bool json = false;
  bool noGl = false;
};
void benchAccuracy(const AccuracyBenchArgs& a);

// ctvdb bench ct: time and noise properties of the simulated CT scans per --ct-preset.
struct CtBenchArgs {
  std::vector<std::int64_t> dims{128, 128, 128};
  std::vector<std::string> presets{"low", "medium", "high"};
  bool mono = false;
  double photons = 0;              // > 0: overrides the presets' photon counts
  double kv = 0, filterMmCu = -1;  // the tube, when given
};
void benchCt(const CtBenchArgs& a);

// ctvdb bench pore-shape: time per pore and accuracy of the pore shape measures, on spheres.
struct PoreShapeBenchArgs {
  std::vector<double> radii{1.5, 3, 8};
  int pores = 2000;  // measured per radius
  bool json = false;
};
void benchPoreShape(const PoreShapeBenchArgs& a);

}  // namespace ctvdb::bench
