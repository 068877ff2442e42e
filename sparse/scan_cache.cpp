#include "sparse/scan_cache.h"
#include "sparse/volume_grid.h"

#include <xxhash.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic_file.h"
#include "io/sub_progress.h"
#include "sparse/lod_cache.h"
#include "sparse/lod_level.h"
#include "sparse/scan_chunks.h"

namespace ctvdb::sparse {
namespace {

constexpr char kMagic[8] = {'C', 'T', 'V', 'D', 'B', 'A', 'N', '1'};
constexpr std::uint64_t kFormatVersion = 1;

// The subvolume (--crop, --downsample) is part of the key: its voxels are already in the
// content hash, and its description keeps the caches of two cuts of one file apart.
std::uint64_t cacheKey(const Volume& volume) {
  const VolumeInfo& info = volume.info();
  struct {
    std::uint64_t content, version;
    double spacing[3];
    std::uint64_t subvolume;
  } key{info.contentHash, kFormatVersion, {info.scan.spacing[0], info.scan.spacing[1], info.scan.spacing[2]},
        XXH3_64bits(info.scan.subvolume.data(), info.scan.subvolume.size())};
  return XXH3_64bits(&key, sizeof(key));
}

class Writer {
 public:
  template <typename T>
  void pod(const T& v) { out_.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <typename T>
  void array(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t begin, std::size_t end) : s_(bytes), pos_(begin), end_(end) {}
  template <typename T>
  bool pod(T* v) {
    if (end_ - pos_ < sizeof(T)) return false;
    std::memcpy(v, s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  template <typename T>
  bool array(std::vector<T>* v, std::uint64_t expected) {
    std::uint64_t n = 0;
    if (!pod(&n) || n != expected || (end_ - pos_) / sizeof(T) < n) return false;
    v->resize(n);
    std::memcpy(v->data(), s_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool atEnd() const { return pos_ == end_; }

 private:
  const std::string& s_;
  std::size_t pos_, end_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A folder we may write to. Root passes access(W_OK) even where no write bit is set (as on the
// read-only shared data in CI), so the mode bits are checked as well.
bool writableFolder(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return false;
  return (st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) != 0 && ::access(dir.c_str(), W_OK) == 0;
}

}  // namespace

std::string serializeAnalysis(const Volume& volume, const ScanAnalysis& a) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.pod(cacheKey(volume));
  w.pod(a.stats.blocks);
  w.pod(a.stats.gradientMax);
  w.array(a.stats.minValue);
  w.array(a.stats.maxValue);
  w.array(a.stats.maxGradient);
  w.pod(a.histograms.valueMin);
  w.pod(a.histograms.valueMax);
  w.pod(a.histograms.gradientMax);
  w.array(a.histograms.density);
  w.array(a.histograms.densityGradient);
  const std::uint64_t checksum = XXH3_64bits(w.bytes().data(), w.bytes().size());
  w.pod(checksum);
  return w.bytes();
}

std::optional<ScanAnalysis> parseAnalysis(const Volume& volume, const std::string& bytes) {
  constexpr std::size_t kTrailer = sizeof(std::uint64_t);
  if (bytes.size() < sizeof(kMagic) + kTrailer || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) return std::nullopt;
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + bytes.size() - kTrailer, kTrailer);
  if (XXH3_64bits(bytes.data(), bytes.size() - kTrailer) != checksum) return std::nullopt;
  Reader r(bytes, sizeof(kMagic), bytes.size() - kTrailer);
  std::uint64_t key = 0;
  if (!r.pod(&key) || key != cacheKey(volume)) return std::nullopt;
  ScanAnalysis a;
  const std::int64_t blocks = volume.blockCount();
  constexpr std::uint64_t kBins = Histograms::kBins;
  if (!r.pod(&a.stats.blocks) || a.stats.size() != blocks || !r.pod(&a.stats.gradientMax) ||
      !r.array(&a.stats.minValue, blocks) || !r.array(&a.stats.maxValue, blocks) ||
      !r.array(&a.stats.maxGradient, blocks) || !r.pod(&a.histograms.valueMin) || !r.pod(&a.histograms.valueMax) ||
      !r.pod(&a.histograms.gradientMax) || !r.array(&a.histograms.density, kBins) ||
      !r.array(&a.histograms.densityGradient, kBins * kBins) || !r.atEnd())
    return std::nullopt;
  return a;
}

std::string ScanCache::besidePath(const Volume& volume) {
  std::string p = volume.info().sourcePath;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const std::string& sub = volume.info().scan.subvolume;
  if (sub.empty()) return p + ".ctvdb-cache";
  char tag[24];  // a cut of the file (--crop, --downsample) has a cache of its own
  std::snprintf(tag, sizeof(tag), ".%08llx", static_cast<unsigned long long>(XXH3_64bits(sub.data(), sub.size()) & 0xffffffffu));
  return p + tag + ".ctvdb-cache";
}

std::string ScanCache::userPath(const Volume& volume) {
  std::string base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) base = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) base = std::string(home) + "/.cache";
  else base = "/tmp";
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx", static_cast<unsigned long long>(cacheKey(volume)));
  return base + "/ctvdb/" + name + ".ctvdb-cache";
}

std::optional<ScanAnalysis> ScanCache::load(const Volume& volume) const {
  if (!enabled_ || volume.info().sourcePath.empty()) return std::nullopt;
  for (const std::string& path : {besidePath(volume), userPath(volume)}) {
    auto a = parseAnalysis(volume, readFile(path));
    if (a) {
      a->fromCache = true;
      a->cachePath = path;
      return a;
    }
  }
  return std::nullopt;
}

std::string ScanCache::store(const Volume& volume, const ScanAnalysis& analysis) const {
  if (!enabled_ || volume.info().sourcePath.empty()) return {};
  const std::string bytes = serializeAnalysis(volume, analysis);
  for (const std::string& path : {besidePath(volume), userPath(volume)}) {
    try {
      std::error_code ec;
      const std::filesystem::path dir = std::filesystem::path(path).parent_path();
      if (path != userPath(volume) && !writableFolder(dir.empty() ? "." : dir.string())) continue;
      std::filesystem::create_directories(dir, ec);
      io::writeFileAtomically(path, bytes);
      return path;
    } catch (const std::exception&) {
      // Read-only folder or full disk: try the next place; the cache is an optimisation only.
    }
  }
  std::fprintf(stderr, "warning: could not write the analysis cache for %s\n", volume.info().sourcePath.c_str());
  return {};
}

namespace {

// The levels of detail of a scan whose analysis was just computed, each stored as it is made:
// level 1 by `level1` (from the scan in memory, or window by window), the coarser ones each from
// the one before, in memory. A level already in the cache (the same content hash) is not built
// again: the next is built from it.
template <typename Level1Fn>
int storeLevels(const Volume& scan, const ScanCache& cache, io::Interrupter* progress, Level1Fn&& level1) {
  const int last = coarserLevelCount(scan.scan().dims);
  if (!cache.levels() || scan.info().sourcePath.empty() || last < 1) return 0;
  int stored = 0;
  bool started = false;
  Volume previous;
  for (int l = 1; l <= last; ++l) {
    if (auto cached = loadLodLevel(cache, scan, l)) {
      previous = std::move(*cached);
      continue;
    }
    if (progress && !started) progress->start("Levels of detail");
    started = true;
    // Level 1 is about 7/8 of the work.
    io::SubProgress sub(progress, l == 1 ? 0 : 88 + 12 * (l - 2) / last, l == 1 ? 88 : 88 + 12 * (l - 1) / last);
    Volume lod = l == 1 ? level1(sub.get()) : buildLodLevel(previous, sub.get());
    stored += !storeLodLevel(cache, scan, l, lod).empty();
    previous = std::move(lod);
  }
  if (progress && started) progress->end();
  return stored;
}

}  // namespace

ScanAnalysis analyzeScan(const Volume& volume, const ScanCache& cache, io::Interrupter* progress) {
  if (auto cached = cache.load(volume)) {
    // Levels missing from an earlier --no-lod or cancelled run are built now; present ones are only opened.
    cached->levelsStored = storeLevels(volume, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(volume, p); });
    return *cached;
  }
  ScanAnalysis a;
  a.stats = computeLeafStats(volume, progress);
  a.histograms = computeHistograms(volume, a.stats.gradientMax, progress);
  a.cachePath = cache.store(volume, a);
  a.levelsStored = storeLevels(volume, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(volume, p); });
  return a;
}

namespace {

// The leaf statistics streamed at ingest are in the analysis now (computed from them, or read from
// the cache): the scan's own copy would sit beside the analysis for the rest of the job (96 MB on
// an 8 GB scan). A later computeLeafStats of that Volume computes them from the tree instead.
void dropStreamedStats(ScanChunks& chunks) {
  if (chunks.inMemory()) chunks.header().impl().streamedStats.reset();
}

}  // namespace

ScanAnalysis analyzeScan(ScanChunks& chunks, const ChunkPlan& plan, const ScanCache& cache, io::Interrupter* progress) {
  const Volume& header = chunks.header();
  ScanAnalysis a;
  if (!chunks.complete()) {
    // Straight from a reader: the first pass learns the content hash the cache is keyed by.
    a.stats = computeLeafStats(chunks, plan, progress);
    if (auto cached = cache.load(header)) {
      cached->levelsStored =
          storeLevels(header, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(chunks, plan, p); });
      return *cached;
    }
    a.histograms = computeHistograms(chunks, plan, a.stats.gradientMax, progress);
    a.cachePath = cache.store(header, a);
    a.levelsStored = storeLevels(header, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(chunks, plan, p); });
    return a;
  }
  if (auto cached = cache.load(header)) {
    cached->levelsStored =
        storeLevels(header, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(chunks, plan, p); });
    dropStreamedStats(chunks);
    return *cached;
  }
  a.stats = computeLeafStats(chunks, plan, progress);
  a.histograms = computeHistograms(chunks, plan, a.stats.gradientMax, progress);
  a.cachePath = cache.store(header, a);
  a.levelsStored = storeLevels(header, cache, progress, [&](io::Interrupter* p) { return buildLodLevel(chunks, plan, p); });
  dropStreamedStats(chunks);
  return a;
}

}  // namespace ctvdb::sparse
