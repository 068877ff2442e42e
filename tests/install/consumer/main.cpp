// Uses an installed ctvdb: a phantom ingested into a sparse tree, its leaf statistics and
// histograms, and the raycaster's main shader unit read from the installed shaders. Prints what
// it found; exits 1 when the histogram does not count every voxel or the unit is missing.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>

#include "gpu/shader_composer.h"
#include "io/phantom.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"

int main() {
  using namespace ctvdb;
  io::PhantomOptions o;
  o.dims = {40, 36, 32};
  io::PhantomSource source(o);
  const sparse::Volume v = sparse::ingest(source);
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const sparse::Histograms h = sparse::computeHistograms(v, stats.gradientMax);
  const std::uint64_t counted = std::accumulate(h.density.begin(), h.density.end(), std::uint64_t{0});
  setenv("CTVDB_SHADERS", CTVDB_INSTALLED_SHADERS, 0);
  const std::string unit = gpu::readShaderUnit("raycast_main.frag.glsl");
  std::printf("voxels %lld, histogram counts %llu, leaves %lld, shaders %s, raycast_main.frag.glsl %zu bytes\n",
              static_cast<long long>(v.scan().voxelCount()), static_cast<unsigned long long>(counted),
              static_cast<long long>(v.leafCount()), gpu::shaderDirectory().c_str(), unit.size());
  return counted == static_cast<std::uint64_t>(v.scan().voxelCount()) && !unit.empty() ? 0 : 1;
}
