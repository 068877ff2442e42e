#include "io/phantom.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/metaimage_writer.h"

namespace ctvdb::io {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEdgeCutoff = 6.0;  // sigmas beyond which an edge fraction is exactly 0 or 1
constexpr double kPoreCutoff = 5.0;  // sigmas beyond a pore's skin where it no longer shows
constexpr std::uint64_t kRingSalt = 0x52494E47ull;

using phantom::Vec3;

std::int64_t floorDiv2(std::int64_t v) { return v >= 0 ? v / 2 : -((-v + 1) / 2); }

// A ball of radius R blurred by an isotropic Gaussian sigma, at distance rho from its centre.
double blurredBall(double R, double rho, double sigma) {
  const double s2 = sigma * std::sqrt(2.0);
  if (rho < 1e-4 * sigma)
    return std::erf(R / s2) - std::sqrt(2.0 / kPi) * (R / sigma) * std::exp(-R * R / (2 * sigma * sigma));
  const double a = (R - rho) / s2, b = (R + rho) / s2;
  const double curvature = sigma / (rho * std::sqrt(2 * kPi)) * (std::exp(-b * b) - std::exp(-a * a));
  return std::clamp(0.5 * (std::erf(a) + std::erf(b)) + curvature, 0.0, 1.0);
}

std::uint16_t toGrey(double v) { return static_cast<std::uint16_t>(std::clamp(std::floor(v + 0.5), 0.0, 65535.0)); }

// Runs fn(begin, end) on `threads` fixed, contiguous parts of [0, n); rethrows the first failure.
template <typename Fn>
void forEachPart(std::int64_t n, int threads, Fn fn) {
  if (threads <= 1) return fn(std::int64_t{0}, n);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        fn(n * t / threads, n * (t + 1) / threads);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

// White noise for rows y0-1..y1 and x -1..nx of the planes z-1, z, z+1: the correlated noise of
// voxel (x,y,z) blends it with its 6 neighbours.
class PhantomSource::NoiseRows {
 public:
  NoiseRows(std::int64_t nx, std::int64_t y0, std::int64_t y1, std::uint64_t seed)
      : nx_(nx), y0_(y0), rows_(y1 - y0 + 2), seedKey_(phantom::noiseSeedKey(seed)) {
    for (auto& plane : planes_) plane.resize(static_cast<std::size_t>((nx + 2) * rows_));
  }

  void moveTo(std::int64_t z) {
    if (z == z_ + 1) {
      std::rotate(planes_.begin(), planes_.begin() + 1, planes_.end());
      fill(2, z + 1);
    } else if (z != z_) {
      for (int i = 0; i < 3; ++i) fill(i, z - 1 + i);
    }
    z_ = z;
  }

  // Unit-variance noise, correlated over the 6-neighbourhood.
  double at(std::int64_t x, std::int64_t y) const {
    const std::int64_t row = nx_ + 2;
    const std::int64_t i = (y - y0_ + 1) * row + (x + 1);
    const float* c = planes_[1].data();
    const double centre = c[i];
    const double around = c[i - 1] + c[i + 1] + c[i - row] + c[i + row] + planes_[0][static_cast<std::size_t>(i)] +
                          planes_[2][static_cast<std::size_t>(i)];
    return (centre + 0.5 * around) * kNorm;
  }

 private:
  static constexpr double kNorm = 0.63245553203367588;  // 1 / sqrt(1 + 6 * 0.25)

  void fill(int slot, std::int64_t z) {
    float* plane = planes_[static_cast<std::size_t>(slot)].data();
    for (std::int64_t r = 0; r < rows_; ++r) fillRow(plane + r * (nx_ + 2), y0_ - 1 + r, z);
  }
  void fillRow(float* row, std::int64_t y, std::int64_t z) const {
    for (std::int64_t pair = floorDiv2(-1); pair <= floorDiv2(nx_); ++pair) {
      double g[2];
      phantom::gaussianPair(phantom::voxelHash(seedKey_, pair, y, z), &g[0], &g[1]);
      for (int k = 0; k < 2; ++k) {
        const std::int64_t x = 2 * pair + k;
        if (x >= -1 && x <= nx_) row[x + 1] = static_cast<float>(g[k]);
      }
    }
  }

  std::int64_t nx_, y0_, rows_;
  std::uint64_t seedKey_;
  std::int64_t z_ = INT64_MIN / 2;
  std::array<std::vector<float>, 3> planes_;
};

int effectivePoreCount(const PhantomOptions& o) {
  if (o.poreCount >= 0) return o.poreCount;
  const double volume = static_cast<double>(o.dims[0]) * static_cast<double>(o.dims[1]) * static_cast<double>(o.dims[2]);
  return std::max(12, static_cast<int>(std::lround(40.0 * volume / (128.0 * 128.0 * 128.0))));
}

double effectiveMaxRadius(const PhantomOptions& o) {
  const double smallest = static_cast<double>(std::min({o.dims[0], o.dims[1], o.dims[2]}));
  return std::max(o.poreMinRadius, std::min(o.poreMaxRadius, 0.07 * smallest));
}

PhantomSource::PhantomSource(PhantomOptions options)
    : options_(std::move(options)), geometry_(options_.dims) {
  info_.dims = options_.dims;
  info_.type = VoxelType::UInt16;
  info_.spacing = {options_.spacing, options_.spacing, options_.spacing};
  path_ = "phantom(seed=" + std::to_string(options_.seed) + ", " + dimsString(options_.dims) + ")";
  validateScanInfo(path_, info_);
  if (!(options_.noiseSigma >= 0) || !(options_.blurSigma >= 0) || !(options_.poreMinRadius > 0))
    throw std::invalid_argument("phantom: noiseSigma and blurSigma must be >= 0, poreMinRadius > 0");
  sigma_ = std::sqrt(options_.blurSigma * options_.blurSigma + 1.0 / 12.0);

  phantom::PorePlacement placement;
  placement.count = effectivePoreCount(options_);
  placement.maxRadius = effectiveMaxRadius(options_);
  placement.minRadius = std::min(options_.poreMinRadius, placement.maxRadius);
  placement.seed = options_.seed;
  pores_ = phantom::placePores(geometry_, placement);
  indexPoresBySlice();
  buildRingTable();
}

void PhantomSource::indexPoresBySlice() {
  poresBySlice_.assign(static_cast<std::size_t>(info_.dims[2]), {});
  for (std::size_t i = 0; i < pores_.size(); ++i) {
    const double reach = pores_[i].radii[2] + kPoreCutoff * sigma_;
    const auto lo = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(pores_[i].center[2] - reach)));
    const auto hi = std::min<std::int64_t>(info_.dims[2] - 1,
                                           static_cast<std::int64_t>(std::floor(pores_[i].center[2] + reach)));
    for (std::int64_t z = lo; z <= hi; ++z) poresBySlice_[static_cast<std::size_t>(z)].push_back(static_cast<int>(i));
  }
}

// A few thin rings around the rotation (Z) axis, as a miscalibrated detector pixel leaves.
void PhantomSource::buildRingTable() {
  const double reach = std::hypot(static_cast<double>(info_.dims[0]), static_cast<double>(info_.dims[1])) / 2 + 2;
  ringTable_.assign(static_cast<std::size_t>(reach) + 1, 0.0f);
  for (std::size_t r = 0; r < ringTable_.size(); ++r) {
    const std::uint64_t h = phantom::mix64(options_.seed ^ kRingSalt ^ phantom::mix64(r));
    const double chance = static_cast<double>(h >> 40) * 0x1.0p-24;
    const double sign = (h & 1) ? 1.0 : -1.0;
    if (chance < 0.04) ringTable_[r] = static_cast<float>(sign * options_.ringAmplitude * (0.5 + 10 * chance));
  }
}

int PhantomSource::threadCount(std::int64_t rows) const {
  int threads = options_.threads > 0 ? options_.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, 64);
  return static_cast<int>(std::min<std::int64_t>(threads, rows));
}

void PhantomSource::readSlices(std::int64_t z0, std::int64_t count, void* dst) {
  if (z0 < 0 || count < 0 || z0 + count > info_.dims[2])
    throw InputError(path_, "slices " + std::to_string(z0) + "+" + std::to_string(count) + " are outside 0.." +
                                std::to_string(info_.dims[2] - 1));
  auto* out = static_cast<std::uint16_t*>(dst);
  const std::int64_t ny = info_.dims[1];
  forEachPart(ny, threadCount(ny), [&](std::int64_t y0, std::int64_t y1) {
    if (y1 > y0) renderRows(z0, count, y0, y1, out);
  });
}

void PhantomSource::renderRows(std::int64_t z0, std::int64_t count, std::int64_t y0, std::int64_t y1,
                               std::uint16_t* dst) const {
  const std::int64_t nx = info_.dims[0], ny = info_.dims[1];
  NoiseRows noise(nx, y0, y1, options_.seed);
  std::vector<double> poreKeep(static_cast<std::size_t>(nx));
  for (std::int64_t z = z0; z < z0 + count; ++z) {
    noise.moveTo(z);
    for (std::int64_t y = y0; y < y1; ++y) renderRow(y, z, noise, poreKeep, dst + ((z - z0) * ny + y) * nx);
  }
}

void PhantomSource::renderRow(std::int64_t y, std::int64_t z, const NoiseRows& noise, std::vector<double>& poreKeep,
                              std::uint16_t* row) const {
  const std::int64_t nx = info_.dims[0];
  const Vec3 &lo = geometry_.boundsMin(), &hi = geometry_.boundsMax();
  const double margin = kEdgeCutoff * sigma_ + 1;
  const double yd = static_cast<double>(y), zd = static_cast<double>(z);
  const bool rowMeetsPart = yd > lo.y - margin && yd < hi.y + margin && zd > lo.z - margin && zd < hi.z + margin;
  std::int64_t xBegin = nx, xEnd = nx;
  if (rowMeetsPart) {
    xBegin = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(lo.x - margin)), 0, nx);
    xEnd = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(hi.x + margin)), 0, nx);
    std::fill(poreKeep.begin(), poreKeep.end(), 1.0);
    accumulatePores(y, z, poreKeep);
  }
  const auto& m = options_.materials;
  const double axisX = (static_cast<double>(nx) - 1) / 2, axisY = (static_cast<double>(info_.dims[1]) - 1) / 2;
  for (std::int64_t x = 0; x < nx; ++x) {
    const double xd = static_cast<double>(x);
    double v = (x >= xBegin && x < xEnd) ? materialValue({xd, yd, zd}, poreKeep[static_cast<std::size_t>(x)]) : m.air;
    const double rx = xd - axisX, ry = yd - axisY;
    v += ringTable_[static_cast<std::size_t>(std::sqrt(rx * rx + ry * ry))];
    v += options_.noiseSigma * noise.at(x, y);
    row[x] = toGrey(v);
  }
}

// poreKeep[x] becomes the product of (1 - pore fraction) over the pores that reach voxel (x,y,z).
void PhantomSource::accumulatePores(std::int64_t y, std::int64_t z, std::vector<double>& poreKeep) const {
  const std::int64_t nx = info_.dims[0];
  const double yd = static_cast<double>(y), zd = static_cast<double>(z);
  for (int index : poresBySlice_[static_cast<std::size_t>(z)]) {
    const PhantomPore& pore = pores_[static_cast<std::size_t>(index)];
    const double pad = kPoreCutoff * sigma_;
    if (std::abs(yd - pore.center[1]) > pore.radii[1] + pad) continue;
    const auto x0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(pore.center[0] - pore.radii[0] - pad)));
    const auto x1 = std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>(std::floor(pore.center[0] + pore.radii[0] + pad)));
    for (std::int64_t x = x0; x <= x1; ++x)
      poreKeep[static_cast<std::size_t>(x)] *= 1.0 - poreFraction(pore, {static_cast<double>(x), yd, zd});
  }
}

double PhantomSource::edgeFraction(double d) const {
  if (d >= kEdgeCutoff * sigma_) return 0.0;
  if (d <= -kEdgeCutoff * sigma_) return 1.0;
  return 0.5 * std::erfc(d / (sigma_ * std::sqrt(2.0)));
}

// The blurred, partial-volume fraction of the pore at p. Spheres are exact (small ones lose
// contrast as in a real scan); ellipsoids use their approximate distance on the smallest axis.
double PhantomSource::poreFraction(const PhantomPore& pore, const Vec3& p) const {
  const double dx = p.x - pore.center[0], dy = p.y - pore.center[1], dz = p.z - pore.center[2];
  if (pore.shape == "sphere") return blurredBall(pore.radii[0], std::sqrt(dx * dx + dy * dy + dz * dz), sigma_);
  const double ax = dx / pore.radii[0], ay = dy / pore.radii[1], az = dz / pore.radii[2];
  const double k0 = std::sqrt(ax * ax + ay * ay + az * az);
  const double bx = ax / pore.radii[0], by = ay / pore.radii[1], bz = az / pore.radii[2];
  const double k1 = std::sqrt(bx * bx + by * by + bz * bz);
  const double rMin = pore.minRadius();
  const double d = k1 > 0 ? k0 * (k0 - 1.0) / k1 : -rMin;
  return blurredBall(rMin, std::max(0.0, rMin + d), sigma_);
}

// Air, blurred aluminium and insert, pores replacing aluminium; beam hardening lowers the
// density deep inside thick material.
double PhantomSource::materialValue(const Vec3& p, double poreKeep) const {
  const auto& m = options_.materials;
  const double solid = geometry_.solidDistance(p);
  const double solidFraction = edgeFraction(solid);
  if (solidFraction <= 0.0) return m.air;
  const double insertFraction = options_.secondMaterial ? edgeFraction(geometry_.insertDistance(p)) : 0.0;
  const double aluminiumFraction = std::max(0.0, solidFraction - insertFraction);
  const double depth = std::max(0.0, -solid);
  const double cup = 1.0 - options_.cupping * depth / (depth + geometry_.thicknessScale());
  const double poreFraction = 1.0 - poreKeep;
  return m.air +
         cup * ((m.aluminium - m.air) * aluminiumFraction * poreKeep + (m.insert - m.air) * insertFraction) +
         (m.pore - m.air) * aluminiumFraction * poreFraction;
}

// ---------------------------------------------------------------------------------------------
// Ground truth.

namespace {

constexpr const char* kConventions =
    "Index space: voxel (i,j,k) has its centre at (i,j,k); i = x varies fastest in the raw file, then y, "
    "then z. world = origin + index * spacing, origin (0,0,0). radii_voxels are the semi-axes along x, y, z "
    "(ellipsoids are axis-aligned). volume_voxels is the analytic volume of one pore; a group is one "
    "connected object (overlapping pores) and groups[].volume_voxels is the analytic volume of its union. "
    "distance_to_surface_voxels is the gap from the pore's bounding sphere to the nearest aluminium "
    "boundary (air or insert), a lower bound; near_surface means it is at most 3 voxels.";

nlohmann::json poreJson(const PhantomPore& p, double spacing) {
  const double s3 = spacing * spacing * spacing;
  return {{"id", p.id},
          {"group", p.group},
          {"shape", p.shape},
          {"center_index", p.center},
          {"center_world", {p.center[0] * spacing, p.center[1] * spacing, p.center[2] * spacing}},
          {"radii_voxels", p.radii},
          {"volume_voxels", p.volumeVoxels},
          {"volume_world", p.volumeVoxels * s3},
          {"equivalent_diameter_voxels", p.equivalentDiameter},
          {"near_surface", p.nearSurface},
          {"distance_to_surface_voxels", p.distanceToSurface}};
}

nlohmann::json groupsJson(const std::vector<PhantomPore>& pores, double spacing) {
  nlohmann::json groups = nlohmann::json::array();
  for (const PhantomPore& p : pores) {
    if (!groups.empty() && groups.back()["group"] == p.group) {
      groups.back()["pore_ids"].push_back(p.id);
      continue;
    }
    groups.push_back({{"group", p.group}, {"pore_ids", {p.id}}});
  }
  for (auto& g : groups) {
    const double v = phantom::groupVolume(pores, g["group"].get<int>());
    g["volume_voxels"] = v;
    g["volume_world"] = v * spacing * spacing * spacing;
    g["equivalent_diameter_voxels"] = 2.0 * std::cbrt(3.0 * v / (4.0 * kPi));
  }
  return groups;
}

nlohmann::json optionsJson(const PhantomOptions& o) {
  return {{"noise_sigma", o.noiseSigma},     {"blur_sigma", o.blurSigma},
          {"second_material", o.secondMaterial}, {"pore_count", o.poreCount},
          {"pore_min_radius", o.poreMinRadius}, {"pore_max_radius", o.poreMaxRadius},
          {"cupping", o.cupping},            {"ring_amplitude", o.ringAmplitude}};
}

}  // namespace

nlohmann::json phantomTruth(const PhantomSource& source) {
  const PhantomOptions& o = source.options();
  const auto& m = o.materials;
  nlohmann::json pores = nlohmann::json::array();
  for (const PhantomPore& p : source.pores()) pores.push_back(poreJson(p, o.spacing));
  return {{"generator", "ctvdb phantom"},
          {"conventions", kConventions},
          {"dims", o.dims},
          {"spacing", source.info().spacing},
          {"origin", source.info().origin},
          {"units", source.info().units},
          {"type", toString(source.info().type)},
          {"seed", o.seed},
          {"options", optionsJson(o)},
          {"edge_sigma_voxels", source.edgeSigma()},
          {"materials", {{"air", m.air}, {"pore", m.pore}, {"aluminium", m.aluminium},
                         {"insert", o.secondMaterial ? nlohmann::json(m.insert) : nlohmann::json(nullptr)}}},
          {"pores", pores},
          {"groups", groupsJson(source.pores(), o.spacing)}};
}

std::string phantomTruthPath(const std::string& mhdPath) {
  return metaImageStem(mhdPath) + "_truth.json";
}

void writePhantom(const std::string& mhdPath, const PhantomOptions& options, Interrupter* progress) {
  PhantomSource source(options);
  const std::string truth = phantomTruth(source).dump(2) + "\n";
  writeMetaImage(mhdPath, source, progress);
  writeFileAtomically(phantomTruthPath(mhdPath), truth);
}

}  // namespace ctvdb::io
