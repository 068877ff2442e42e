// A synthetic industrial CT scan of a casting with known pores, generated slice by slice on
// demand: an aluminium housing (rounded box on a filleted flange, a blind bore, mounting holes), a
// steel bushing in the bore, and gas pores of known size and place. Every voxel is computed
// analytically (signed distances, a Gaussian edge spread, beam-hardening cupping, a weak ring
// artefact, correlated noise from a counter-based hash), so any slab, in any order and on any
// number of threads, gives the same bytes for the same seed.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "io/phantom_geometry.h"
#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

// Nominal grey values (uint16) of the materials, before cupping, blur and noise.
struct PhantomMaterials {
  double air = 2000;
  double pore = 3000;  // gas pore: a little denser than the air outside
  double aluminium = 22000;
  double insert = 45000;  // steel
};

struct PhantomOptions {
  std::array<std::int64_t, 3> dims{128, 128, 128};
  std::uint64_t seed = 1;
  double noiseSigma = 900.0;     // grey values, standard deviation of the (correlated) noise
  double blurSigma = 0.8;        // voxels, the scanner's point spread (the voxel footprint is added)
  bool secondMaterial = true;    // the steel bushing; without it that region is aluminium
  int poreCount = -1;            // < 0: 40 per 128^3 voxels, scaling with the volume, at least 12
  double poreMinRadius = 0.8;    // voxels
  double poreMaxRadius = 8.0;    // voxels; capped at 7% of the smallest dimension
  double spacing = 1.0;          // world units (mm) per voxel, all axes
  double cupping = 0.04;         // beam hardening: relative density drop deep inside thick material
  double ringAmplitude = 150.0;  // grey values of the ring artefact around the Z axis; 0: none
  PhantomMaterials materials;
  int threads = 0;               // 0: all cores; the result never depends on it
};

// The pore count and radius range PhantomSource will actually use for these options.
int effectivePoreCount(const PhantomOptions& options);
double effectiveMaxRadius(const PhantomOptions& options);

class PhantomSource : public SliceSource {
 public:
  // Throws InputError for impossible dims, std::invalid_argument for negative sigmas or spacing.
  explicit PhantomSource(PhantomOptions options = {});
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }
  // Any range of slices, in any order; uint16 voxels, X fastest.
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override;

  const PhantomOptions& options() const { return options_; }
  const std::vector<PhantomPore>& pores() const { return pores_; }
  const PhantomMaterials& materials() const { return options_.materials; }
  const phantom::CastingGeometry& geometry() const { return geometry_; }
  // The edge spread in voxels: blurSigma combined with the voxel footprint.
  double edgeSigma() const { return sigma_; }

 private:
  class NoiseRows;
  void renderRows(std::int64_t z0, std::int64_t count, std::int64_t y0, std::int64_t y1, std::uint16_t* dst) const;
  void renderRow(std::int64_t y, std::int64_t z, const NoiseRows& noise, std::vector<double>& poreKeep,
                 std::uint16_t* row) const;
  void accumulatePores(std::int64_t y, std::int64_t z, std::vector<double>& poreKeep) const;
  double materialValue(const phantom::Vec3& p, double poreKeep) const;
  double edgeFraction(double distance) const;
  double poreFraction(const PhantomPore& pore, const phantom::Vec3& p) const;
  void indexPoresBySlice();
  void buildRingTable();
  int threadCount(std::int64_t rows) const;

  PhantomOptions options_;
  ScanInfo info_;
  std::string path_;
  phantom::CastingGeometry geometry_;
  std::vector<PhantomPore> pores_;
  std::vector<std::vector<int>> poresBySlice_;  // pores whose blurred extent touches slice z
  std::vector<float> ringTable_;                // grey offset per integer radius from the Z axis
  double sigma_ = 1;
};

// The ground truth as JSON: dims, spacing, seed, options, materials, pores, groups, conventions.
nlohmann::json phantomTruth(const PhantomSource& source);

// "<stem>_truth.json" beside "<stem>.mhd".
std::string phantomTruthPath(const std::string& mhdPath);

// Writes PATH.mhd + <stem>.raw (writeMetaImage) and <stem>_truth.json, each through AtomicFile.
// Throws OutputError, or Cancelled when the Interrupter asks.
void writePhantom(const std::string& mhdPath, const PhantomOptions& options, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
