// The native side of ctvdb.find_pores and ctvdb.Pores (python/ctvdb/pores.py wraps them). The
// flow is `ctvdb pores`'s (ui/cli/pores_command.cpp): analysis, derived settings, the given
// overrides, the search, the summary; so Python gets the CLI's pores.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "native_pores.h"
#include "released_call.h"
#include "sparse/pore_columns.h"

namespace py = pybind11;

namespace ctvdb::python {
namespace {

struct PoreArgs {
  std::optional<double> threshold;
  std::optional<std::int64_t> minVoxels, maxVoxels;
  std::optional<double> minSignificance;
  int connectivity = 6;
  std::string regions;  // a --regions JSON file, or empty
};

void checkArgs(const PoreArgs& a) {
  if (a.connectivity != 6 && a.connectivity != 26) throw std::invalid_argument("connectivity: 6 or 26");
  if ((a.minVoxels && *a.minVoxels < 1) || (a.maxVoxels && *a.maxVoxels < 1))
    throw std::invalid_argument("min_pore_voxels and max_pore_voxels: must be positive");
  if (a.minVoxels && a.maxVoxels && *a.minVoxels > *a.maxVoxels)
    throw std::invalid_argument("min_pore_voxels is above max_pore_voxels");
}

// The settings derived from the histograms, with the given overrides (as `ctvdb pores` applies them).
sparse::PoreSettings settingsFor(const sparse::ScanAnalysis& analysis, std::int64_t voxels, const PoreArgs& a) {
  sparse::PoreSettings s = sparse::derivePoreSettings(analysis.histograms, voxels);
  if (a.threshold) sparse::setPoreThreshold(s, *a.threshold);
  if (a.minVoxels) sparse::setMinPoreVoxels(s, *a.minVoxels);
  if (a.maxVoxels) s.features.maxSize = *a.maxVoxels;
  else s.features.maxSize = std::max(s.features.maxSize, s.features.minSize);  // a given minimum raises the derived maximum
  s.features.connectivity26 = a.connectivity == 26;
  s.minSignificance = a.minSignificance;
  return s;
}

std::shared_ptr<NativePores> findPores(const std::shared_ptr<NativeScan>& scan, std::optional<double> threshold,
                                       std::optional<std::int64_t> minVoxels, std::optional<std::int64_t> maxVoxels,
                                       std::optional<double> minSignificance, int connectivity,
                                       const std::string& regions, const py::object& progress) {
  const PoreArgs a{threshold, minVoxels, maxVoxels, minSignificance, connectivity, regions};
  checkArgs(a);
  auto out = std::make_shared<NativePores>();
  out->scan = scan;
  runReleased(progress, [&](io::Interrupter* p) {
    std::lock_guard lock(scan->mutex());
    const sparse::Volume& header = scan->header();
    if (!a.regions.empty()) out->regions = sparse::readRegions(a.regions, header.scan());
    const sparse::ScanAnalysis& analysis = scan->analysis(p);
    const sparse::PoreSettings s = settingsFor(analysis, header.scan().voxelCount(), a);
    out->search = sparse::searchPores(scan->chunks(), scan->plan(), analysis.stats, s, p);
    out->summary = sparse::summarizePores(out->search, header.scan(), out->regions);
  });
  return out;
}

// Column name -> numpy array, in the CSV's order (sparse/pore_columns.h): int64 for the integer
// columns, float64 for the rest.
py::dict tableColumns(const NativePores& p) {
  py::dict d;
  const auto& pores = p.search.pores;
  const auto n = static_cast<py::ssize_t>(pores.size());
  for (const auto& c : sparse::poreColumns()) {
    if (c.integer) {
      py::array_t<std::int64_t> a(n);
      for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = std::llround(c.value(pores[i]));
      d[c.name] = a;
    } else {
      py::array_t<double> a(n);
      for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = c.value(pores[i]);
      d[c.name] = a;
    }
  }
  return d;
}

// Pore ids (0: no pore) of the voxels of [lo, hi), shape (z, y, x).
py::array_t<std::int32_t> labels(const NativePores& p, std::int64_t i0, std::int64_t j0, std::int64_t k0,
                                 std::int64_t i1, std::int64_t j1, std::int64_t k1) {
  const auto& dims = p.scan->header().scan().dims;
  const std::int64_t lo[3] = {i0, j0, k0}, hi[3] = {i1, j1, k1};
  for (int a = 0; a < 3; ++a)
    if (lo[a] < 0 || lo[a] >= hi[a] || hi[a] > dims[a])
      throw std::out_of_range("labels: the window is empty or outside the scan");
  py::array_t<std::int32_t> out({k1 - k0, j1 - j0, i1 - i0});
  std::int32_t* data = out.mutable_data();
  std::fill(data, data + out.size(), 0);
  const std::int64_t nx = i1 - i0, ny = j1 - j0;
  for (const auto& pore : p.search.pores) {
    if (pore.bboxMax[0] < i0 || pore.bboxMin[0] >= i1 || pore.bboxMax[1] < j0 || pore.bboxMin[1] >= j1 ||
        pore.bboxMax[2] < k0 || pore.bboxMin[2] >= k1)
      continue;
    for (const auto& v : pore.voxelList)
      if (v[0] >= i0 && v[0] < i1 && v[1] >= j0 && v[1] < j1 && v[2] >= k0 && v[2] < k1)
        data[((v[2] - k0) * ny + (v[1] - j0)) * nx + (v[0] - i0)] = pore.id;
  }
  return out;
}

py::object settings(const NativePores& p) {
  nlohmann::json j = sparse::poreSettingsJson(p.search);
  j["significance"] = sparse::poreSignificanceJson(p.search);
  return fromJson(j.dump());
}

py::object summary(const NativePores& p) {
  nlohmann::json j;
  j["porosity"] = sparse::porosityJson(p.summary.part);
  j["regions"] = nlohmann::json::array();
  for (const auto& r : p.summary.regions) j["regions"].push_back(sparse::porosityJson(r));
  j["distribution"] = sparse::sizeDistributionJson(p.summary.distribution);
  return fromJson(j.dump());
}

// Region name -> the ids of the pores it holds (a pore belongs to the region holding its centroid).
py::dict regionPores(const NativePores& p) {
  py::dict d;
  for (const auto& r : p.regions) {
    std::vector<int> ids;
    for (const auto& pore : p.search.pores)
      if (sparse::regionHolds(r, pore.centroidIndex)) ids.push_back(pore.id);
    d[r.name.c_str()] = ids;
  }
  return d;
}

void writeVdb(NativePores& p, const std::string& path, const py::object& progress) {
  runReleased(progress, [&](io::Interrupter* i) {
    sparse::writePoresVdb(p.scan->header(), p.search.features, p.search.pores, p.search.settings, path, i);
  });
}

void writeCsv(NativePores& p, const std::string& path) {
  runReleased(py::none(), [&](io::Interrupter*) { sparse::writePoresCsv(p.scan->header(), p.search.pores, path); });
}

void writeJson(NativePores& p, const std::string& path) {
  runReleased(py::none(),
              [&](io::Interrupter*) { sparse::writePoresJson(p.scan->header(), p.search, p.summary, path); });
}

}  // namespace

void bindPores(py::module_& m) {
  py::class_<NativePores, std::shared_ptr<NativePores>>(m, "NativePores", "Pores found in a scan (see ctvdb.Pores)")
      .def("__len__", [](const NativePores& p) { return p.search.pores.size(); })
      .def("columns", &tableColumns)
      .def("labels", &labels)
      .def_property_readonly("settings", &settings)
      .def_property_readonly("summary", &summary)
      .def_property_readonly("region_pores", &regionPores)
      .def_property_readonly("description", [](const NativePores& p) { return p.search.describe(); })
      .def("to_vdb", &writeVdb, py::arg("path"), py::arg("progress") = py::none())
      .def("to_csv", &writeCsv, py::arg("path"))
      .def("to_json", &writeJson, py::arg("path"));
  m.def("find_pores", &findPores, py::arg("scan"), py::arg("threshold"), py::arg("min_pore_voxels"),
        py::arg("max_pore_voxels"), py::arg("min_significance"), py::arg("connectivity"), py::arg("regions"),
        py::arg("progress"));
}

}  // namespace ctvdb::python
