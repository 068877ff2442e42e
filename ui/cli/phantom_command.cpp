// ctvdb phantom OUT.mhd: the built-in sample scan, a casting with pores of known size; with --ct
// a simulated CT scan of it (fan-beam projections, noise, blur, rings, filtered back-projection).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "io/ct_phantom.h"
#include "io/input_error.h"
#include "io/phantom.h"
#include "io/progress.h"
#include "ui/cli/commands.h"

namespace ctvdb::cli {
namespace {

// What was given on the command line; unset options keep the preset's or the default value.
struct CtArgs {
  bool ct = false, mono = false;
  std::string preset, detector, window;
  std::optional<double> photons, kv, filterMmCu, detectorBlur, gainSigma, sourceToCentre, sourceToDetector;
  std::optional<int> views;
  std::vector<std::string> given;  // CT-only options on the command line, for the error without --ct
};

void addCtOptions(CLI::App* cmd, CtArgs& a) {
  cmd->add_flag("--ct", a.ct,
                "Simulate a CT scan of the phantom: fan-beam projections with a polychromatic beam, Poisson noise, "
                "detector blur and gain errors (rings), reconstructed by filtered back-projection; also writes "
                "OUT_truth_mask.mhd. --noise and --blur do not apply");
  const auto add = [&](const char* name, auto& value, const char* help) {
    cmd->add_option(name, value, help)->each([&a, name](const std::string&) { a.given.push_back(name); });
  };
  add("--ct-preset", a.preset, (std::string("Noise level (with --ct): ") + io::ctPresetHelp()).c_str());
  add("--photons", a.photons, "Unattenuated photons per detector pixel per view (with --ct; 0: noise-free)");
  add("--views", a.views, "Projections over 360 degrees (with --ct; default 360)");
  add("--kv", a.kv, "Tube voltage in kVp, tungsten anode (with --ct; default 450)");
  add("--filter-mm-cu", a.filterMmCu, "Copper filter in mm (with --ct; default 2.0)");
  add("--detector-blur", a.detectorBlur, "Detector blur sigma in pixels, across columns and rows (with --ct)");
  add("--gain-sigma", a.gainSigma, "Relative per-pixel gain error, uncorrected: rings (with --ct)");
  add("--detector", a.detector, "flat or equiangular (with --ct; default flat)");
  add("--window", a.window,
      "Reconstruction filter window: ramp, shepp-logan, cosine, hann (with --ct; default shepp-logan)");
  add("--source-to-centre", a.sourceToCentre,
      "Source to rotation axis in mm (with --ct; default 3 x the field-of-view radius)");
  add("--source-to-detector", a.sourceToDetector,
      "Source to detector in mm (with --ct; default 1.6 x source-to-centre)");
  cmd->add_flag("--mono", a.mono, "Monochromatic beam at the spectrum's mean energy: no beam hardening (with --ct)");
}

// The scan options from the preset and the explicit options; throws InputError naming `out`.
io::CtScanOptions scanOptions(const CtArgs& a, const std::string& out) {
  io::CtScanOptions o;
  if (!a.preset.empty()) {
    const auto preset = io::ctPreset(a.preset);
    if (!preset) throw io::InputError(out, "unknown --ct-preset \"" + a.preset + "\" (low, medium, high)");
    o = *preset;
  }
  if (a.photons) o.photons = *a.photons;
  if (a.views) o.views = *a.views;
  if (a.kv) o.kv = *a.kv;
  if (a.filterMmCu) o.filterMmCu = *a.filterMmCu;
  if (a.detectorBlur) o.detectorBlur = *a.detectorBlur;
  if (a.gainSigma) o.gainSigma = *a.gainSigma;
  if (a.sourceToCentre) o.sourceToCentre = *a.sourceToCentre;
  if (a.sourceToDetector) o.sourceToDetector = *a.sourceToDetector;
  o.mono = a.mono;
  if (!a.detector.empty()) {
    const auto shape = io::detectorShapeFromString(a.detector);
    if (!shape) throw io::InputError(out, "unknown --detector \"" + a.detector + "\" (flat, equiangular)");
    o.detector = *shape;
  }
  if (!a.window.empty()) {
    const auto window = io::windowFromString(a.window);
    if (!window) throw io::InputError(out, "unknown --window \"" + a.window + "\" (ramp, shepp-logan, cosine, hann)");
    o.window = *window;
  }
  const std::string problem = io::ctOptionsProblem(o);
  if (!problem.empty()) throw io::InputError(out, problem);
  return o;
}

void writeCt(const std::string& out, const io::PhantomOptions& options, const CtArgs& a,
             const std::vector<const char*>& analytic) {
  if (!analytic.empty())
    throw io::InputError(out,
                         std::string(analytic.front()) + " does not apply with --ct (use --photons, --detector-blur)");
  const io::CtScanOptions scan = scanOptions(a, out);
  const auto t0 = std::chrono::steady_clock::now();
  io::ProgressBar progress(io::progressEnabled());
  try {
    io::writeCtPhantom(out, options, scan, &progress);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(out, e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr,
               "wrote %s, its .raw, %s and %s (%lldx%lldx%lld uint16, %d pores; CT: %d views, %s, %.0f photons, "
               "blur %.2f px, gain sigma %.4f) in %.1f s\n",
               out.c_str(), io::phantomTruthPath(out).c_str(), io::ctTruthMaskPath(out).c_str(),
               (long long)options.dims[0], (long long)options.dims[1], (long long)options.dims[2],
               io::effectivePoreCount(options), scan.views,
               scan.mono ? "mono" : (std::to_string(static_cast<int>(scan.kv)) + " kV").c_str(), scan.photons,
               scan.detectorBlur, scan.gainSigma, seconds);
}

}  // namespace

void addPhantomCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  auto options = std::make_shared<io::PhantomOptions>();
  auto dims = std::make_shared<std::vector<std::int64_t>>();
  auto ct = std::make_shared<CtArgs>();
  auto* cmd = app.add_subcommand(
      "phantom", "Write a casting-like uint16 phantom with internal pores of known size (.mhd + .raw + _truth.json)");
  cmd->add_option("out", *out, "The .mhd file to write")->required();
  cmd->add_option("--dims", *dims, "X Y Z (default 128 128 128)")->expected(3)->allow_extra_args(false);
  cmd->add_option("--seed", options->seed, "Random seed for the pores and the noise");
  auto* noise =
      cmd->add_option("--noise", options->noiseSigma, "Noise standard deviation in grey values (not with --ct)")
          ->check(CLI::NonNegativeNumber);
  auto* blur = cmd->add_option("--blur", options->blurSigma, "Point spread sigma in voxels (not with --ct)")
                   ->check(CLI::NonNegativeNumber);
  cmd->add_option("--pores", options->poreCount, "Number of pores (default: 40 per 128^3)");
  cmd->add_option("--spacing", options->spacing, "Voxel size in mm")->check(CLI::PositiveNumber);
  addCtOptions(cmd, *ct);
  cmd->callback([out, options, dims, ct, noise, blur] {
    if (!dims->empty()) options->dims = {(*dims)[0], (*dims)[1], (*dims)[2]};
    // The phantom's slab pool (std::threads in io/, which has no TBB) follows --threads, TBB's limit.
    options->threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    std::vector<const char*> analytic;
    if (noise->count()) analytic.push_back("--noise");
    if (blur->count()) analytic.push_back("--blur");
    if (ct->ct) return writeCt(*out, *options, *ct, analytic);
    if (!ct->given.empty() || ct->mono)
      throw io::InputError(*out, (ct->mono ? std::string("--mono") : ct->given.front()) + " needs --ct");
    io::ProgressBar progress(io::progressEnabled());
    io::writePhantom(*out, *options, &progress);
    std::fprintf(stderr, "wrote %s, its .raw and %s (%lldx%lldx%lld uint16, %d pores; %d threads)\n", out->c_str(),
                 io::phantomTruthPath(*out).c_str(), (long long)options->dims[0], (long long)options->dims[1],
                 (long long)options->dims[2], io::effectivePoreCount(*options), options->threads);
  });
}

}  // namespace ctvdb::cli
