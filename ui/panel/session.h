// A viewer session: the scan (path and load options), the 1D TF, the three 2D TFs (one per 2D mode),
// the 2D mode, the render mode and quality knobs, the camera (with its pan), the clip box and the
// histogram display. Saved as a documented JSON text file (nlohmann::json), written atomically.
//
// The format (version 1; every key but "ctvdb-session" and "scan.path" is optional and defaults
// to the value shown, so a hand-written session may be short; unknown keys are ignored):
//   {
//     "ctvdb-session": 1,                       // the format version; a newer one is refused
//     "scan": { "path": "part.mhd",             // relative: to the session file's folder
//               "dims": [], "type": "", "spacing": [], "endian": "little", "header_bytes": 0,
//                                              // raw options, as the CLI's --dims --type ...
//               "air": null, "no_cache": false, "quantize": false },
//     "render": { "mode": "dvr-shaded",         // render::toString(RenderMode)
//                 "step": 1.0, "coarse_step": 4.0,   // full step; step while the camera moves
//                 "early_termination": 0.98, "jitter": false, "jitter_seed": 1,
//                 "iso_value": 0.0, "iso_refinement": 8, "skipping": true,
//                 "gradient": "central",       // or "precomputed", "sobel" (absent: central)
//                 "background": [0, 0, 0, 1],
//                 "atlas_budget_mb": "auto",   // GPU brick atlas budget, MiB > 0, or "auto" (what
//                                              // the driver says, render/gpu_memory_budget.h); added in 1,
//                                              // absent in older files: "auto"
//                 "light": { "ka": 0.25, "kd": 0.75, "ks": 0.35, "shininess": 24 } },
//     "camera": { "azimuth": 35, "elevation": 25, "distance": 1.6, "fov_y": 35,
//                 "target": [0, 0, 0] },        // pan: offset from the box centre, index voxels
//     "clip": { "enabled": false, "min": [0,0,0], "max": [0,0,0], "layer": 0, "illuminated": true },
//     "tf1d": { "space": "normalized",          // or "values"
//               "points": [ [x, r, g, b, a], ... ] },   // as the .tf1d format, colours 0..1
//     "tf2d_mode": "gm",                        // "gm", "lh" or "fs"
//     "tf2d": { "gm": [ WIDGET, ... ], "lh": [ ... ], "fs": [ ... ] },   // bottom widget first
//     "histogram": { "colour": false, "cap_fraction": 0 },
//     "views": { "layout": "2x2",               // 2x2, 3d, axial, coronal, sagittal, oblique
//                "crosshair": null,             // [i, j, k]; null: the scan's centre
//                "overlay_pores": true, "colour_by": "size",   // or "significance"
//                "windows": { "axial": null, "coronal": null, "sagittal": null } }
//                                              // [low, high] as read; null: from the materials
//   }
//   WIDGET: { "kind": "solid"|"peak"|"gauss"|"free", "x": X, "y": Y, "w": W, "h": H,
//             "rgba": [r, g, b, a] }     // solid, peak, gauss; colours 0..1, box as .tf2d
//         or "rgba": [[r,g,b,a] x 4]     // free: upper-left, upper-right, lower-right, lower-left
// Numbers are written with full precision, so a session reads back exactly.
//
// Errors: io::InputError(file, problem) for a missing or unreadable file, broken JSON ("line L,
// column C: ..."), a missing or newer version, a missing scan path, or a value of the wrong type or
// out of range (the problem names the key, e.g. "camera.distance: must be a number > 0");
// io::OutputError when it cannot be written (an earlier file stays intact).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/render_params.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "ui/panel/histogram_view.h"
#include "ui/panel/slice_views.h"
#include "ui/panel/tf2d_mode.h"

namespace ctvdb::panel {

inline constexpr int kSessionVersion = 1;

struct SessionScan {
  std::string path;
  std::vector<std::int64_t> dims;  // empty: from the file
  std::string type;                // "": from the file
  std::vector<double> spacing;     // empty: from the file
  std::string endian = "little";
  std::int64_t headerBytes = 0;
  std::optional<double> air;
  bool noCache = false;
  bool quantize = false;
  bool operator==(const SessionScan& o) const;
};

// The slice views' part of a session (ui/panel/slice_views.h).
struct SessionViews {
  ViewLayout layout = ViewLayout::Grid;
  std::optional<std::array<std::int64_t, 3>> crosshair;  // none: the scan's centre
  bool overlayPores = true;
  PoreColouring colouring = PoreColouring::Size;
  std::array<std::optional<GreyWindow>, 3> windows;  // axial, coronal, sagittal; none: the materials'
  bool operator==(const SessionViews& o) const;
};

struct Session {
  SessionScan scan;
  // mode, stepVoxels, earlyTermination, jitter, jitterSeed, isoValue, isoRefinement, skipping, gradient,
  // camera (its target is the pan), clip, light, background. width and height are the window's business: not saved.
  render::RenderParams render;
  double coarseStep = 4.0;                  // progressive refinement's step while moving
  std::optional<double> atlasBudgetMb;      // the GPU atlas budget, MiB; none: "auto"
  // The pan, the same as render.camera.target (kept for callers that set it on its own): "camera.
  // target" is written from render.camera.target, or from this where that is zero; reading sets both.
  std::array<double, 3> cameraTarget{0, 0, 0};
  const std::array<double, 3>& target() const;  // the one that is written
  io::TransferFunction1D tf1d;
  Tf2dMode tf2dMode = Tf2dMode::GradientMagnitude;
  std::array<io::TransferFunction2D, kTf2dModeCount> tf2d;  // indexed by Tf2dMode
  HistogramViewOptions histogram;
  SessionViews views;

  bool operator==(const Session& o) const;  // every saved field
};

std::string formatSession(const Session& session);
// nameForErrors: the file, for messages.
Session parseSession(const std::string& text, const std::string& nameForErrors);
void writeSession(const std::string& path, const Session& session);  // atomic
Session readSession(const std::string& path);
// The scan path of a session read from sessionPath: a relative one is taken from the session
// file's folder.
std::string resolveScanPath(const Session& session, const std::string& sessionPath);

}  // namespace ctvdb::panel
