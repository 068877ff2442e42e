// ctvdb bench ingest|histogram SCAN: ingest throughput and peak memory; tree histograms against
// a plain dense single-threaded loop of the same definition, in the same run.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "bench/benchmarks.h"
#include "bench/dense_histogram.h"
#include "bench/process_memory.h"
#include "io/open_scan.h"
#include "io/raw_reader.h"
#include "sparse/histogram.h"
#include "sparse/leaf_stats.h"
#include "sparse/load_scan.h"

namespace ctvdb::bench {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Reads a file once so the timed ingest reads from the page cache.
void warmPageCache(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buf(1 << 22);
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
  }
}

struct Timed {
  double seconds = 0, cpu = 0;
};

// Reads the scan through its reader, a slab (8 slices) at a time into one scratch slab, as ingest
// reads it: from whichever files the format keeps its voxels in (a header's data file, a TIFF
// stack). The first call warms the page cache; the second is the peer of the timed ingest.
Timed readThrough(const std::string& path, const sparse::ScanRequest& args) {
  if (io::detectScanFormat(path) == io::ScanFormat::Vdb) {
    warmPageCache(path);
    return {};
  }
  auto source = io::openScan(path, sparse::loadOptions(args).raw);
  const auto& s = source->info();
  std::vector<unsigned char> slab(static_cast<std::size_t>(s.sliceBytes() * 8));
  const double cpu0 = cpuSeconds();
  const auto t0 = Clock::now();
  for (std::int64_t z = 0; z < s.dims[2]; z += 8) source->readSlices(z, std::min<std::int64_t>(8, s.dims[2] - z), slab.data());
  return {secondsSince(t0), cpuSeconds() - cpu0};
}

void emit(const nlohmann::json& j, bool json) {
  if (json) {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  for (auto it = j.begin(); it != j.end(); ++it) std::printf("%-34s %s\n", it.key().c_str(), it.value().dump().c_str());
}

std::vector<float> denseCopy(const std::string& path, const sparse::ScanRequest& args) {
  auto source = io::openScan(path, sparse::loadOptions(args).raw);
  const auto& s = source->info();
  std::vector<float> out(static_cast<std::size_t>(s.voxelCount()));
  std::vector<unsigned char> slice(static_cast<std::size_t>(s.sliceBytes()));
  for (std::int64_t z = 0; z < s.dims[2]; ++z) {
    source->readSlices(z, 1, slice.data());
    float* dst = out.data() + z * s.sliceVoxels();
    for (std::int64_t i = 0; i < s.sliceVoxels(); ++i) {
      switch (s.type) {
        case io::VoxelType::UInt8: dst[i] = slice[i]; break;
        case io::VoxelType::Int16: dst[i] = reinterpret_cast<const std::int16_t*>(slice.data())[i]; break;
        case io::VoxelType::UInt16: dst[i] = reinterpret_cast<const std::uint16_t*>(slice.data())[i]; break;
        case io::VoxelType::Float32: dst[i] = reinterpret_cast<const float*>(slice.data())[i]; break;
      }
    }
  }
  return out;
}

// The same ingest once more, after the first tree is freed: the allocator hands out the pages it
// kept instead of fresh ones, which the kernel must zero on first touch (what a viewer opening
// another scan or a worker running many scans sees). The peak is the process's over both.
// One timed load of the scan: its wall and CPU seconds and minor page faults.
struct TimedIngest {
  sparse::Volume volume;
  double seconds = 0, cpu = 0;
  std::int64_t faults = 0;
};

TimedIngest timedIngest(const IngestBenchArgs& a) {
  const std::int64_t faults0 = minorPageFaults();
  const double cpu0 = cpuSeconds();
  const auto t0 = Clock::now();
  TimedIngest t;
  t.volume = sparse::loadScan(a.scan.path, sparse::loadOptions(a.scan));
  t.seconds = secondsSince(t0);
  t.cpu = cpuSeconds() - cpu0;
  t.faults = minorPageFaults() - faults0;
  return t;
}

nlohmann::json ingestIntoReusedMemory(const IngestBenchArgs& a, std::int64_t baseline) {
  const TimedIngest t = timedIngest(a);
  nlohmann::json j;
  j["seconds"] = t.seconds;
  j["ingest_MB_per_s"] = t.volume.denseBytes() / 1e6 / t.seconds;
  j["ingest_cpu_seconds"] = t.cpu;
  j["ingest_minor_page_faults"] = t.faults;
  j["peak_rss_bytes"] = peakResidentBytes();
  j["peak_over_tree"] = double(peakResidentBytes() - baseline) / double(t.volume.memoryBytes());
  return j;
}

}  // namespace

void benchIngest(const IngestBenchArgs& a) {
  // Warm the cache through the reader, time a plain read from the page cache (the peer), then
  // measure ingest's own time, CPU time and peak above the baseline. All of it through the page
  // cache: a cold raw file would otherwise be read past it (io/direct_read.h), warming nothing.
  io::setDefaultRawRead(io::RawRead::Cached);
  readThrough(a.scan.path, a.scan);
  const Timed read = readThrough(a.scan.path, a.scan);
  const std::int64_t baseline = currentResidentBytes();
  TimedIngest first = timedIngest(a);
  sparse::Volume& v = first.volume;
  const double seconds = first.seconds, cpu = first.cpu;
  const std::int64_t faults = first.faults;
  const std::int64_t peak = peakResidentBytes();
  nlohmann::json j;
  j["scan"] = a.scan.path;
  j["threads"] = threadsInForce();
  j["dense_bytes"] = v.denseBytes();
  j["seconds"] = seconds;
  j["ingest_MB_per_s"] = v.denseBytes() / 1e6 / seconds;
  j["ingest_cpu_seconds"] = cpu;
  j["ingest_cpu_seconds_per_GB"] = cpu / (v.denseBytes() / 1e9);
  j["ingest_minor_page_faults"] = faults;
  j["allocator"] = allocatorInUse();
  if (read.seconds > 0) {
    j["read_seconds"] = read.seconds;
    j["read_cpu_seconds"] = read.cpu;
    j["read_MB_per_s"] = v.denseBytes() / 1e6 / read.seconds;
    j["ingest_time_over_read_time"] = seconds / read.seconds;
  }
  j["tree_bytes"] = v.memoryBytes();
  j["baseline_rss_bytes"] = baseline;
  j["peak_rss_bytes"] = peak;
  j["peak_over_tree"] = double(peak - baseline) / double(v.memoryBytes());
  j["peak_over_raw_file"] = double(peak - baseline) / double(v.denseBytes());
  v = sparse::Volume();  // freed: its pages stay with the allocator
  j["reused"] = ingestIntoReusedMemory(a, baseline);
  j["reused"]["ingest_MB_per_s_over_first"] = j["reused"]["ingest_MB_per_s"].get<double>() / j["ingest_MB_per_s"].get<double>();
  emit(j, a.json);
}

void benchHistogram(const HistogramBenchArgs& a) {
  const sparse::Volume v = sparse::loadScan(a.scan.path, sparse::loadOptions(a.scan));
  const double voxels = static_cast<double>(v.scan().voxelCount());
  auto t0 = Clock::now();
  const sparse::LeafStats stats = sparse::computeLeafStats(v);
  const double statsSeconds = secondsSince(t0);
  t0 = Clock::now();
  const sparse::Histograms h = sparse::computeHistograms(v, stats.gradientMax);
  const double histSeconds = secondsSince(t0);
  nlohmann::json j;
  j["scan"] = a.scan.path;
  j["voxels"] = voxels;
  j["threads"] = threadsInForce();
  j["leaf_stats_seconds"] = statsSeconds;
  j["histogram_2d_seconds"] = histSeconds;
  j["histogram_2d_Mvoxels_per_s"] = voxels / histSeconds / 1e6;
  j["stats_plus_histogram_Mvoxels_per_s"] = voxels / (statsSeconds + histSeconds) / 1e6;
  if (!a.skipDense && v.info().storage != sparse::StorageType::Float) {
    const std::vector<float> dense = denseCopy(a.scan.path, a.scan);
    t0 = Clock::now();
    const DenseHistogram ref = denseHistogram2D(dense, v.scan().dims, v.scan().spacing, v.info().minValue, v.info().maxValue);
    const double denseSeconds = secondsSince(t0);
    j["dense_single_thread_seconds"] = denseSeconds;
    j["dense_single_thread_Mvoxels_per_s"] = voxels / denseSeconds / 1e6;
    j["speedup_tree_over_dense"] = denseSeconds / (statsSeconds + histSeconds);
    j["equal_to_dense"] = ref.counts == h.densityGradient && ref.gradientMax == h.gradientMax;
  }
  emit(j, a.json);
}

}  // namespace ctvdb::bench
