#include "io/slab_stream.h"

#include <algorithm>
#include <vector>

namespace ctvdb::io {

void streamLittleEndian(SliceSource& source, const ByteSink& sink, Interrupter* progress) {
  const ScanInfo& info = source.info();
  const std::int64_t nz = info.dims[2];
  const std::int64_t step = std::clamp<std::int64_t>((32ll << 20) / std::max<std::int64_t>(1, info.sliceBytes()), 1, nz);
  const std::size_t elementBytes = bytesPerVoxel(info.type);
  std::vector<unsigned char> slab(static_cast<std::size_t>(step * info.sliceBytes()));
  for (std::int64_t z = 0; z < nz; z += step) {
    const std::int64_t count = std::min(step, nz - z);
    const std::size_t bytes = static_cast<std::size_t>(count * info.sliceBytes());
    source.readSlices(z, count, slab.data());
    if (hostEndian() == Endian::Big && elementBytes > 1) swapBytes(slab.data(), bytes / elementBytes, elementBytes);
    sink(slab.data(), bytes);
    if (progress && progress->wasInterrupted(percentOf(z + count, nz))) throw Cancelled();
  }
}

}  // namespace ctvdb::io
