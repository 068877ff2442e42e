// ctvdb bench ingest|histogram|lh|pores-accuracy|pores|render-budget|render|accuracy: the
// command line of the benchmarks in bench/ (bench/benchmarks.h), which take plain structs.
#include <map>
#include <memory>

#include "bench/benchmarks.h"
#include "ui/cli/commands.h"
#include "ui/cli/render_options.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

void addFoundationBenches(CLI::App& benches) {
  auto a = std::make_shared<bench::IngestBenchArgs>();
  auto* ingest = benches.add_subcommand("ingest", "Ingest throughput from the page cache and peak memory against the tree");
  addScanOptions(*ingest, a->scan);
  ingest->add_flag("--json", a->json, "Print one JSON object");
  ingest->callback([a] { bench::benchIngest(*a); });

  auto h = std::make_shared<bench::HistogramBenchArgs>();
  auto* hist = benches.add_subcommand("histogram", "Leaf statistics and the 2D histogram, next to a dense single-threaded loop");
  addScanOptions(*hist, h->scan);
  hist->add_flag("--json", h->json, "Print one JSON object");
  hist->add_flag("--no-dense", h->skipDense, "Skip the dense baseline (it needs the scan densely in memory)");
  hist->callback([h] { bench::benchHistogram(*h); });
}

void addLhBench(CLI::App& benches) {
  auto a = std::make_shared<bench::LhBenchArgs>();
  auto* cmd = benches.add_subcommand("lh", "Mirrored LH values: speed, and accuracy against time for step x max steps");
  addScanOptions(*cmd, a->scan);
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_option("--step", a->step, "Trace step in voxels for the timed run")->check(CLI::PositiveNumber);
  cmd->add_option("--max-steps", a->maxSteps, "Steps a trace takes at most for the timed run")->check(CLI::Range(1, 100000));
  cmd->callback([a] { bench::benchLh(*a); });
}

void addPoreBenches(CLI::App& benches) {
  auto acc = std::make_shared<bench::PoreAccuracyBenchArgs>();
  auto* accuracy = benches.add_subcommand(
      "pores-accuracy",
      "Pores scored against the truth on simulated CT reconstructions at three noise levels: recall, precision and "
      "volume error by size, CNR, false alarms predicted and counted, POD (a90, a90/95), threshold reproducibility");
  accuracy->add_option("--dims", acc->dims, "Phantom dims X Y Z (default 128 128 128)")->expected(3)->allow_extra_args(false);
  accuracy->add_option("--seeds", acc->seeds, "Scans per noise level (seeds 1..N, default 2)")->check(CLI::PositiveNumber);
  accuracy->add_option("--ct-preset", acc->presets, "Noise levels (default low medium high)");
  accuracy->add_option("--photons", acc->photons,
                       "Photons per pixel per view for every preset (default: the presets'; fewer: noisier than they are)")
      ->check(CLI::PositiveNumber);
  accuracy->add_option("--views", acc->views, "Views over 360 degrees for every preset (default 360; fewer: streaks, more noise)")
      ->check(CLI::Range(16, 100000));
  accuracy->add_flag("--analytic", acc->analytic, "Score the analytic phantom (noise added to a clean volume) instead");
  accuracy->add_option("--noise", acc->noise, "With --analytic: noise sigma in grey values");
  accuracy->add_option("--connectivity", acc->connectivity, "6 or 26")->check(CLI::IsMember({6, 26}));
  accuracy->add_option("--threshold-shift", acc->thresholdShift, "Threshold move for reproducibility, of the gap (0.05)");
  accuracy->add_option("--plot", acc->plot, "Write PREFIX_pod.png and PREFIX_pod.csv (the POD curves)");
  accuracy->callback([acc] { bench::benchPoreAccuracy(*acc); });

  auto shape = std::make_shared<bench::PoreShapeBenchArgs>();
  auto* shapeCmd = benches.add_subcommand("pore-shape", "Time per pore and accuracy of the pore shape measures, on spheres");
  shapeCmd->add_option("--radii", shape->radii, "Sphere radii in voxels")->check(CLI::Range(0.5, 40.0));
  shapeCmd->add_option("--pores", shape->pores, "Pores measured per radius")->check(CLI::PositiveNumber);
  shapeCmd->add_flag("--json", shape->json, "Print one JSON object");
  shapeCmd->callback([shape] { bench::benchPoreShape(*shape); });

  auto ct = std::make_shared<bench::CtBenchArgs>();
  auto* ctCmd =
      benches.add_subcommand("ct", "Time and noise properties of the simulated CT scans (ctvdb phantom --ct) per preset");
  ctCmd->add_option("--dims", ct->dims, "Phantom dims X Y Z (default 128 128 128)")->expected(3)->allow_extra_args(false);
  ctCmd->add_option("--presets", ct->presets, "Presets to measure (default low medium high)");
  ctCmd->add_flag("--mono", ct->mono, "Monochromatic beam");
  ctCmd->add_option("--kv", ct->kv, "Tube voltage (default: the presets')");
  ctCmd->add_option("--filter-mm-cu", ct->filterMmCu, "Copper filter in mm (default: the presets')");
  ctCmd->add_option("--photons", ct->photons, "Photons per pixel per view for every preset (default: the presets')");
  ctCmd->callback([ct] { bench::benchCt(*ct); });

  auto a = std::make_shared<bench::PoresBenchArgs>();
  auto* cmd = benches.add_subcommand("pores", "LH, feature size (max 3072 and 10240) and pore measurement times");
  addScanOptions(*cmd, a->scan);
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_flag("--no-lh", a->skipLh, "Skip the LH timing");
  cmd->callback([a] { bench::benchPores(*a); });
}

void addRenderBenches(CLI::App& benches) {
  auto b = std::make_shared<bench::RenderBudgetBenchArgs>();
  auto* budget = benches.add_subcommand("render-budget",
                                      "Image error (PSNR against the unbudgeted frame) and frame time against the GPU "
                                      "budget, dvr-shaded and lh, whole and zoomed-in views");
  addScanOptions(*budget, b->scan);
  addRenderOptions(*budget, b->frame);
  budget->add_option("--budgets-mb", b->budgetsMb, "GPU budgets, MiB (default 512 64 32 16 8 4)")->expected(1, 32);
  budget->add_option("--tf2d", b->tf2dPath, "lh: 2D transfer function (first x second LH value; default two Gaussians)");
  budget->add_option("--frames", b->frames, "Timed frames per row (default 3), after 1 warm-up frame")
      ->check(CLI::PositiveNumber);
  budget->callback([b] {
    checkRenderSize(b->frame);
    bench::benchRenderBudget(*b);
  });

  auto a = std::make_shared<bench::RenderBenchArgs>();
  auto* cmd = benches.add_subcommand("render", "GL raycaster frame times per mode, skipping on and off (and VTK's mappers)");
  addScanOptions(*cmd, a->scan);
  addRenderOptions(*cmd, a->frame);
  cmd->add_option("--frames", a->frames, "Timed frames per mode (default 5), after 2 warm-up frames")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", a->json, "Print one JSON object keyed by mode");
  cmd->add_flag("--no-vtk", a->noVtk, "Skip the VTK comparison");
  cmd->add_option("--gradient", a->gradient,
                  "Gradient of the shaded and gradient modes: central (default), precomputed (stored per voxel) "
                  "or sobel")
      ->transform(CLI::CheckedTransformer(std::map<std::string, render::GradientOperator>{
          {"central", render::GradientOperator::Central},
          {"precomputed", render::GradientOperator::Precomputed},
          {"sobel", render::GradientOperator::Sobel}}));
  cmd->add_flag("--all-modes", a->allModes,
                "Also gm2d, gm2d-shaded, lh, lh-shaded, fs and fs-shaded (computes the LH values and the feature size "
                "first; their CPU seconds are in the output)");
  cmd->add_option("--compare-shaders", a->compareShaders,
                  "Another shader folder (a changed copy of shaders/): each mode's frames alternate between the two "
                  "in one process; prints both medians, their ratio and the PSNR of the other's frame")
      ->check(CLI::ExistingDirectory);
  cmd->callback([a] {
    checkRenderSize(a->frame);
    bench::benchRender(*a);
  });
}

void addAccuracyBench(CLI::App& benches) {
  auto a = std::make_shared<bench::AccuracyBenchArgs>();
  auto* cmd = benches.add_subcommand(
      "accuracy", "What accuracy costs in time: error against time per knob (step, precision, LH), Markdown tables");
  addScanOptions(*cmd, a->scan);
  cmd->add_option("--size", a->size, "W H in pixels (default 160 160)")->expected(2)->allow_extra_args(false);
  cmd->add_option("--preset", a->preset, "Transfer function preset (default part)");
  cmd->add_option("--plot", a->plot, "Write PREFIX_step.png, PREFIX_step_legend.txt and PREFIX_accuracy.csv");
  cmd->add_flag("--json", a->json, "Print one JSON object instead of the tables");
  cmd->add_flag("--no-gl", a->noGl, "Skip the GL raycaster rows");
  cmd->callback([a] {
    if (a->size.size() != 2 || a->size[0] < 1 || a->size[1] < 1) throw CLI::ValidationError("--size", "must be positive");
    bench::benchAccuracy(*a);
  });
}

}  // namespace

void addBenchCommands(CLI::App& app) {
  auto* benches = app.add_subcommand("bench", "Benchmarks: speed and memory, side by side in one run");
  benches->require_subcommand(1);
  addFoundationBenches(*benches);
  addLhBench(*benches);
  addPoreBenches(*benches);
  addRenderBenches(*benches);
  addAccuracyBench(*benches);
}

}  // namespace ctvdb::cli
