// The options `ctvdb render` and `ctvdb bench render` share, bound to render::RenderRequest
// (render/render_request.h: the transfer function, the iso value, the camera, the frame size,
// the step, and the defaults for a scan never seen before).
#pragma once
#include <CLI/CLI.hpp>

#include "render/render_request.h"

namespace ctvdb::cli {

// --tf, --preset (not both), --iso, --camera, --size, --step.
void addRenderOptions(CLI::App& command, render::RenderRequest& args);
// Throws CLI::ValidationError("--size", ...) unless the size is positive.
void checkRenderSize(const render::RenderRequest& args);
// The 1D transfer function of --tf or --preset, read before the scan is: a broken file throws
// io::InputError naming it, an unknown preset io::InputError("--preset", ...) (exit code 2).
io::TransferFunction1D transferFunctionOption(const render::RenderRequest& args);

}  // namespace ctvdb::cli
