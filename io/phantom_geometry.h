// The shapes of the synthetic casting (io/phantom.h): signed distance functions for the aluminium
// housing, its bore, flange and fillets, and the steel bushing, plus the deterministic placement of
// the pores. Everything is in index space (voxel centres at integers) and scales with the dims.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ctvdb::io {

// One pore of the ground truth.
struct PhantomPore {
  int id = 0;
  int group = 0;                      // pores of one group overlap: one connected object
  std::string shape;                  // "sphere" or "ellipsoid" (axis-aligned)
  std::array<double, 3> center{};     // index space, voxel centres at integers
  std::array<double, 3> radii{};      // semi-axes along x, y, z in voxels
  double volumeVoxels = 0;            // analytic volume of this pore alone
  double equivalentDiameter = 0;      // of a sphere with volumeVoxels, in voxels
  bool nearSurface = false;           // distanceToSurface <= kNearSurfaceVoxels
  double distanceToSurface = 0;       // gap from the pore's bounding sphere to the nearest
                                      // aluminium boundary (air or insert), voxels; a lower bound
  double maxRadius() const;
  double minRadius() const;
};

constexpr double kNearSurfaceVoxels = 3.0;

namespace phantom {

struct Vec3 {
  double x, y, z;
};

// A deterministic PRNG (xoshiro256**, seeded through splitmix64): same numbers on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  double logUniform(double lo, double hi);
  Vec3 unitVector();

 private:
  std::uint64_t s_[4];
};

// The splitmix64 step and finaliser.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Counter-based noise: a hash of a voxel (pair) and the seed, reproducible in any order.
std::uint64_t noiseSeedKey(std::uint64_t seed);
std::uint64_t voxelHash(std::uint64_t seedKey, std::int64_t x, std::int64_t y, std::int64_t z);
// Two independent standard Gaussians from one hash (Box-Muller with portable log and sin/cos).
void gaussianPair(std::uint64_t hash, double* g0, double* g1);

// The casting: a rounded-box housing on a flange plate (filleted together), a blind bore along Y
// from the flange side into the housing (the solid block above it is the thick section), four
// mounting holes through the flange and a steel bushing lining the upper part of the bore.
// Distances are negative inside; they never overestimate the true distance.
class CastingGeometry {
 public:
  explicit CastingGeometry(const std::array<std::int64_t, 3>& dims);
  // The whole casting body, insert region included (its boundary is the part's outer skin and bore).
  double solidDistance(const Vec3& p) const;
  double insertDistance(const Vec3& p) const;
  // Aluminium alone: the solid minus the insert.
  double aluminiumDistance(const Vec3& p) const;
  // A box that holds the whole solid, index space.
  const Vec3& boundsMin() const { return boundsMin_; }
  const Vec3& boundsMax() const { return boundsMax_; }
  // A length for "thick material", for beam-hardening cupping.
  double thicknessScale() const { return thicknessScale_; }
  // True where the fillet blends housing and flange (distances there are only lower bounds).
  bool inFillet(const Vec3& p) const;

 private:
  double bodyDistance(const Vec3& p) const;
  double holesDistance(const Vec3& p) const;

  Vec3 center_{};
  Vec3 housingCenter_{}, housingHalf_{};
  Vec3 flangeCenter_{}, flangeHalf_{};
  double housingRounding_ = 0, flangeRounding_ = 0, fillet_ = 0;
  double boreRadius_ = 0, boreEndY_ = 0, holeRadius_ = 0, holeOffsetX_ = 0, holeOffsetZ_ = 0;
  double bushingOuter_ = 0, bushingCenterY_ = 0, bushingHalfY_ = 0;
  Vec3 boundsMin_{}, boundsMax_{};
  double thicknessScale_ = 1;
};

struct PorePlacement {
  int count = 40;
  double minRadius = 0.8, maxRadius = 8.0;  // log-uniform, stratified so both ends occur
  double minGap = 4.0;                      // between separate groups and from the boundary
  std::uint64_t seed = 1;
};

// Places pores inside the aluminium only: ~15% of them 1-3 voxels under the outer surface,
// ~10% in overlapping pairs, ~25% ellipsoids, the rest spheres apart from each other. Pores that
// find no room are dropped, so the result may hold fewer than `count`.
std::vector<PhantomPore> placePores(const CastingGeometry& geometry, const PorePlacement& placement);

// The analytic volume of a group's union (pairs are spheres; lens-corrected).
double groupVolume(const std::vector<PhantomPore>& pores, int group);

}  // namespace phantom
}  // namespace ctvdb::io
