#include "ui/cli/render_options.h"

#include <stdexcept>

#include "io/input_error.h"

namespace ctvdb::cli {

void addRenderOptions(CLI::App& command, render::RenderRequest& args) {
  auto* tf = command.add_option("--tf", args.tfPath, "Transfer function file (.tf1d)");
  std::string presets;
  for (const auto& n : io::transferFunctionPresetNames()) presets += (presets.empty() ? "" : "|") + n;
  command.add_option("--preset", args.preset, "Transfer function preset: " + presets + " (default part)")->excludes(tf);
  command.add_option("--iso", args.iso, "Iso value, as read (default: midway between the air and material peaks)");
  command.add_option("--camera", args.camera, "AZIMUTH ELEVATION DISTANCE (degrees, degrees, box diagonals)")
      ->expected(3)
      ->allow_extra_args(false);
  command.add_option("--size", args.size, "W H in pixels (default 512 512)")->expected(2)->allow_extra_args(false);
  command.add_option("--step", args.step, "Sample step in voxels (default 1)")->check(CLI::PositiveNumber);
}

void checkRenderSize(const render::RenderRequest& args) {
  if (args.size.size() != 2 || args.size[0] < 1 || args.size[1] < 1) throw CLI::ValidationError("--size", "must be positive");
}

io::TransferFunction1D transferFunctionOption(const render::RenderRequest& args) {
  try {
    return render::renderTransferFunction(args);
  } catch (const std::invalid_argument& e) {  // an unknown preset; a bad file is an io::InputError already
    throw io::InputError("--preset", e.what());
  }
}

}  // namespace ctvdb::cli
