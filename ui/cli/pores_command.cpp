// ctvdb pores SCAN --vdb OUT.vdb --csv OUT.csv [--json OUT.json]: find, measure and export pores.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include "io/atomic_file.h"
#include "io/label_image_writer.h"
#include "sparse/histogram_image.h"
#include "sparse/pore_export.h"
#include "sparse/pore_search.h"
#include "sparse/porosity.h"
#include "sparse/histogram_csv.h"
#include "ui/cli/commands.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {
namespace {

struct PoreArgs {
  sparse::ScanRequest scan;
  std::string vdb, csv, json, histogram, regions, distribution, labels;
  std::optional<std::int64_t> minVoxels, maxVoxels;
  std::optional<double> threshold;
  std::optional<double> minSignificance;
  int connectivity = 6;
};


// The pore_id grid as a label image: each pore's voxels carry its id.
void writeLabels(const io::ScanInfo& scan, const std::vector<sparse::Pore>& pores, const std::string& path,
                 io::Interrupter* progress) {
  std::vector<io::LabelVoxel> labels;
  for (const auto& p : pores)
    for (const auto& v : p.voxelList)
      labels.push_back({(std::int64_t(v[2]) * scan.dims[1] + v[1]) * scan.dims[0] + v[0], static_cast<std::uint32_t>(p.id)});
  io::writeLabelImage(path, scan, std::move(labels), progress);
}

// The settings derived from the histograms, with the command line's overrides; says both.
sparse::PoreSettings poreSettings(const PoreArgs& a, const sparse::Histograms& histograms, std::int64_t voxels) {
  sparse::PoreSettings s = sparse::derivePoreSettings(histograms, voxels);
  std::fprintf(stderr, "derived: %s\n", s.explanation.c_str());
  if (a.threshold) sparse::setPoreThreshold(s, *a.threshold);
  if (a.minVoxels) sparse::setMinPoreVoxels(s, *a.minVoxels);
  if (a.maxVoxels) s.features.maxSize = *a.maxVoxels;
  else s.features.maxSize = std::max(s.features.maxSize, s.features.minSize);  // a given minimum raises the derived maximum
  s.features.connectivity26 = a.connectivity == 26;
  s.features.histogram = !a.histogram.empty();  // the density x feature-size histogram only when asked for
  s.minSignificance = a.minSignificance;
  std::fprintf(stderr, "using: pore threshold %.6g for the candidates, judged at local ISO %.0f %%, the surface at local ISO %.0f %%, min pore voxels %lld, max pore voxels %lld, %d-connected\n",
               s.features.thresholds[0], 100.0 * s.pores.detectionIsoFraction, 100.0 * s.pores.isoFraction, static_cast<long long>(s.features.minSize),
               static_cast<long long>(s.features.maxSize), a.connectivity);
  return s;
}

// The closing lines: the pores, their volume, the porosity, and each region's.
void printPoreSummary(const sparse::PoreSummary& summary, std::size_t poreCount, double volumeSum, const std::string& units,
                      double seconds) {
  const char* u = units.c_str();
  std::fprintf(stderr, "%zu pores, total pore volume %.6g %s^3, porosity %.4g %% of the part (%.6g %s^3), %.2f s\n",
               poreCount, volumeSum, u, summary.part.porosityPercent, summary.part.partVolume, u, seconds);
  for (const auto& r : summary.regions)
    std::fprintf(stderr, "  region %s: %d pores, porosity %.4g %% of %.6g %s^3, largest %.4g %s\n", r.name.c_str(),
                 r.poreCount, r.porosityPercent, r.partVolume, u, r.largestDiameter, u);
}

void runPores(const PoreArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool timing = std::getenv("CTVDB_TIMING") != nullptr;
  auto lap = [timing, last = t0](const char* name) mutable {  // CTVDB_TIMING: the job's stages' wall times
    const auto now = std::chrono::steady_clock::now();
    if (timing) std::fprintf(stderr, "  %s: %.2f s\n", name, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  sparse::OpenedScan scan = sparse::openScanWithin(a.scan);
  const sparse::Volume& volume = scan.chunks->header();
  const std::vector<sparse::RegionOfInterest> regions =
      a.regions.empty() ? std::vector<sparse::RegionOfInterest>{} : sparse::readRegions(a.regions, volume.scan());
  io::ProgressBar progress(io::progressEnabled());
  sparse::ScanAnalysis analysis = sparse::analyzeScan(*scan.chunks, scan.plan, sparse::scanCache(a.scan), &progress);
  lap("open and analyse (ingest, statistics, histograms)");
  if (analysis.levelsStored > 0) std::fprintf(stderr, "stored %d levels of detail in the cache\n", analysis.levelsStored);
  const sparse::PoreSettings s = poreSettings(a, analysis.histograms, volume.scan().voxelCount());
  sparse::PoreSearch search = sparse::searchPores(*scan.chunks, scan.plan, analysis.stats, s, &progress);
  lap("search");
  scan.chunks->releaseVoxels();  // the exports need the pores and labels, not the scan's tree
  analysis.stats = {};           // nor its blocks' statistics (12 MB a GB of scan)
  std::fprintf(stderr, "%s\n", search.describe().c_str());
  lap("the scan's tree let go of");
  if (timing)
    for (const auto& [name, seconds] : search.stageSeconds) std::fprintf(stderr, "  %s: %.2f s\n", name.c_str(), seconds);
  const sparse::FeatureSize& fs = search.features;
  const std::vector<sparse::Pore>& pores = search.pores;
  const sparse::PoreSummary summary = sparse::summarizePores(search, volume.scan(), regions);
  const std::size_t poreCount = pores.size();
  double volumeSum = 0;
  for (const auto& p : pores) volumeSum += p.volume;
  if (!a.labels.empty()) writeLabels(volume.scan(), pores, a.labels, &progress);
  if (!a.csv.empty()) sparse::writePoresCsv(volume, pores, a.csv);
  if (!a.json.empty()) sparse::writePoresJson(volume, search, summary, a.json);
  if (!a.distribution.empty()) io::writeFileAtomically(a.distribution, sparse::sizeDistributionCsv(summary.distribution));
  if (!a.histogram.empty()) {
    io::writeFileAtomically(a.histogram + "_fs.csv", sparse::histogram2dCsv(fs.histogram()));
    io::writePng(a.histogram + "_fs.png", sparse::histogramImage2D(fs.histogram(), {true, 0}));
  }
  // Last, as the last use of the pores' voxel lists: they are let go of beside the grids.
  lap("summary, CSV, JSON");
  if (!a.vdb.empty()) sparse::writePoresVdb(volume, fs, std::move(search.pores), search.settings, a.vdb, &progress);
  lap("vdb");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printPoreSummary(summary, poreCount, volumeSum, volume.scan().units, seconds);
}

}  // namespace

void addPoresCommand(CLI::App& app) {
  auto a = std::make_shared<PoreArgs>();
  auto* cmd = app.add_subcommand("pores", "Find pores by feature size, measure them, and export .vdb / CSV / JSON");
  addScanOptions(*cmd, a->scan);
  addLodOption(*cmd, a->scan);
  addMemoryBudgetOption(*cmd, a->scan);
  cmd->add_option("--vdb", a->vdb, "Write pore_id, feature_size (FloatGrids) and pores (BoolGrid)");
  cmd->add_option("--csv", a->csv, "Write one row per pore (see README for the columns)");
  cmd->add_option("--labels", a->labels,
                  "Write the pore ids as a label image (.mha or .nrrd; uint16, uint32 beyond 65535 pores) for 3D Slicer and ITK");
  cmd->add_option("--json", a->json, "Write the pores and the settings used as JSON");
  cmd->add_option("--regions", a->regions,
                  "Porosity per named box: JSON {\"regions\": [{\"name\": N, \"box\": [i0,j0,k0,i1,j1,k1]} or "
                  "\"box_world\": [x0,y0,z0,x1,y1,z1]]} (also in the JSON)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--distribution", a->distribution,
                  "Write the pore size distribution (count and volume per equivalent-diameter class) as CSV");
  cmd->add_option("--histogram", a->histogram, "Write PREFIX_fs.csv and PREFIX_fs.png: density x feature size");
  cmd->add_option("--min-pore-voxels", a->minVoxels, "Smaller regions stay untagged (default: from the noise level)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-pore-voxels", a->maxVoxels, "Larger regions are too big (default: 10240 or 0.1% of the scan)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threshold", a->threshold, "The pores' surface, a value as read: each pore is measured at the same fraction of the way from the gas to its local material level (default: midway, ISO 50 %); candidates are found, and judged (significance, cut), at the derived threshold");
  cmd->add_option("--min-significance", a->minSignificance,
                  "Keep pores at least this significant, in sigma (default: derived from the scan's empirical null so "
                  "that 0.5 false pores are expected in the whole scan, at least 3)");
  cmd->add_option("--connectivity", a->connectivity, "6 or 26")->check(CLI::IsMember({6, 26}));
  cmd->callback([a] {
    if (a->vdb.empty() && a->csv.empty() && a->json.empty() && a->distribution.empty() && a->labels.empty())
      throw CLI::ValidationError("pores", "give at least one of --vdb, --csv, --json, --distribution, --labels");
    if (!a->labels.empty()) io::checkLabelImagePath(a->labels);  // before the search
    if (a->minVoxels && a->maxVoxels && *a->minVoxels > *a->maxVoxels)
      throw CLI::ValidationError("--min-pore-voxels", "is above --max-pore-voxels");
    runPores(*a);
  });
}

}  // namespace ctvdb::cli
