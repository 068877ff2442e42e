#include "sparse/scan_request.h"

#include <cstdio>

#include "io/input_error.h"
#include "sparse/memory_budget.h"

namespace ctvdb::sparse {

LoadOptions loadOptions(const ScanRequest& r) {
  LoadOptions o;
  if (!r.dims.empty()) o.raw.dims = std::array<std::int64_t, 3>{r.dims[0], r.dims[1], r.dims[2]};
  if (!r.type.empty()) {
    o.raw.type = io::parseVoxelType(r.type);
    if (!o.raw.type) throw io::InputError(r.path, "unsupported voxel type \"" + r.type + "\" (uint8, int16, uint16, float32)");
  }
  if (!r.spacing.empty()) o.source.spacing = std::array<double, 3>{r.spacing[0], r.spacing[1], r.spacing[2]};
  if (!r.origin.empty()) o.source.origin = std::array<double, 3>{r.origin[0], r.origin[1], r.origin[2]};
  o.raw.endian = r.endian == "big" ? io::Endian::Big : io::Endian::Little;
  if (r.endianOverrides) o.source.endian = o.raw.endian;
  if (r.crop.size() == 6) o.source.subvolume.crop = std::array<std::int64_t, 6>{r.crop[0], r.crop[1], r.crop[2], r.crop[3], r.crop[4], r.crop[5]};
  if (r.cropWorld.size() == 6)
    o.source.subvolume.cropWorld = std::array<double, 6>{r.cropWorld[0], r.cropWorld[1], r.cropWorld[2],
                                                         r.cropWorld[3], r.cropWorld[4], r.cropWorld[5]};
  o.source.subvolume.downsample = r.downsample;
  o.source.series = r.series;
  o.raw.headerBytes = r.headerBytes;
  o.ingest.airBelow = r.air;
  o.ingest.quantize = r.quantize;
  using NF = IngestOptions::NonFinite;
  o.ingest.nonFinite = r.nonFinite == "zero" ? NF::Zero : r.nonFinite == "clamp" ? NF::Clamp : NF::Refuse;
  return o;
}

Volume loadVolume(const ScanRequest& request) {
  io::ProgressBar progress(io::progressEnabled());
  return loadScan(request.path, loadOptions(request), &progress);
}

ScanCache scanCache(const ScanRequest& request) { return ScanCache(!request.noCache, !request.noLod); }

std::int64_t memoryBudgetBytes(const ScanRequest& request) { return memoryBudgetBytes(request.memoryBudgetMb); }

OpenedScan openScanWithin(const ScanRequest& request, std::int64_t haloLayers) {
  io::ProgressBar progress(io::progressEnabled());
  OpenedScan s = openScanWithin(request.path, loadOptions(request), memoryBudgetBytes(request), &progress, haloLayers);
  if (!s.note.empty()) std::fprintf(stderr, "%s\n", s.note.c_str());
  return s;
}

}  // namespace ctvdb::sparse
