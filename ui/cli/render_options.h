// The options `ctvdb render` and `ctvdb bench render` share: the transfer function, the iso
// value, the camera, the frame size and the step, and the defaults for a scan never seen before
// (iso = the threshold midway between the air and material peaks, preset "part", a 3/4 view).
#pragma once
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "gpu/render_params.h"
#include "io/transfer_function_1d.h"
#include "sparse/scan_cache.h"

namespace ctvdb::cli {

struct RenderArgs {
  std::string tfPath;
  std::string preset = "part";
  std::optional<double> iso;
  std::vector<double> camera;  // azimuth elevation distance
  std::vector<int> size{512, 512};
  double step = 1.0;
};

// --tf, --preset, --iso, --camera, --size, --step.
void addRenderOptions(CLI::App& command, RenderArgs& args);
io::TransferFunction1D renderTransferFunction(const RenderArgs& args);
// The pore threshold between the histogram's air and material peaks.
double defaultIsoValue(const sparse::ScanAnalysis& analysis);
// Mode dvr-shaded; the args' camera, size, step and iso (or the default iso).
gpu::RenderParams renderParams(const RenderArgs& args, const sparse::ScanAnalysis& analysis);

}  // namespace ctvdb::cli
