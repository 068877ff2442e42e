#include "sparse/ingest.h"

#include <xxhash.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "io/input_error.h"
#include "sparse/ingest_typed.h"

namespace ctvdb::sparse {
namespace {

std::string nonFiniteMessage(const io::ScanInfo& scan, std::int64_t count, std::int64_t first) {
  const std::int64_t nx = scan.dims[0], ny = scan.dims[1];
  return std::to_string(count) + " voxels are NaN or Inf; the first is at (" + std::to_string(first % nx) + ", " +
         std::to_string((first / nx) % ny) + ", " + std::to_string(first / (nx * ny)) + ")";
}

// What a float scan's range gives: the quantization's offset and scale, and the values stored for
// NaN, +Inf and -Inf when they are repaired.
struct FloatParams {
  double offset = 0.0, scale = 1.0;
  std::array<double, 3> repair{0.0, 0.0, 0.0};  // NaN, +Inf, -Inf
};

FloatParams floatParams(const IngestOptions& options, const FloatRange& r) {
  using NF = IngestOptions::NonFinite;
  FloatParams p;
  std::array<double, 2> range{r.lo, r.hi};
  if (options.nonFinite == NF::Clamp) p.repair = {range[0], range[1], range[0]};
  else if (options.nonFinite == NF::Zero && (range[0] > 0.0 || range[1] < 0.0)) range = {std::min(range[0], 0.0), std::max(range[1], 0.0)};  // zeros
  if (options.quantize) {
    p.scale = range[1] > range[0] ? (range[1] - range[0]) / 65535.0 : 1.0;
    p.offset = -range[0] / p.scale;
  }
  return p;
}

}  // namespace

ContentHash::ContentHash(const io::ScanInfo& scan, const IngestOptions& options) : state_(XXH3_createState()) {
  auto* s = static_cast<XXH3_state_t*>(state_);
  XXH3_64bits_reset(s);
  XXH3_64bits_update(s, &scan.dims, sizeof(scan.dims));
  const int typeCode = static_cast<int>(scan.type);
  XXH3_64bits_update(s, &typeCode, sizeof(typeCode));
  if (options.airBelow) XXH3_64bits_update(s, &*options.airBelow, sizeof(double));
  if (options.quantize) XXH3_64bits_update(s, "quantized", 9);
  // Repaired NaN/Inf change the stored voxels; the repair values follow from the mode and the content.
  if (options.nonFinite != IngestOptions::NonFinite::Refuse) {
    const int mode = static_cast<int>(options.nonFinite);
    XXH3_64bits_update(s, &mode, sizeof(mode));
  }
}
ContentHash::~ContentHash() { XXH3_freeState(static_cast<XXH3_state_t*>(state_)); }
void ContentHash::update(const void* data, std::size_t bytes) {
  XXH3_64bits_update(static_cast<XXH3_state_t*>(state_), data, bytes);
}
std::uint64_t ContentHash::digest() const { return XXH3_64bits_digest(static_cast<XXH3_state_t*>(state_)); }

double defaultBackground(io::VoxelType) { return 0.0; }

void reportNonFinite(const std::string& path, const io::ScanInfo& scan, const IngestOptions& options,
                     std::int64_t count, std::int64_t first) {
  if (count <= 0) return;
  const std::string what = nonFiniteMessage(scan, count, first);
  if (options.nonFinite == IngestOptions::NonFinite::Refuse)
    throw io::InputError(path, what + " (--nonfinite zero|clamp repairs them)");
  std::fprintf(stderr, "warning: %s: %s; repaired (%s)\n", path.c_str(), what.c_str(),
               options.nonFinite == IngestOptions::NonFinite::Zero ? "set to 0"
                                                                   : "+Inf to the largest finite value, -Inf and NaN to the smallest");
}

FloatRange scanFloatRange(io::SliceSource& source, io::Interrupter* progress) {
  const io::ScanInfo& scan = source.info();
  io::validateScanInfo(source.path(), scan);
  if (scan.type != io::VoxelType::Float32) throw io::InputError(source.path(), "not a float scan: no float range");
  std::vector<float> slice(static_cast<std::size_t>(scan.sliceVoxels()));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  FloatRange r;
  if (progress) progress->start("Value range");
  for (std::int64_t z = 0; z < scan.dims[2]; ++z) {
    source.readSlices(z, 1, slice.data());
    for (std::size_t i = 0; i < slice.size(); ++i) {
      const double v = slice[i];
      if (!std::isfinite(v)) {
        if (r.nonFinite++ == 0) r.firstNonFinite = z * scan.sliceVoxels() + static_cast<std::int64_t>(i);
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (progress && progress->wasInterrupted(io::percentOf(z + 1, scan.dims[2]))) throw io::Cancelled();
  }
  if (progress) progress->end();
  if (lo <= hi) {
    r.lo = lo;
    r.hi = hi;
  }
  return r;
}

namespace {

Volume ingestRange(io::SliceSource& source, const IngestOptions& options, io::Interrupter* progress, std::int64_t bz0,
                   std::int64_t bz1, const SlabFn& onSlab, const FloatRange* known = nullptr,
                   const BlockSelection* only = nullptr) {
  constexpr std::array<double, 3> kNoRepair{0.0, 0.0, 0.0};
  initializeGrids();
  switch (source.info().type) {
    case io::VoxelType::UInt8:
      return ingestTyped<std::uint8_t, UInt8Grid>(source, options, progress, 0.0, 1.0, bz0, bz1, onSlab, kNoRepair, true,
                                                  only);
    case io::VoxelType::Int16:
      return ingestTyped<std::int16_t, UInt16Grid>(source, options, progress, 32768.0, 1.0, bz0, bz1, onSlab, kNoRepair, true,
                                                  only);
    case io::VoxelType::UInt16:
      return ingestTyped<std::uint16_t, UInt16Grid>(source, options, progress, 0.0, 1.0, bz0, bz1, onSlab, kNoRepair, true,
                                                  only);
    case io::VoxelType::Float32: {
      using NF = IngestOptions::NonFinite;
      const bool wholeScan = bz0 == 0 && bz1 >= (source.info().dims[2] + 7) / 8;
      const bool headerOnly = bz1 <= bz0;  // no voxels: the grid type and transform only
      const bool needsRange = options.quantize || options.nonFinite == NF::Clamp;
      if (needsRange && !wholeScan && !headerOnly && !known)
        throw io::InputError(source.path(), std::string(options.quantize ? "--quantize" : "--nonfinite clamp") +
                                                " needs the whole scan's range: it cannot be read in chunks");
      FloatParams p;
      if (needsRange && known) {
        p = floatParams(options, *known);
      } else if (needsRange && !headerOnly) {
        const FloatRange range = scanFloatRange(source, progress);
        if (options.nonFinite == NF::Refuse)  // throws, with the whole scan's count
          reportNonFinite(source.path(), source.info(), options, range.nonFinite, range.firstNonFinite);
        p = floatParams(options, range);
      }
      // With a known range the caller reports the repairs, once for the whole scan.
      const bool report = !known;
      if (options.quantize)
        return ingestTyped<float, UInt16Grid>(source, options, progress, p.offset, p.scale, bz0, bz1, onSlab, p.repair,
                                              report, only);
      return ingestTyped<float, FloatGrid>(source, options, progress, 0.0, 1.0, bz0, bz1, onSlab, p.repair, report,
                                             only);
    }
  }
  throw io::InputError(source.path(), "unsupported voxel type");
}

}  // namespace

Volume ingest(io::SliceSource& source, const IngestOptions& options, io::Interrupter* progress) {
  return ingestRange(source, options, progress, 0, (source.info().dims[2] + 7) / 8, {});
}

Volume ingestSlices(io::SliceSource& source, const IngestOptions& options, std::int64_t z0, std::int64_t z1,
                    const SlabFn& onSlab, io::Interrupter* progress, const BlockSelection* only) {
  return ingestRange(source, options, progress, z0 / 8, (z1 + 7) / 8, onSlab, nullptr, only);
}

Volume ingestSlices(io::SliceSource& source, const IngestOptions& options, std::int64_t z0, std::int64_t z1,
                    const FloatRange& range, const SlabFn& onSlab, io::Interrupter* progress,
                    const BlockSelection* only) {
  return ingestRange(source, options, progress, z0 / 8, (z1 + 7) / 8, onSlab, &range, only);
}

}  // namespace ctvdb::sparse
