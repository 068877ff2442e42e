// One way to cancel (issue 14, sparse/parallel_cancel.h): each long algorithm is interrupted
// while it runs, on a phantom big enough that its whole run takes seconds, and must throw
// io::Cancelled within 0.5 s of the interrupter saying stop (the contract, measured on a
// steady clock from the first `true` to the catch: the one timing assertion allowed), leaving
// nothing half-done behind: no result, no cache file, no partial chunk handed out, and a source
// that gives the uncancelled result when run again.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "io/phantom.h"
#include "sparse/feature_size.h"
#include "sparse/histogram.h"
#include "sparse/ingest.h"
#include "sparse/leaf_stats.h"
#include "sparse/lh.h"
#include "sparse/pore_defaults.h"
#include "sparse/pore_search.h"
#include "sparse/scan_cache.h"
#include "sparse/scan_chunks.h"
#include "sparse/vdb_file.h"
#include "tests/test_support.h"

using namespace ctvdb;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kMaxLatencySeconds = 0.5;

// Says stop from the first call at least `after` into stage `stage` (its start()) at or past
// `minPercent`, and on every call after that; records when it first said so. Thread-safe.
class CancelDuring : public io::Interrupter {
 public:
  CancelDuring(std::string stage, std::chrono::milliseconds after, int minPercent = 0)
      : stage_(std::move(stage)), after_(after), minPercent_(minPercent) {}
  void start(const char* name) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!armed_ && name && stage_ == name) {
      armed_ = true;
      began_ = Clock::now();
    }
  }
  bool wasInterrupted(int percent) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++calls_;
    if (stopped_) return true;
    if (!armed_ || Clock::now() - began_ < after_ || percent < minPercent_) return false;
    stopped_ = true;
    stoppedAt_ = Clock::now();
    return true;
  }
  bool stopped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stopped_;
  }
  // Seconds from the first `true` to now.
  double secondsSinceStop() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::chrono::duration<double>(Clock::now() - stoppedAt_).count();
  }

 private:
  std::string stage_;
  std::chrono::milliseconds after_;
  int minPercent_;
  mutable std::mutex mutex_;
  bool armed_ = false, stopped_ = false;
  Clock::time_point began_, stoppedAt_;
  std::int64_t calls_ = 0;
};

// Runs f, which must throw io::Cancelled after `cancel` said stop, within kMaxLatencySeconds.
template <typename F>
void expectCancelledPromptly(CancelDuring& cancel, F&& f, const std::string& what) {
  try {
    f();
  } catch (const io::Cancelled&) {
    const double latency = cancel.secondsSinceStop();
    ASSERT_TRUE(cancel.stopped()) << what << ": Cancelled although the interrupter never said stop";
    EXPECT_LT(latency, kMaxLatencySeconds) << what;
    std::printf("[ cancel   ] %-44s %.3f s from the interrupt to the throw\n", what.c_str(), latency);
    return;
  }
  ADD_FAILURE() << what << ": ran to the end" << (cancel.stopped() ? " after the interrupter said stop" : "");
}

io::PhantomOptions bigPhantom() {
  io::PhantomOptions o;
  o.dims = {256, 256, 256};
  o.seed = 3;
  return o;
}

// The phantom, ingested once for the suite; LH with threshold 0 traces every voxel that is
// not exactly flat (tens of seconds), the other passes take a few tenths each.
class Cancel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    io::PhantomSource source(bigPhantom());
    volume_ = std::make_unique<sparse::Volume>(sparse::ingest(source));
    stats_ = std::make_unique<sparse::LeafStats>(sparse::computeLeafStats(*volume_));
    histograms_ = std::make_unique<sparse::Histograms>(sparse::computeHistograms(*volume_, stats_->gradientMax));
  }
  static void TearDownTestSuite() {
    histograms_.reset();
    stats_.reset();
    volume_.reset();
  }
  static const sparse::Volume& volume() { return *volume_; }
  static const sparse::LeafStats& stats() { return *stats_; }
  static const sparse::Histograms& histograms() { return *histograms_; }

  static inline std::unique_ptr<sparse::Volume> volume_;
  static inline std::unique_ptr<sparse::LeafStats> stats_;
  static inline std::unique_ptr<sparse::Histograms> histograms_;
};

// A source under another name: the Volume's sourcePath, where its cache goes.
class NamedSource : public io::SliceSource {
 public:
  NamedSource(io::SliceSource& source, std::string path) : source_(source), path_(std::move(path)) {}
  const io::ScanInfo& info() const override { return source_.info(); }
  const std::string& path() const override { return path_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override { source_.readSlices(z0, count, dst); }

 private:
  io::SliceSource& source_;
  std::string path_;
};

sparse::LhOptions everyVoxelTraced() {
  sparse::LhOptions o;
  o.homogeneityThreshold = 0.0;
  return o;
}

}  // namespace

TEST_F(Cancel, Ingest) {
  io::PhantomSource source(bigPhantom());
  CancelDuring cancel("Reading scan", std::chrono::milliseconds(100));
  expectCancelledPromptly(cancel, [&] { (void)sparse::ingest(source, {}, &cancel); }, "ingest");
}

TEST_F(Cancel, LeafStatisticsAndHistograms) {
  CancelDuring inStats("Leaf statistics", std::chrono::milliseconds(20));
  expectCancelledPromptly(inStats, [&] { (void)sparse::computeLeafStats(volume(), &inStats); }, "leaf statistics");
  CancelDuring inHist("Histograms", std::chrono::milliseconds(20));
  expectCancelledPromptly(inHist, [&] { (void)sparse::computeHistograms(volume(), stats().gradientMax, &inHist); },
                          "histograms");
}

TEST_F(Cancel, AnalysisStoresNoCache) {
  test::TempDir tmp;
  // The phantom again, as if read from a file in tmp (the cache goes beside it).
  io::PhantomSource phantom(bigPhantom());
  NamedSource named(phantom, tmp.file("scan.raw"));
  const sparse::Volume v = sparse::ingest(named);
  const sparse::ScanCache cache(true, false);
  CancelDuring cancel("Histograms", std::chrono::milliseconds(20));
  expectCancelledPromptly(cancel, [&] { (void)sparse::analyzeScan(v, cache, &cancel); }, "analysis (cache)");
  EXPECT_FALSE(test::fileExists(sparse::ScanCache::besidePath(v)));
  EXPECT_FALSE(cache.load(v).has_value());
}

TEST_F(Cancel, Lh) {
  CancelDuring cancel("LH values", std::chrono::milliseconds(100));
  expectCancelledPromptly(cancel, [&] { (void)sparse::computeLh(volume(), everyVoxelTraced(), &cancel, &histograms()); },
                          "LH (every voxel traced)");
}

TEST_F(Cancel, ChunkedLhHandsOutOnlyWholeChunks) {
  const auto chunks = sparse::memoryChunks(volume());
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(volume().info(), 4);  // 32 slices a chunk
  ASSERT_EQ(plan.chunks.size(), 8u);
  const sparse::LhOptions o;  // the derived threshold: a few tenths of a second a chunk
  struct Part {
    std::int64_t z0, z1, traced;
  };
  auto collect = [&](std::vector<Part>& parts, io::Interrupter* progress) {
    (void)sparse::computeLh(*chunks, plan, o, histograms(), progress,
                            [&](const sparse::LhVolume& part, std::int64_t z0, std::int64_t z1) {
                              parts.push_back({z0, z1, part.tracedVoxels()});
                            });
  };
  std::vector<Part> whole, handedOut;
  const auto t0 = Clock::now();
  collect(whole, nullptr);
  ASSERT_EQ(whole.size(), plan.chunks.size());
  // The cancel falls in the third chunk, whatever the machine's speed.
  const auto chunkTime = (Clock::now() - t0) / static_cast<int>(plan.chunks.size());
  CancelDuring cancel("LH values", std::chrono::duration_cast<std::chrono::milliseconds>(chunkTime * 5 / 2));
  expectCancelledPromptly(cancel, [&] { collect(handedOut, &cancel); }, "LH over chunks");
  ASSERT_LT(handedOut.size(), plan.chunks.size());
  // Every chunk handed out is whole: its own slices and the traces of the uncancelled pass.
  for (std::size_t c = 0; c < handedOut.size(); ++c) {
    EXPECT_EQ(handedOut[c].z0, whole[c].z0);
    EXPECT_EQ(handedOut[c].z1, whole[c].z1);
    EXPECT_EQ(handedOut[c].traced, whole[c].traced) << "chunk " << c;
  }
}

TEST_F(Cancel, FeatureSizeInEachPhase) {
  const sparse::PoreSettings s = sparse::derivePoreSettings(histograms(), volume().scan().voxelCount());
  // Regions inside blocks (0-30 %), the merge across block faces (30-70 %), the histogram (70-100 %).
  for (int phase : {0, 30, 70}) {
    CancelDuring cancel("Feature size", std::chrono::milliseconds(0), phase + 1);
    expectCancelledPromptly(cancel, [&] { (void)sparse::computeFeatureSize(volume(), stats(), s.features, &cancel); },
                            "feature size, phase from " + std::to_string(phase) + " %");
  }
}

TEST_F(Cancel, PoreSearchInEachStage) {
  const sparse::PoreSettings s = sparse::derivePoreSettings(histograms(), volume().scan().voxelCount());
  for (const char* stage : {"Measuring the noise", "Feature size", "Measuring pores"}) {
    CancelDuring cancel(stage, std::chrono::milliseconds(0), 1);
    expectCancelledPromptly(cancel, [&] { (void)sparse::searchPores(volume(), stats(), s, &cancel); },
                            std::string("pores, ") + stage);
  }
}

TEST_F(Cancel, ChunkedPassesOverAVdbLeaveTheSourceReusable) {
  test::TempDir tmp;
  const std::string path = tmp.file("scan.vdb");
  sparse::writeVolumeVdb(volume(), path, false);
  const auto chunks = sparse::vdbFileChunks(path);
  const sparse::ChunkPlan plan = sparse::fixedChunkPlan(chunks->header().info(), 2);
  CancelDuring inStats("Leaf statistics", std::chrono::milliseconds(50));
  expectCancelledPromptly(inStats, [&] { (void)sparse::computeLeafStats(*chunks, plan, &inStats); },
                          "leaf statistics over .vdb chunks");
  CancelDuring inHist("Histograms", std::chrono::milliseconds(50));
  expectCancelledPromptly(inHist, [&] { (void)sparse::computeHistograms(*chunks, plan, stats().gradientMax, &inHist); },
                          "histograms over .vdb chunks");
  // The same source, run to the end, gives the whole pass's results.
  const sparse::LeafStats again = sparse::computeLeafStats(*chunks, plan);
  EXPECT_TRUE(again == stats());
  EXPECT_TRUE(sparse::computeHistograms(*chunks, plan, again.gradientMax) == histograms());
}
