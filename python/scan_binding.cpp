// The native side of ctvdb.Scan (python/ctvdb/scan.py wraps it): open, info, windows of voxels,
// histograms and material levels.
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "io/voxel_type.h"
#include "native_scan.h"
#include "released_call.h"
#include "sparse/dense_window.h"
#include "sparse/material_levels.h"
#include "sparse/scan_info_json.h"

namespace py = pybind11;

namespace ctvdb::python {

NativeScan::NativeScan(sparse::ScanRequest request, io::Interrupter* progress) : request_(std::move(request)) {
  opened_ = sparse::openScanWithin(request_.path, sparse::loadOptions(request_), sparse::memoryBudgetBytes(request_),
                                   progress);
}

const sparse::ScanAnalysis& NativeScan::analysis(io::Interrupter* progress) {
  if (!analysis_) analysis_ = sparse::analyzeScan(*opened_.chunks, opened_.plan, sparse::scanCache(request_), progress);
  return *analysis_;
}

void NativeScan::copyWindow(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi, void* out) {
  const auto& dims = header().scan().dims;
  for (int a = 0; a < 3; ++a)
    if (lo[a] < 0 || lo[a] >= hi[a] || hi[a] > dims[a])
      throw std::out_of_range(std::string("window [") + std::to_string(lo[a]) + ", " + std::to_string(hi[a]) +
                              ") on axis " + "ijk"[a] + " is empty or outside the scan's 0.." + std::to_string(dims[a]));
  const std::size_t sliceBytes =
      static_cast<std::size_t>((hi[0] - lo[0]) * (hi[1] - lo[1])) * io::bytesPerVoxel(header().scan().type);
  for (const auto& chunk : opened_.plan.chunks) {
    const std::int64_t z0 = std::max(lo[2], chunk[0] * 8), z1 = std::min(hi[2], chunk[1] * 8);
    if (z0 >= z1) continue;
    const sparse::Volume window = opened_.chunks->window(z0, z1);
    sparse::copyDenseWindow(window, {lo[0], lo[1], z0}, {hi[0], hi[1], z1},
                            static_cast<char*>(out) + static_cast<std::size_t>(z0 - lo[2]) * sliceBytes);
  }
}

sparse::Volume NativeScan::wholeVolume(io::Interrupter* progress) {
  if (inMemory()) return header();
  return sparse::loadScan(request_.path, sparse::loadOptions(request_), progress);
}

py::dtype voxelDtype(io::VoxelType type) {
  switch (type) {
    case io::VoxelType::UInt8: return py::dtype::of<std::uint8_t>();
    case io::VoxelType::Int16: return py::dtype::of<std::int16_t>();
    case io::VoxelType::UInt16: return py::dtype::of<std::uint16_t>();
    case io::VoxelType::Float32: return py::dtype::of<float>();
  }
  throw std::logic_error("unknown voxel type");
}

py::object fromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

namespace {

std::shared_ptr<NativeScan> openScan(const std::string& path, const std::vector<std::int64_t>& dims,
                                     const std::string& type, const std::vector<double>& spacing,
                                     const std::string& endian, bool endianOverrides, const std::vector<double>& origin,
                                     const std::vector<std::int64_t>& crop, const std::vector<double>& cropWorld,
                                     int downsample, const std::string& series, std::int64_t headerBytes,
                                     std::optional<double> air, bool noCache, bool noLod, bool quantize,
                                     const std::string& nonFinite, std::int64_t memoryBudgetMb, const py::object& progress) {
  if (!dims.empty() && dims.size() != 3) throw std::invalid_argument("dims: give three numbers, X Y Z");
  if (!spacing.empty() && spacing.size() != 3) throw std::invalid_argument("spacing: give three numbers, SX SY SZ");
  if (!origin.empty() && origin.size() != 3) throw std::invalid_argument("origin: give three numbers, OX OY OZ");
  if (!crop.empty() && crop.size() != 6) throw std::invalid_argument("crop: give six numbers, I0 J0 K0 I1 J1 K1");
  if (!cropWorld.empty() && cropWorld.size() != 6)
    throw std::invalid_argument("crop_world: give six numbers, X0 Y0 Z0 X1 Y1 Z1");
  if (!crop.empty() && !cropWorld.empty()) throw std::invalid_argument("crop, crop_world: give one of them");
  if (downsample < 1) throw std::invalid_argument("downsample: must be at least 1");
  if (endian != "little" && endian != "big") throw std::invalid_argument("endian: little or big");
  if (nonFinite != "refuse" && nonFinite != "zero" && nonFinite != "clamp")
    throw std::invalid_argument("nonfinite: refuse, zero or clamp");
  if (memoryBudgetMb < 0) throw std::invalid_argument("memory_budget_mb: must not be negative");
  sparse::ScanRequest r;
  r.path = path;
  r.dims = dims;
  r.type = type;
  r.spacing = spacing;
  r.endian = endian;
  r.endianOverrides = endianOverrides;
  r.origin = origin;
  r.crop = crop;
  r.cropWorld = cropWorld;
  r.downsample = downsample;
  r.series = series;
  r.headerBytes = headerBytes;
  r.air = air;
  r.noCache = noCache;
  r.noLod = noLod;
  r.quantize = quantize;
  r.nonFinite = nonFinite;
  r.memoryBudgetMb = memoryBudgetMb;
  std::shared_ptr<NativeScan> scan;
  runReleased(progress, [&](io::Interrupter* p) { scan = std::make_shared<NativeScan>(r, p); });
  return scan;
}

// info --json's object; out of core the tree's counts are unknown (None).
py::object infoOf(NativeScan& s, const py::object& progress) {
  std::string text;
  runReleased(progress, [&](io::Interrupter* p) {
    std::lock_guard lock(s.mutex());
    if (!s.chunks().complete()) s.analysis(p);  // a scan streamed from its reader learns its range in the first pass
    nlohmann::json j = sparse::scanInfoJson(s.header());
    if (!s.inMemory())
      for (const char* key : {"leaves", "tile_blocks", "active_leaves", "memory_bytes"}) j[key] = nullptr;
    j["levels"] = sparse::lodLevelsJson(s.header(), sparse::scanCache(s.request()));
    text = j.dump();
  });
  return fromJson(text);
}

std::string contentHash(NativeScan& s) {
  runReleased(py::none(), [&](io::Interrupter* p) {
    std::lock_guard lock(s.mutex());
    if (!s.chunks().complete()) s.analysis(p);
  });
  char buf[24];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(s.header().info().contentHash));
  return buf;
}

py::array window(NativeScan& s, std::int64_t i0, std::int64_t j0, std::int64_t k0, std::int64_t i1, std::int64_t j1,
                 std::int64_t k1) {
  const std::vector<py::ssize_t> shape{k1 - k0, j1 - j0, i1 - i0};
  for (auto n : shape)
    if (n <= 0) throw std::out_of_range("window: every upper bound must be above its lower bound");
  py::array out(voxelDtype(s.header().scan().type), shape);
  void* data = out.mutable_data();
  runReleased(py::none(), [&](io::Interrupter*) {
    std::lock_guard lock(s.mutex());
    s.copyWindow({i0, j0, k0}, {i1, j1, k1}, data);
  });
  return out;
}

template <typename T>
py::array_t<T> arrayOf(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

py::dict histograms(NativeScan& s, const py::object& progress) {
  sparse::Histograms h;
  runReleased(progress, [&](io::Interrupter* p) {
    std::lock_guard lock(s.mutex());
    h = s.analysis(p).histograms;
  });
  const int n = sparse::Histograms::kBins;
  py::array_t<double> edges(n + 1);
  for (int i = 0; i <= n; ++i) edges.mutable_at(i) = h.valueMin + (h.valueMax - h.valueMin) * i / n;
  py::dict d;
  d["density"] = arrayOf(h.density, {n});
  d["density_gradient"] = arrayOf(h.densityGradient, {n, n});
  d["density_edges"] = edges;
  d["value_min"] = h.valueMin;
  d["value_max"] = h.valueMax;
  d["gradient_max"] = h.gradientMax;
  return d;
}

py::dict materials(NativeScan& s, const py::object& progress) {
  sparse::MaterialLevels m;
  runReleased(progress, [&](io::Interrupter* p) {
    std::lock_guard lock(s.mutex());
    m = sparse::findMaterialLevels(s.analysis(p).histograms);
  });
  py::dict d;
  d["peaks"] = m.peaks;
  d["thresholds"] = m.thresholds;
  d["noise_sigma"] = m.noiseSigma;
  d["main_material"] = m.mainMaterial;
  d["description"] = m.describe();
  return d;
}

}  // namespace

void bindScan(py::module_& m) {
  py::class_<NativeScan, std::shared_ptr<NativeScan>>(m, "NativeScan", "A scan opened by ctvdb (see ctvdb.Scan)")
      .def_property_readonly("path", [](const NativeScan& s) { return s.request().path; })
      .def_property_readonly("dims", [](const NativeScan& s) { return s.header().scan().dims; })
      .def_property_readonly("spacing", [](const NativeScan& s) { return s.header().scan().spacing; })
      .def_property_readonly("units", [](const NativeScan& s) { return s.header().scan().units; })
      .def_property_readonly("dtype", [](const NativeScan& s) { return voxelDtype(s.header().scan().type); })
      .def_property_readonly("in_memory", &NativeScan::inMemory)
      .def_property_readonly("chunks", [](const NativeScan& s) { return s.plan().chunks.size(); })
      .def_property_readonly("note", &NativeScan::note)
      .def_property_readonly("content_hash", &contentHash)
      .def("info", &infoOf, py::arg("progress") = py::none())
      .def("window", &window)
      .def("histograms", &histograms, py::arg("progress") = py::none())
      .def("materials", &materials, py::arg("progress") = py::none());
  m.def("open_scan", &openScan, py::arg("path"), py::arg("dims"), py::arg("type"), py::arg("spacing"),
        py::arg("endian"), py::arg("endian_overrides"), py::arg("origin"), py::arg("crop"), py::arg("crop_world"),
        py::arg("downsample"), py::arg("series"), py::arg("header_bytes"), py::arg("air"), py::arg("no_cache"),
        py::arg("no_lod"), py::arg("quantize"), py::arg("nonfinite"), py::arg("memory_budget_mb"), py::arg("progress"));
}

}  // namespace ctvdb::python
