// A CT scan held as an OpenVDB tree. This header keeps OpenVDB out of its includers: the grid
// itself is reached through sparse/volume_grid.h, which only sparse/ and gpu/ sources include.
//
// Storage is lossless: uint8 and uint16 stay as they are, int16 is offset by +32768 into uint16,
// float32 stays float. Constant 8^3 blocks become tiles; blocks equal to the background value are
// not stored at all. Spacing and origin live in the grid's transform.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "io/scan_info.h"

namespace ctvdb::sparse {

enum class StorageType { UInt8, UInt16, Float };
const char* toString(StorageType type);

struct VolumeInfo {
  io::ScanInfo scan;          // dims, type as read, spacing, origin
  StorageType storage = StorageType::UInt16;
  double offset = 0.0;        // value as read = (stored - offset) * scale (offset 32768 for int16)
  double scale = 1.0;         // 1 except for quantized float scans: the quantization step
  double minValue = 0.0;      // range of the values as read (before any offset)
  double maxValue = 0.0;
  std::optional<double> airBelow;  // values below this were clamped to the background (lossy)
  std::optional<double> quantizationError;  // float quantized to uint16: the largest error (lossy)
  std::uint64_t contentHash = 0;   // of the decoded voxels, the scan's geometry and the options
  std::string sourcePath;
  std::string sourceFormat;

  double toValue(double stored) const { return (stored - offset) * scale; }
  double toStored(double value) const { return value / scale + offset; }
};

class Volume {
 public:
  struct Impl;
  Volume();
  explicit Volume(std::shared_ptr<Impl> impl);
  ~Volume();
  Volume(const Volume&);
  Volume& operator=(const Volume&);

  const VolumeInfo& info() const;
  const io::ScanInfo& scan() const { return info().scan; }
  bool lossy() const { return info().airBelow.has_value() || info().quantizationError.has_value(); }

  std::int64_t leafCount() const;     // leaf nodes: 8^3 blocks with varying values
  std::int64_t tileBlockCount() const;  // 8^3 blocks held as constant, non-background tiles
  std::int64_t blockCount() const;    // 8^3 blocks covering the scan
  std::int64_t memoryBytes() const;   // the tree's memory
  std::int64_t denseBytes() const;    // the scan as a dense array of its own type
  double background() const;          // the background, as a value as read

  // The voxel at index (i,j,k), as read (offset removed). For tests and tools, not hot loops.
  double value(std::int64_t i, std::int64_t j, std::int64_t k) const;

  Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace ctvdb::sparse
