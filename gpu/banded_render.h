// A frame drawn in bands of rows: the raycaster's draw under a scissor rectangle, one band after
// the other, each finished (glFinish) before the next is queued, of about `bandMs` of raster time
// each. A software renderer (Mesa's llvmpipe) rasterizes the scenes of every context of a screen
// in one queue, so another context's frame (the viewer's UI) waits for one band rather than for a
// whole image; and between bands the caller may give the frame up. The image is the same, bit for
// bit, as one GlRaycaster::render. A GL context must be current, with the raycaster's objects.
//
// A band's height comes from the costliest pixels seen so far (the rows outside the part cost
// next to nothing, the rows through it most): rows = bandMs / (msPerPixel * width), msPerPixel the
// largest of the prior and every finished band's, so a band never grows past the budget because
// the rows before it were cheap. The first band gets an eighth of the budget (BandCost::probe):
// the prior may be another view's, step's or mode's (a full-step frame after coarse ones
// overshot to 70-80 ms, which the viewer's UI waits for; gpu/draw_lock.h).
#pragma once
#include <functional>
#include <optional>

#include "gpu/draw_lock.h"
#include "gpu/gl_raycaster.h"
#include "io/progress.h"

namespace ctvdb::gpu {

struct BandCost {
  double msPerPixel = 2e-4;  // in: the prior (e.g. the last frame's); out: this frame's costliest band
  bool probe = true;         // the first band an eighth of the budget (a prior of the same kind of frame: false)
};

// Returns the image, or nothing when `stop` returned true between two bands; stop(percent) is
// told the percent of the rows drawn so far (below 100). `drawLock`, when given, is held for each
// band (drawn and finished) and released between them, when `stop` is asked (gpu/draw_lock.h).
std::optional<Image> renderInBands(GlRaycaster& raycaster, const render::RenderParams& params, double bandMs,
                                   BandCost& cost, const std::function<bool(int percent)>& stop = {},
                                   DrawLock* drawLock = nullptr);

// A frame that `interrupter` can stop (the batch and Python renders: Ctrl-C within a band, not
// after the whole frame): drawn in bands of about `bandMs`, the interrupter told the rows' percent
// between them (stage "Rendering"); throws io::Cancelled when it asks to stop. Without an
// interrupter, one GlRaycaster::render. The same image either way.
constexpr double kInterruptibleBandMs = 50.0;
Image renderInterruptible(GlRaycaster& raycaster, const render::RenderParams& params, io::Interrupter* interrupter,
                          double bandMs = kInterruptibleBandMs);

}  // namespace ctvdb::gpu
