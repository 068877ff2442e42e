// The geometry of a frame, shared by the GL and the CPU raycaster so their rays agree: the
// volume's world box, the camera's eye and basis, a pixel's ray, the jitter hash. No GL here.
#pragma once
#include <array>
#include <cstdint>

#include "gpu/render_params.h"
#include "io/scan_info.h"

namespace ctvdb::gpu {

using Vec3 = std::array<double, 3>;

struct FrameGeometry {
  Vec3 boxMin, boxMax;       // world box: voxel centres +- half a voxel
  Vec3 eye;                  // camera position
  Vec3 forward, right, up;   // orthonormal camera basis
  double tanHalfFovY = 0, aspect = 1;
  int width = 1, height = 1;

  // The ray through the centre of pixel (x, y), y = 0 the top row: origin `eye`, unit direction.
  Vec3 rayDirection(int x, int y) const;
};

FrameGeometry frameGeometry(const io::ScanInfo& scan, const RenderParams& params);

// Ray/box intersection: false if missed; otherwise [t0, t1] with t0 >= 0. `entryAxis` is the
// axis (0..2) of the face the ray enters through and `entrySign` its outward normal's sign
// (-1 or +1), or entryAxis = -1 when the ray starts inside.
bool intersectBox(const Vec3& origin, const Vec3& dir, const Vec3& lo, const Vec3& hi, double* t0, double* t1,
                  int* entryAxis, int* entrySign);

// The jitter offset in [0,1) of pixel (x, y): PCG hash of x + y * width + seed * 0x9E3779B9,
// top 24 bits / 2^24. The GLSL unit shaders/jitter.glsl computes the same bits.
double jitterOffset(int x, int y, int width, std::uint32_t seed);
std::uint32_t pcgHash(std::uint32_t v);

}  // namespace ctvdb::gpu
