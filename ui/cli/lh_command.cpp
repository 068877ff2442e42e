// ctvdb lh SCAN --out PREFIX: mirrored LH values (PREFIX.vdb) and the LH histogram
// (PREFIX_hist.csv, PREFIX_hist.png).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "io/atomic_file.h"
#include "sparse/histogram_image.h"
#include "sparse/lh.h"
#include "sparse/histogram_csv.h"
#include "ui/cli/commands.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

struct LhArgs {
  std::string prefix;
  std::optional<double> threshold;
  double step = 0.5;
  int maxSteps = 16;
  sparse::HistogramImageOptions image;
};

// The LH values computed, how long that took, and the files written ("PREFIX.vdb", or the
// chunks' files).
struct LhRun {
  std::optional<sparse::LhVolume> lh;
  double seconds = 0;
  std::string written;
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The whole scan in memory: PREFIX.vdb.
LhRun lhInMemory(const sparse::ScanRequest& args, const LhArgs& lh, const sparse::LhOptions& o, const sparse::Volume& v,
                 io::ProgressBar& progress) {
  std::optional<sparse::ScanAnalysis> analysis;
  if (!lh.threshold) analysis = sparse::analyzeScan(v, sparse::scanCache(args), &progress);
  if (analysis && analysis->levelsStored > 0)
    std::fprintf(stderr, "stored %d levels of detail in the cache\n", analysis->levelsStored);
  LhRun run;
  const auto t0 = std::chrono::steady_clock::now();
  run.lh = sparse::computeLh(v, o, &progress, analysis ? &analysis->histograms : nullptr);
  run.seconds = secondsSince(t0);
  run.written = lh.prefix + ".vdb";
  sparse::writeLhVdb(*run.lh, v, run.written, &progress);
  return run;
}

// Out of core: the histogram over all chunks, the LH values one .vdb per chunk, written while
// the chunk is in memory (PREFIX_zFIRST-LAST.vdb, slices inclusive).
LhRun lhOutOfCore(const sparse::ScanRequest& args, const LhArgs& lh, const sparse::LhOptions& o,
                  sparse::OpenedScan& scan, io::ProgressBar& progress) {
  const sparse::Volume& v = scan.chunks->header();
  const sparse::ScanAnalysis analysis = sparse::analyzeScan(*scan.chunks, scan.plan, sparse::scanCache(args), &progress);
  if (analysis.levelsStored > 0) std::fprintf(stderr, "stored %d levels of detail in the cache\n", analysis.levelsStored);
  LhRun run;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t files = 0;
  run.lh = sparse::computeLh(*scan.chunks, scan.plan, o, analysis.histograms, &progress,
                             [&](const sparse::LhVolume& part, std::int64_t z0, std::int64_t z1) {
                               char name[64];
                               std::snprintf(name, sizeof(name), "_z%05lld-%05lld.vdb", static_cast<long long>(z0),
                                             static_cast<long long>(z1 - 1));
                               sparse::writeLhVdb(part, v, lh.prefix + name);
                               ++files;
                             });
  run.seconds = secondsSince(t0);
  run.written = std::to_string(files) + " files " + lh.prefix + "_z*.vdb";
  return run;
}

}  // namespace

void addLhCommand(CLI::App& app) {
  auto args = std::make_shared<sparse::ScanRequest>();
  auto lh = std::make_shared<LhArgs>();
  auto* cmd = app.add_subcommand("lh", "Mirrored LH values (PREFIX.vdb) and the LH histogram (PREFIX_hist.csv, .png)");
  addScanOptions(*cmd, *args);
  addLodOption(*cmd, *args);
  addMemoryBudgetOption(*cmd, *args);
  cmd->add_option("--out", lh->prefix, "Output prefix: PREFIX.vdb, PREFIX_hist.csv, PREFIX_hist.png")->required();
  cmd->add_option("--threshold", lh->threshold,
                  "Homogeneity threshold, gradient magnitude in world units (default: max(3 x median, max/64))")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--step", lh->step, "Trace step in voxels")->check(CLI::PositiveNumber);
  cmd->add_option("--max-steps", lh->maxSteps, "Steps a trace takes at most")->check(CLI::Range(1, 100000));
  cmd->add_flag("--colour,--color", lh->image.colour, "Colour-code the PNG (purple = few ... red = many) on white");
  cmd->add_option("--cap", lh->image.cap, "Cap counts in the PNG at this (default: the 99th percentile of non-empty bins)");
  cmd->callback([args, lh] {
    sparse::LhOptions o;
    o.stepSize = lh->step;
    o.maxSteps = lh->maxSteps;
    if (lh->threshold) o.homogeneityThreshold = *lh->threshold;
    // The chunks are planned with the halo the traces read, so a long trace stays within the budget.
    sparse::OpenedScan scan = sparse::openScanWithin(*args, sparse::lhHaloLayers(o));
    const sparse::Volume& v = scan.chunks->header();
    io::ProgressBar progress(io::progressEnabled());
    const LhRun run = scan.plan.whole() ? lhInMemory(*args, *lh, o, v, progress) : lhOutOfCore(*args, *lh, o, scan, progress);
    const sparse::LhVolume& out = *run.lh;
    io::writeFileAtomically(lh->prefix + "_hist.csv", sparse::histogram2dCsv(out.histogram()));
    io::writePng(lh->prefix + "_hist.png", sparse::histogramImage2D(out.histogram(), lh->image));
    std::fprintf(stderr,
                 "threshold %g%s, step %g, max steps %d: %lld traced voxels of %lld, %lld traces at the limit or edge, "
                 "%.3f s (%.1f M voxels/s)\nwrote %s, %s_hist.csv, %s_hist.png\n",
                 out.threshold(), lh->threshold ? "" : " (derived)", out.stepSize(), out.maxSteps(),
                 static_cast<long long>(out.tracedVoxels()), static_cast<long long>(v.scan().voxelCount()),
                 static_cast<long long>(out.limitedTraces()), run.seconds,
                 static_cast<double>(v.scan().voxelCount()) / run.seconds / 1e6, run.written.c_str(), lh->prefix.c_str(),
                 lh->prefix.c_str());
  });
}

}  // namespace ctvdb::cli
