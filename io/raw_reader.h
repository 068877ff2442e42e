// Headerless raw volumes, and the raw payload inside other formats (MHD, NRRD, VGI .vol).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "io/scan_info.h"
#include "io/slice_source.h"

namespace ctvdb::io {

struct RawOptions {
  std::optional<std::array<std::int64_t, 3>> dims;  // required unless the file name gives them
  std::optional<VoxelType> type;                    // required unless the file name gives it
  std::array<double, 3> spacing{1.0, 1.0, 1.0};
  Endian endian = Endian::Little;
  std::int64_t headerBytes = 0;
};

// Parses names like "engine_256x256x128_uint8.raw" into dims and type. Returns false if not found.
bool parseRawFileName(const std::string& path, std::array<std::int64_t, 3>* dims, VoxelType* type);

// How the voxels are read: Auto reads a file of 256 MB or more that is mostly not in the page
// cache past the cache (io/direct_read.h), anything else through it; Cached and Direct force one
// way (Direct falls back to the cache where the system refuses it).
enum class RawRead { Auto, Cached, Direct };
// What Auto means in this process from now on (Auto by default): `bench ingest`, which measures
// ingest from the page cache, sets Cached so that its warming read warms the cache.
void setDefaultRawRead(RawRead mode);

// Opens `dataFile` and checks that it holds exactly headerBytes + info.totalBytes() bytes
// (`exactSize`) or at least that many (!exactSize). `describedBy` names the header that
// described the data, for messages (may equal dataFile).
SliceSourcePtr openRawData(const std::string& dataFile, const ScanInfo& info, std::int64_t headerBytes,
                           Endian endian, bool exactSize = true, const std::string& describedBy = "",
                           RawRead mode = RawRead::Auto);

// A .raw file with RawOptions (dims and type from the options or from the file name).
SliceSourcePtr openRaw(const std::string& path, const RawOptions& options);

}  // namespace ctvdb::io
