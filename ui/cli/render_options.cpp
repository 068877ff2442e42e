#include "ui/cli/render_options.h"

#include "sparse/material_levels.h"

namespace ctvdb::cli {

void addRenderOptions(CLI::App& command, RenderArgs& args) {
  command.add_option("--tf", args.tfPath, "Transfer function file (.tf1d)");
  std::string presets;
  for (const auto& n : io::transferFunctionPresetNames()) presets += (presets.empty() ? "" : "|") + n;
  command.add_option("--preset", args.preset, "Transfer function preset: " + presets + " (default part)");
  command.add_option("--iso", args.iso, "Iso value, as read (default: midway between the air and material peaks)");
  command.add_option("--camera", args.camera, "AZIMUTH ELEVATION DISTANCE (degrees, degrees, box diagonals)")
      ->expected(3)
      ->allow_extra_args(false);
  command.add_option("--size", args.size, "W H in pixels (default 512 512)")->expected(2)->allow_extra_args(false);
  command.add_option("--step", args.step, "Sample step in voxels (default 1)")->check(CLI::PositiveNumber);
}

io::TransferFunction1D renderTransferFunction(const RenderArgs& args) {
  if (!args.tfPath.empty()) return io::readTransferFunction1D(args.tfPath);
  return io::transferFunctionPreset(args.preset);
}

double defaultIsoValue(const sparse::ScanAnalysis& analysis) {
  const sparse::MaterialLevels levels = sparse::findMaterialLevels(analysis.histograms);
  if (!levels.thresholds.empty()) return levels.thresholds.front();
  return 0.5 * (analysis.histograms.valueMin + analysis.histograms.valueMax);
}

gpu::RenderParams renderParams(const RenderArgs& args, const sparse::ScanAnalysis& analysis) {
  gpu::RenderParams p;
  p.width = args.size[0];
  p.height = args.size[1];
  if (p.width < 1 || p.height < 1) throw CLI::ValidationError("--size", "must be positive");
  p.stepVoxels = args.step;
  p.isoValue = args.iso ? *args.iso : defaultIsoValue(analysis);
  if (args.camera.size() == 3) {
    p.camera.azimuthDeg = args.camera[0];
    p.camera.elevationDeg = args.camera[1];
    p.camera.distance = args.camera[2];
  }
  return p;
}

}  // namespace ctvdb::cli
