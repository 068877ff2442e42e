// Small scans for the stability suite, built from a function of the voxel index through the
// normal ingest path (so tiles, leaves and the background come out as for a real scan).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/memory_source.h"
#include "sparse/ingest.h"

namespace ctvdb::test {

template <typename T, typename F>
sparse::Volume makeVolume(const std::array<std::int64_t, 3>& dims, io::VoxelType type, F&& value,
                          const std::array<double, 3>& spacing = {1.0, 1.0, 1.0}) {
  io::ScanInfo info;
  info.dims = dims;
  info.type = type;
  info.spacing = spacing;
  std::vector<T> v(static_cast<std::size_t>(info.voxelCount()));
  for (std::int64_t z = 0; z < dims[2]; ++z)
    for (std::int64_t y = 0; y < dims[1]; ++y)
      for (std::int64_t x = 0; x < dims[0]; ++x)
        v[static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x)] = static_cast<T>(value(x, y, z));
  io::MemorySource<T> source(info, std::move(v), "stability-scan");
  return sparse::ingest(source);
}

template <typename F>
sparse::Volume makeU16(const std::array<std::int64_t, 3>& dims, F&& value,
                       const std::array<double, 3>& spacing = {1.0, 1.0, 1.0}) {
  return makeVolume<std::uint16_t>(dims, io::VoxelType::UInt16, value, spacing);
}

template <typename F>
sparse::Volume makeFloat(const std::array<std::int64_t, 3>& dims, F&& value,
                         const std::array<double, 3>& spacing = {1.0, 1.0, 1.0}) {
  return makeVolume<float>(dims, io::VoxelType::Float32, value, spacing);
}

}  // namespace ctvdb::test
