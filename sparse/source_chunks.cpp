// Chunks straight from a scan's reader (sparse/load_scan.h: sourceChunks).
#include <algorithm>
#include <cstring>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

#include "io/input_error.h"
#include "io/open_scan.h"
#include "sparse/freed_memory.h"
#include "sparse/ingest.h"
#include "sparse/leaf_layout.h"
#include "sparse/load_scan.h"
#include "sparse/slab_pipeline.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

// Keeps the last few 8-slice slabs read, so that a window whose halo overlaps the previous
// window does not read (or, for a compressed stream, inflate from the start) those slabs again.
// A seekable source (a raw file) keeps none: it reads them again from the page cache, and the
// budget keeps the memory (four slabs: 64 MB on 1024^2 uint16 slices, 256 MB on 2048^2).
class SlabCacheSource : public io::SliceSource {
 public:
  SlabCacheSource(io::SliceSourcePtr source, std::size_t keep)
      : source_(std::move(source)), keep_(source_->seekable() ? 0 : keep) {}
  bool seekable() const override { return source_->seekable(); }
  const io::ScanInfo& info() const override { return source_->info(); }
  io::SliceSource& uncached() { return *source_; }
  std::int64_t kept() const { return static_cast<std::int64_t>(keep_); }
  const std::string& path() const override { return source_->path(); }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    const std::size_t bytes = static_cast<std::size_t>(count * info().sliceBytes());
    for (const auto& s : slabs_)
      if (s.z0 == z0 && s.count == count) {
        std::memcpy(dst, s.data.data(), bytes);
        return;
      }
    source_->readSlices(z0, count, dst);
    if (keep_ == 0) return;
    if (slabs_.size() == keep_) slabs_.pop_front();
    const auto* p = static_cast<const unsigned char*>(dst);
    slabs_.push_back({z0, count, std::vector<unsigned char>(p, p + bytes)});
  }

 private:
  struct Slab {
    std::int64_t z0, count;
    std::vector<unsigned char> data;
  };
  io::SliceSourcePtr source_;
  std::size_t keep_;
  std::deque<Slab> slabs_;
};

class SourceChunks : public ScanChunks {
 public:
  SourceChunks(const std::string& path, const LoadOptions& options)
      : options_(options.ingest), source_(io::openScan(path, options.raw, options.source), 4), hash_(source_.info(), options_) {
    needsRange_ = source_.info().type == io::VoxelType::Float32 &&
                  (options_.quantize || options_.nonFinite == IngestOptions::NonFinite::Clamp);
    header_ = ingestSlices(source_, options_, 0, 0);  // no voxels: the types, the transform
    VolumeInfo& info = header_.impl().info;
    info.sourcePath = path;
    const io::ScanFormat format = io::detectScanFormat(path);
    info.sourceFormat = io::toString(format == io::ScanFormat::Unknown ? io::ScanFormat::Raw : format);
    info.minValue = std::numeric_limits<double>::infinity();
    info.maxValue = -std::numeric_limits<double>::infinity();
    layers_ = (info.scan.dims[2] + 7) / 8;
  }
  const Volume& header() const override { return header_; }
  bool inMemory() const override { return false; }
  bool complete() const override { return hashed_ == layers_; }
  // The slabs in flight: ingest's pipeline slots (sparse/slab_pipeline.h) and those the slab
  // cache keeps for halos (none for a seekable source).
  std::int64_t openBytes() const override {
    return (kSlabSlots + source_.kept()) * kLeafDim * source_.info().sliceBytes();
  }

  // A float scan with --quantize or --nonfinite clamp: a first pass over the reader, one slice in
  // memory, learns the range of the finite voxels (the quantization's step, the clamp's values)
  // and the NaN and Inf voxels, refused or reported here once for the whole scan.
  void prepare(io::Interrupter* progress) override {
    if (!needsRange_ || range_) return;
    const FloatRange range = scanFloatRange(source_.uncached(), progress);
    reportNonFinite(source_.path(), source_.info(), options_, range.nonFinite, range.firstNonFinite);
    range_ = range;
    Volume header = ingestSlices(source_, options_, 0, 0, *range_);  // the offset and scale
    header.impl().info.sourcePath = header_.info().sourcePath;
    header.impl().info.sourceFormat = header_.info().sourceFormat;
    header.impl().info.minValue = header_.info().minValue;
    header.impl().info.maxValue = header_.info().maxValue;
    // In place: callers hold references to the header's info across window() calls.
    header_.impl().grid = header.impl().grid;
    header_.impl().info = header.info();
  }

  Volume window(std::int64_t z0, std::int64_t z1) override { return read(z0, z1, nullptr); }
  // Once the scan has been read through (complete), only the selected blocks are built.
  Volume selectedWindow(std::int64_t z0, std::int64_t z1, const BlockSelection& only) override {
    return read(z0, z1, complete() ? &only : nullptr);
  }

 private:
  Volume read(std::int64_t z0, std::int64_t z1, const BlockSelection* only) {
    prepare(nullptr);
    returnFreedMemoryNearBudget();
    const auto& dims = header_.scan().dims;
    z0 = std::clamp<std::int64_t>(z0, 0, dims[2]);
    z1 = std::clamp<std::int64_t>(z1, z0, dims[2]);
    const bool learning = !complete();
    const SlabFn hashSlab = [&](std::int64_t bz, const void* data, std::size_t bytes) {
      if (bz == hashed_ && hashed_ < layers_) {  // every slab once, in z order
        hash_.update(data, bytes);
        ++hashed_;
      }
    };
    // The window's leaf statistics as its slabs go by (sparse/slab_stats.h), where they stream.
    std::unique_ptr<SlabStats> stats;
    if (!only && SlabStats::streams(source_.info(), options_.airBelow.has_value()))
      stats = SlabStats::create(source_.info(), z0 / 8, (z1 + 7) / 8);
    const SlabFn onSlab = [&](std::int64_t bz, const void* data, std::size_t bytes) {
      hashSlab(bz, data, bytes);
      if (stats) stats->add(bz, data);
    };
    Volume w = range_ ? ingestSlices(source_, options_, z0, z1, *range_, onSlab, nullptr, only)
                      : ingestSlices(source_, options_, z0, z1, onSlab, nullptr, only);
    if (stats) w.impl().streamedStats = std::make_shared<const LayerStats>(stats->finish());
    VolumeInfo& header = header_.impl().info;
    if (learning) {
      header.minValue = std::min(header.minValue, w.info().minValue);
      header.maxValue = std::max(header.maxValue, w.info().maxValue);
      if (w.info().quantizationError)  // the largest over the scan, as ingest records it
        header.quantizationError = std::max(header.quantizationError.value_or(0.0), *w.info().quantizationError);
      if (complete()) header.contentHash = hash_.digest();
    }
    // The window carries the scan's info (its range, once known), not its own slices'.
    const VolumeInfo own = w.info();
    w.impl().info = header;
    if (!complete()) {
      w.impl().info.minValue = own.minValue;
      w.impl().info.maxValue = own.maxValue;
    }
    return w;
  }

  IngestOptions options_;
  bool needsRange_ = false;
  std::optional<FloatRange> range_;
  SlabCacheSource source_;
  ContentHash hash_;
  Volume header_;
  std::int64_t layers_ = 0, hashed_ = 0;
};

}  // namespace

std::unique_ptr<ScanChunks> sourceChunks(const std::string& path, const LoadOptions& options) {
  return std::make_unique<SourceChunks>(path, options);
}

}  // namespace ctvdb::sparse
