// What a frame is: the render mode, the camera, the quality knobs, the clip box. Shared by the GL
// raycaster, the CPU reference raycaster, the CLI and the viewer. No GL here.
//
// Conventions (both raycasters follow them exactly, so their images can be compared):
// - World space is the scan's: voxel (i,j,k) has its centre at origin + (i,j,k) * spacing; the
//   volume's box spans the voxel centres extended by half a voxel on each side.
// - The camera orbits the look-at point, the box centre + camera.target * spacing (target in index
//   voxels: the pan): azimuth about +Z from +X, elevation from the XY plane, at `distance` times the
//   box diagonal, looking at that point, up = +Z (or +Y when looking along Z), perspective with a
//   vertical field of view; one ray through each pixel centre.
// - Samples sit at t0 + (k + j) * step along the ray inside the (clipped) box, k = 0, 1, ..., with
//   j = 0, or the jitter offset in [0,1) of the pixel when jitter is on; step = stepVoxels times the
//   smallest spacing, in world units.
// - Density: trilinear in index space, indices clamped to the scan. Normalized density
//   t = (v - vmin) / (vmax - vmin) looks up the 1D TF's 256-entry table with linear
//   interpolation between entry centres (as GL_LINEAR does): u = t * 255/256 + 0.5/256.
// - Opacity correction: alpha' = 1 - (1 - alpha)^(stepVoxels). Front-to-back compositing, colour
//   premultiplied; stop when the accumulated alpha reaches earlyTermination.
// - Gradient: central differences of trilinear samples one voxel either side along each axis,
//   divided by 2 * spacing (world units). Normal = -gradient / |gradient|; a zero gradient has no
//   normal and the sample is lit by the ambient term only.
// - Phong with a headlight (light = view direction), two-sided:
//   colour = rgb * (ka + kd |n.l|) + ks |n.h|^shininess.
// - gm-modulated: alpha *= min(1, |gradient| / gradientMax), with the scan's gradientMax.
// - gm2d (thesis Höllt 2007 §3.3.2): each sample is classified by the 2D transfer function's
//   256 x 256 table (io::TransferFunction2D::lookupTable, straight RGBA, index gBin * 256 + dBin,
//   entries at the bin centres) at (normalized density t, |gradient| / gradientMax clamped to
//   [0,1]), bilinear with texel centres at the bin centres: texture coordinate = the normalized
//   value, so entry i sits at (i + 0.5) / 256 on each axis (clamped to the edge entries outside
//   [0.5/256, 255.5/256]). Unshaded (colour = LUT rgb) or, gm2d-shaded, Phong as dvr-shaded.
//   gradientMax <= 0: the gradient coordinate is 0. The illuminated clip layer only replaces the
//   shading normal; the classification always uses the sample's own gradient.
// - lh / lh-shaded (thesis §3.4.2): each sample is classified by the 2D table (as gm2d) at
//   (normalized first LH value, normalized second LH value), both normalized with the scan's
//   value range like the density and clamped to [0,1]; the LH values are sampled trilinearly
//   (indices clamped, like the density). Then GM modulation as gm-modulated (alpha *=
//   min(1, |density gradient| / gradientMax)) and, lh-shaded, Phong from the density gradient.
// - fs / fs-shaded (thesis §3.5.2): the feature-size volume is sampled NEAREST (the voxel of
//   round(index position), halves up, clamped to the scan). A sample whose tag is a size (tag > 0,
//   size bin 1..254) is classified by the 2D table at (normalized density, (sizeBin + 0.5) / 256),
//   the size bin's row centre; untagged and too-big samples by the 1D TF. GM modulation applies to
//   both; fs-shaded: Phong from the density gradient.
// - iso: the first sample with v >= isoValue, refined by `isoRefinement` bisection steps between it
//   and the previous sample; lit with Phong using the TF colour at isoValue (white without a TF),
//   opaque.
// - Illuminated clipping (thesis §3.2): when the ray enters through a face of the clip box, samples
//   within max(clipLayer, step) world units of that face use the face's outward normal instead of
//   the gradient.
// - Gradient operator (RenderParams::gradient): Central (the above) or Sobel: the 3x3x3 Sobel
//   operator on trilinear samples at the 26 offsets {-1,0,1}^3 \ 0 around the sample (index
//   space, indices clamped like the density): g_x = sum over dy,dz of w(dy) w(dz) (v(+1,dy,dz) -
//   v(-1,dy,dz)) / (16 * 2 * spacing_x), w(0) = 2, w(+-1) = 1 (so a linear ramp gives the central
//   difference), likewise for y and z. Every use of the gradient (shading, GM, gm2d) takes it.
// - Pre-integrated classification (RenderParams::preintegrated, dvr and dvr-shaded only; Engel et
//   al. 2001): sample k classifies the segment from sample k-1 to sample k (sample -1 is sample 0)
//   with gpu/preintegration.h's 256 x 256 table of the 1D TF for segments of stepVoxels voxels,
//   density linear along the segment; looked up bilinearly at (front, back) normalized densities,
//   entry i at i/255 on each axis like the 1D table. The table's colour is premultiplied and its
//   opacity already accounts for the step, so there is no opacity correction. dvr-shaded: colour
//   = C * (ka + kd d) + a * ks d^shininess (Phong of the premultiplied colour, d as below), with
//   the gradient at the segment's midpoint (at the sample for the first segment of a run).
// - The frame is composited over `background`, written RGBA8, top row first.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ctvdb::render {

enum class RenderMode { Iso, Dvr, DvrShaded, GmModulated, Gm2d, Gm2dShaded, Lh, LhShaded, Fs, FsShaded };
// Central differences of trilinear samples one voxel either side (on the fly: 6 fetches), the
// same differences precomputed per voxel into a second atlas (1 fetch, 8 bytes a voxel more:
// gpu/brick_atlas.h), or the 3x3x3 Sobel operator (26 fetches).
enum class GradientOperator { Central, Sobel, Precomputed };

// How a mode classifies a sample: what a new mode brings (README "Adding a render mode": a GLSL
// unit, its C++ part in gpu/raycast_classify_units.cpp and its part of the CPU reference).
enum class Classification {
  IsoSurface,     // iso: the first sample at or above the iso value, lit, opaque
  Tf1d,           // the 1D TF of the density
  DensityGradient, // gm2d (thesis §3.3.2): the 2D TF at (density, |gradient| / gradientMax)
  LhPair,         // lh (§3.4.2): the 2D TF at the (first, second) LH value
  FeatureSize,    // fs (§3.5.2): pores by the 2D TF at (density, size bin), the rest by the 1D TF
};

// The one table of the render modes: the CLI's list and help, the session's names, the shader
// units the GL raycaster composes (gpu/raycast_program.cpp) and the CPU reference's branches
// all come from it.
struct RenderModeInfo {
  RenderMode mode;
  const char* name;           // "dvr-shaded": the CLI's --mode, the session's render.mode
  Classification classification;
  bool shaded;                // Phong-lit (headlight)
  bool gmModulated;           // opacity x min(1, |gradient| / gradientMax)
  bool preintegrable;         // takes pre-integrated classification (RenderParams::preintegrated)
  const char* shadedVariant;  // the mode --shaded turns it into (nullptr: --shaded does not apply)
  const char* summary;        // one line for --help
};
const std::vector<RenderModeInfo>& renderModes();
const RenderModeInfo& modeInfo(RenderMode mode);
// The names, joined: "iso|dvr|..." with separator "|".
std::string renderModeNames(const char* separator = "|");

// "iso", "dvr", "dvr-shaded", "gm-modulated", "gm2d", "gm2d-shaded", "lh", "lh-shaded", "fs", "fs-shaded"
const char* toString(RenderMode mode);
bool parseRenderMode(const std::string& name, RenderMode* mode);
// Phong-lit modes: everything but dvr, gm2d, lh and fs (iso included).
inline bool isShaded(RenderMode mode) { return modeInfo(mode).shaded; }
// The modes classified by the 2D (density x gradient magnitude) transfer function.
inline bool isGm2d(RenderMode mode) { return modeInfo(mode).classification == Classification::DensityGradient; }
// The LH modes (thesis §3.4.2): classified by the 2D TF at (first, second) LH value.
inline bool isLh(RenderMode mode) { return modeInfo(mode).classification == Classification::LhPair; }
// The feature-size modes (thesis §3.5.2): pores by the 2D TF (density x size bin), the rest by the 1D TF.
inline bool isFs(RenderMode mode) { return modeInfo(mode).classification == Classification::FeatureSize; }

// "central", "sobel"
const char* toString(GradientOperator op);
bool parseGradientOperator(const std::string& name, GradientOperator* op);
// The modes pre-integrated classification applies to.
inline bool supportsPreintegration(RenderMode mode) { return modeInfo(mode).preintegrable; }

struct Camera {
  double azimuthDeg = 35.0;
  double elevationDeg = 25.0;
  double distance = 1.6;   // times the volume box's diagonal, from the look-at point
  double fovYDeg = 35.0;
  std::array<double, 3> target{0, 0, 0};  // look-at point's offset from the box centre, index voxels
};

struct ClipBox {
  bool enabled = false;
  std::array<double, 3> min{0, 0, 0};  // index space, in voxels (inclusive box of voxel centres)
  std::array<double, 3> max{0, 0, 0};
  double layer = 0.0;                  // world units of illuminated layer behind an entry face
  bool illuminated = true;
};

struct Lighting {
  double ka = 0.25, kd = 0.75, ks = 0.35, shininess = 24.0;
};

struct RenderParams {
  RenderMode mode = RenderMode::DvrShaded;
  int width = 512, height = 512;
  double stepVoxels = 1.0;
  double earlyTermination = 0.98;
  bool jitter = false;
  std::uint32_t jitterSeed = 1;
  double isoValue = 0.0;        // as read
  int isoRefinement = 8;
  bool skipping = true;         // empty-space skipping (GL); never changes the image
  GradientOperator gradient = GradientOperator::Central;
  bool preintegrated = false;   // pre-integrated 1D TF (dvr, dvr-shaded); ignored by other modes
  Camera camera;
  ClipBox clip;
  Lighting light;
  std::array<float, 4> background{0.0f, 0.0f, 0.0f, 1.0f};
};

}  // namespace ctvdb::render
