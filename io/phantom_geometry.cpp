#include "io/phantom_geometry.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ctvdb::io {

double PhantomPore::maxRadius() const { return std::max({radii[0], radii[1], radii[2]}); }
double PhantomPore::minRadius() const { return std::min({radii[0], radii[1], radii[2]}); }

namespace phantom {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kNoiseSalt = 0x4E4F495345ull;

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

double length2(double a, double b) { return std::sqrt(a * a + b * b); }
double length3(double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); }

// Exact distance to a box with half extents h whose edges are rounded by r.
double roundedBox(const Vec3& p, const Vec3& c, const Vec3& h, double r) {
  const double qx = std::abs(p.x - c.x) - (h.x - r);
  const double qy = std::abs(p.y - c.y) - (h.y - r);
  const double qz = std::abs(p.z - c.z) - (h.z - r);
  const double outside = length3(std::max(qx, 0.0), std::max(qy, 0.0), std::max(qz, 0.0));
  return outside + std::min(std::max({qx, qy, qz}), 0.0) - r;
}

// Exact distance to the 2D box |a| <= 0, |b| <= 0 given the per-axis excesses a and b.
double capped(double a, double b) {
  return length2(std::max(a, 0.0), std::max(b, 0.0)) + std::min(std::max(a, b), 0.0);
}

// Polynomial smooth minimum: a fillet of size k where the two shapes meet (Lipschitz 1).
double smoothUnion(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

double sphereVolume(const std::array<double, 3>& r) { return 4.0 / 3.0 * kPi * r[0] * r[1] * r[2]; }

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return length3(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

Vec3 toVec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

Random::Random(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = x = mix64(x);
}

std::uint64_t Random::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Random::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
double Random::logUniform(double lo, double hi) { return lo * std::exp(std::log(hi / lo) * uniform()); }

Vec3 Random::unitVector() {
  const double z = uniform(-1.0, 1.0);
  const double phi = uniform(0.0, 2.0 * kPi);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// ---------------------------------------------------------------------------------------------
// Noise.

std::uint64_t noiseSeedKey(std::uint64_t seed) { return phantom::mix64(phantom::mix64(seed ^ kNoiseSalt)); }
std::uint64_t voxelHash(std::uint64_t seedKey, std::int64_t x, std::int64_t y, std::int64_t z) {
  const std::uint64_t key = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  return phantom::mix64(phantom::mix64(key ^ seedKey));
}

namespace {

// log(u) for u in (0, 1], a polynomial in (m-1)/(m+1) on the mantissa: the same on every platform.
double portableLog(double u) {
  int e = 0;
  double m = std::frexp(u, &e);  // u = m * 2^e, m in [0.5, 1)
  if (m < 0.70710678118654752) {
    m *= 2;
    --e;
  }
  const double s = (m - 1) / (m + 1), s2 = s * s;  // |s| < 0.172
  const double series = s * (2 + s2 * (2.0 / 3 + s2 * (2.0 / 5 + s2 * (2.0 / 7 + s2 * (2.0 / 9 + s2 * (2.0 / 11))))));
  return e * 0.69314718055994531 + series;
}

// sin and cos of 2*pi*t for t in [0, 1): quadrant reduction and Taylor polynomials.
void portableSinCos(double t, double* sine, double* cosine) {
  const double q4 = t * 4;
  const int quadrant = static_cast<int>(q4) & 3;
  const double a = (q4 - std::floor(q4)) * (kPi / 2), a2 = a * a;
  constexpr double s3 = 1.0 / 6, s5 = 1.0 / 20, s7 = 1.0 / 42, s9 = 1.0 / 72, s11 = 1.0 / 110, s13 = 1.0 / 156;
  constexpr double c2 = 1.0 / 2, c4 = 1.0 / 12, c6 = 1.0 / 30, c8 = 1.0 / 56, c10 = 1.0 / 90, c12 = 1.0 / 132;
  const double s = a * (1 - a2 * s3 * (1 - a2 * s5 * (1 - a2 * s7 * (1 - a2 * s9 * (1 - a2 * s11 * (1 - a2 * s13))))));
  const double c = 1 - a2 * c2 * (1 - a2 * c4 * (1 - a2 * c6 * (1 - a2 * c8 * (1 - a2 * c10 * (1 - a2 * c12)))));
  const double sinTable[4] = {s, c, -s, -c}, cosTable[4] = {c, -s, -c, s};
  *sine = sinTable[quadrant];
  *cosine = cosTable[quadrant];
}

}  // namespace

void gaussianPair(std::uint64_t h, double* g0, double* g1) {
  const double u1 = (static_cast<double>(h >> 32) + 0.5) * 0x1.0p-32;
  const double u2 = (static_cast<double>(h & 0xFFFFFFFFull) + 0.5) * 0x1.0p-32;
  const double r = std::sqrt(-2.0 * portableLog(u1));
  double sine = 0, cosine = 0;
  portableSinCos(u2, &sine, &cosine);
  *g0 = r * cosine;
  *g1 = r * sine;
}

// ---------------------------------------------------------------------------------------------
// The casting.

CastingGeometry::CastingGeometry(const std::array<std::int64_t, 3>& dims) {
  const double nx = static_cast<double>(dims[0]), ny = static_cast<double>(dims[1]),
               nz = static_cast<double>(dims[2]);
  const double m = std::min({nx, ny, nz}), mxz = std::min(nx, nz);
  center_ = {(nx - 1) / 2, (ny - 1) / 2, (nz - 1) / 2};
  housingCenter_ = {center_.x, center_.y + 0.075 * ny, center_.z};
  housingHalf_ = {0.30 * nx, 0.305 * ny, 0.30 * nz};
  housingRounding_ = 0.06 * m;
  flangeCenter_ = {center_.x, center_.y - 0.23 * ny, center_.z};
  flangeHalf_ = {0.42 * nx, 0.05 * ny, 0.42 * nz};
  flangeRounding_ = 0.02 * m;
  fillet_ = 0.04 * m;
  boreRadius_ = 0.12 * mxz;
  boreEndY_ = center_.y + 0.10 * ny;
  holeRadius_ = 0.035 * mxz;
  holeOffsetX_ = 0.36 * nx;
  holeOffsetZ_ = 0.36 * nz;
  bushingOuter_ = boreRadius_ + 0.035 * mxz;
  bushingCenterY_ = center_.y - 0.01 * ny;
  bushingHalfY_ = 0.11 * ny;
  boundsMin_ = {center_.x - 0.42 * nx, center_.y - 0.28 * ny, center_.z - 0.42 * nz};
  boundsMax_ = {center_.x + 0.42 * nx, center_.y + 0.38 * ny, center_.z + 0.42 * nz};
  thicknessScale_ = 0.08 * m;
}

double CastingGeometry::bodyDistance(const Vec3& p) const {
  const double housing = roundedBox(p, housingCenter_, housingHalf_, housingRounding_);
  const double flange = roundedBox(p, flangeCenter_, flangeHalf_, flangeRounding_);
  return smoothUnion(housing, flange, fillet_);
}

bool CastingGeometry::inFillet(const Vec3& p) const {
  const double housing = roundedBox(p, housingCenter_, housingHalf_, housingRounding_);
  const double flange = roundedBox(p, flangeCenter_, flangeHalf_, flangeRounding_);
  return std::abs(housing - flange) < fillet_;
}

double CastingGeometry::holesDistance(const Vec3& p) const {
  const double dx = p.x - center_.x, dz = p.z - center_.z;
  const double bore = capped(length2(dx, dz) - boreRadius_, p.y - boreEndY_);
  const double hole = length2(std::abs(dx) - holeOffsetX_, std::abs(dz) - holeOffsetZ_) - holeRadius_;
  return std::min(bore, hole);
}

double CastingGeometry::solidDistance(const Vec3& p) const {
  return std::max(bodyDistance(p), -holesDistance(p));
}

double CastingGeometry::insertDistance(const Vec3& p) const {
  const double r = length2(p.x - center_.x, p.z - center_.z);
  const double mid = (boreRadius_ + bushingOuter_) / 2, halfWall = (bushingOuter_ - boreRadius_) / 2;
  return capped(std::abs(r - mid) - halfWall, std::abs(p.y - bushingCenterY_) - bushingHalfY_);
}

double CastingGeometry::aluminiumDistance(const Vec3& p) const {
  return std::max(solidDistance(p), -insertDistance(p));
}

// ---------------------------------------------------------------------------------------------
// Pore placement.

namespace {

// Buckets pore centres so that "is this spot clear of the other groups" looks at neighbours only.
class PoreGrid {
 public:
  PoreGrid(double cell, const std::vector<PhantomPore>& pores) : cell_(cell), pores_(pores) {}

  bool isClear(const std::array<double, 3>& c, double radius, double gap) const {
    const auto k = cellOf(c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(k[0] + dx, k[1] + dy, k[2] + dz));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const PhantomPore& q = pores_[static_cast<std::size_t>(i)];
            if (distance(c, q.center) < radius + q.maxRadius() + gap) return false;
          }
        }
    return true;
  }
  void add(int index) {
    const auto k = cellOf(pores_[static_cast<std::size_t>(index)].center);
    cells_[key(k[0], k[1], k[2])].push_back(index);
  }

 private:
  std::array<std::int64_t, 3> cellOf(const std::array<double, 3>& c) const {
    return {static_cast<std::int64_t>(std::floor(c[0] / cell_)), static_cast<std::int64_t>(std::floor(c[1] / cell_)),
            static_cast<std::int64_t>(std::floor(c[2] / cell_))};
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto part = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return part(x) | (part(y) << 21) | (part(z) << 42);
  }
  double cell_;
  const std::vector<PhantomPore>& pores_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

// Stratified log-uniform radii in random order: the smallest and largest strata always occur.
std::vector<double> stratifiedRadii(int n, double lo, double hi, Random& rng) {
  std::vector<double> radii(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    const double q = (i + rng.uniform()) / n;
    radii[static_cast<std::size_t>(i)] = lo * std::exp(std::log(hi / lo) * q);
  }
  for (int i = n - 1; i > 0; --i)
    std::swap(radii[static_cast<std::size_t>(i)], radii[rng.next() % static_cast<std::uint64_t>(i + 1)]);
  return radii;
}

class Placer {
 public:
  Placer(const CastingGeometry& g, const PorePlacement& p)
      : geometry_(g), placement_(p), rng_(p.seed ^ 0x504F524553ull),
        grid_(2 * p.maxRadius + p.minGap + 1, pores_) {}

  void placeNearSurface(double r);
  void placePair(double r1);
  void placeSingle(double r);
  std::vector<PhantomPore> result();

 private:
  static constexpr int kAttempts = 4000;
  std::array<double, 3> randomPoint() {
    const Vec3 &lo = geometry_.boundsMin(), &hi = geometry_.boundsMax();
    return {rng_.uniform(lo.x, hi.x), rng_.uniform(lo.y, hi.y), rng_.uniform(lo.z, hi.z)};
  }
  double depth(const std::array<double, 3>& c) const { return -geometry_.aluminiumDistance(toVec(c)); }
  bool fitsDeep(const std::array<double, 3>& c, double r) const {
    return depth(c) >= r + placement_.minGap && grid_.isClear(c, r, placement_.minGap);
  }
  void add(const std::string& shape, const std::array<double, 3>& c, const std::array<double, 3>& radii, int group) {
    PhantomPore pore;
    pore.id = static_cast<int>(pores_.size()) + 1;
    pore.group = group;
    pore.shape = shape;
    pore.center = c;
    pore.radii = radii;
    pores_.push_back(pore);
    grid_.add(pore.id - 1);
  }

  const CastingGeometry& geometry_;
  PorePlacement placement_;
  Random rng_;
  std::vector<PhantomPore> pores_;
  PoreGrid grid_;
  int groups_ = 0;
};

// A sphere whose skin lies 1-3 voxels under the casting's surface (air side), away from the insert.
void Placer::placeNearSurface(double r) {
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const auto c = randomPoint();
    const Vec3 p = toVec(c);
    const double gap = -geometry_.solidDistance(p) - r;
    if (gap < 1.0 || gap > kNearSurfaceVoxels || geometry_.inFillet(p)) continue;
    if (geometry_.insertDistance(p) < r + placement_.minGap) continue;
    if (!grid_.isClear(c, r, placement_.minGap)) continue;
    add("sphere", c, {r, r, r}, ++groups_);
    return;
  }
}

// Two overlapping spheres, one connected object.
void Placer::placePair(double r1) {
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const auto c1 = randomPoint();
    if (!fitsDeep(c1, r1)) continue;
    const double r2 = std::max(placement_.minRadius, r1 * rng_.uniform(0.5, 1.0));
    const Vec3 dir = rng_.unitVector();
    const double d = (r1 + r2) * rng_.uniform(0.55, 0.85);
    const std::array<double, 3> c2{c1[0] + dir.x * d, c1[1] + dir.y * d, c1[2] + dir.z * d};
    if (!fitsDeep(c2, r2)) continue;
    ++groups_;
    add("sphere", c1, {r1, r1, r1}, groups_);
    add("sphere", c2, {r2, r2, r2}, groups_);
    return;
  }
}

// A sphere, or an axis-aligned ellipsoid whose largest semi-axis is r, deep in the aluminium.
void Placer::placeSingle(double r) {
  const bool ellipsoid = rng_.uniform() < 0.25;
  std::array<double, 3> radii{r, r, r};
  if (ellipsoid) {
    const double lo = std::min(1.0, std::max(0.5, placement_.minRadius / r));
    radii = {r, r * rng_.uniform(lo, 1.0), r * rng_.uniform(lo, 1.0)};
    std::swap(radii[0], radii[rng_.next() % 3]);
  }
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const auto c = randomPoint();
    if (!fitsDeep(c, r)) continue;
    add(ellipsoid ? "ellipsoid" : "sphere", c, radii, ++groups_);
    return;
  }
}

std::vector<PhantomPore> Placer::result() {
  for (PhantomPore& pore : pores_) {
    pore.volumeVoxels = sphereVolume(pore.radii);
    pore.equivalentDiameter = 2.0 * std::cbrt(3.0 * pore.volumeVoxels / (4.0 * kPi));
    pore.distanceToSurface = depth(pore.center) - pore.maxRadius();
    pore.nearSurface = pore.distanceToSurface <= kNearSurfaceVoxels;
  }
  return std::move(pores_);
}

}  // namespace

std::vector<PhantomPore> placePores(const CastingGeometry& geometry, const PorePlacement& placement) {
  if (placement.count <= 0) return {};
  Random rng(placement.seed);
  const int pairs = std::max(1, static_cast<int>(std::lround(0.05 * placement.count)));
  const int near = std::max(1, static_cast<int>(std::lround(0.15 * placement.count)));
  const int entries = std::max(1, placement.count - pairs);
  const std::vector<double> radii = stratifiedRadii(entries, placement.minRadius, placement.maxRadius, rng);
  Placer placer(geometry, placement);
  for (int i = 0; i < entries; ++i) {
    const double r = radii[static_cast<std::size_t>(i)];
    if (i < near) placer.placeNearSurface(r);
    else if (i < near + pairs) placer.placePair(r);
    else placer.placeSingle(r);
  }
  return placer.result();
}

double groupVolume(const std::vector<PhantomPore>& pores, int group) {
  std::vector<const PhantomPore*> members;
  double sum = 0;
  for (const PhantomPore& p : pores)
    if (p.group == group) {
      members.push_back(&p);
      sum += p.volumeVoxels;
    }
  if (members.size() != 2) return sum;
  const double r1 = members[0]->radii[0], r2 = members[1]->radii[0];
  const double d = distance(members[0]->center, members[1]->center);
  if (d >= r1 + r2) return sum;
  if (d <= std::abs(r1 - r2)) return std::max(members[0]->volumeVoxels, members[1]->volumeVoxels);
  const double lens = kPi * (r1 + r2 - d) * (r1 + r2 - d) * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) /
                      (12 * d);
  return sum - lens;
}

}  // namespace phantom
}  // namespace ctvdb::io
