#include "sparse/vdb_file.h"
#include "sparse/mapped_pages.h"

#include <openvdb/io/File.h>

#include <cmath>
#include <vector>
#include <sys/stat.h>

#include "io/atomic_file.h"
#include "io/input_error.h"
#include "sparse/float_grid_copy.h"
#include "sparse/ingest.h"
#include "sparse/vdb_metadata.h"
#include "sparse/vdb_write.h"
#include "sparse/volume_grid.h"

namespace ctvdb::sparse {
namespace {

void addMetadata(openvdb::GridBase& grid, const VolumeInfo& info, bool asFloat) {
  const auto& s = info.scan;
  grid.insertMeta("ctvdb_version", openvdb::StringMetadata(CTVDB_VERSION));
  grid.insertMeta("ctvdb_source_type", openvdb::StringMetadata(io::toString(s.type)));
  grid.insertMeta("ctvdb_dims", openvdb::Vec3IMetadata(openvdb::Vec3i(int(s.dims[0]), int(s.dims[1]), int(s.dims[2]))));
  grid.insertMeta("ctvdb_offset", openvdb::DoubleMetadata(asFloat ? 0.0 : info.offset));
  grid.insertMeta("ctvdb_scale", openvdb::DoubleMetadata(asFloat ? 1.0 : info.scale));
  if (info.quantizationError)
    grid.insertMeta("ctvdb_quantization_error", openvdb::DoubleMetadata(*info.quantizationError));
  grid.insertMeta("ctvdb_min", openvdb::DoubleMetadata(info.minValue));
  grid.insertMeta("ctvdb_max", openvdb::DoubleMetadata(info.maxValue));
  grid.insertMeta("ctvdb_content_hash", openvdb::StringMetadata(std::to_string(info.contentHash)));
  grid.insertMeta("ctvdb_lossy_air_below",
                  openvdb::DoubleMetadata(info.airBelow ? *info.airBelow : std::nan("")));
  grid.insertMeta("units", openvdb::StringMetadata(s.units));
  grid.insertMeta("ctvdb_source", openvdb::StringMetadata(info.sourcePath));
  if (!s.subvolume.empty()) grid.insertMeta("ctvdb_subvolume", openvdb::StringMetadata(s.subvolume));
  // The scanner's metadata, one "ctvdb_meta_KEY" string each; personal fields are not written.
  for (const auto& f : s.source.fields)
    if (!f.personal) grid.insertMeta("ctvdb_meta_" + f.key, openvdb::StringMetadata(f.value));
}

template <typename T>
T metaOr(const openvdb::GridBase& g, const char* key, T fallback) {
  try {
    return g.metaValue<T>(key);
  } catch (const openvdb::Exception&) {
    return fallback;
  }
}

}  // namespace

bool readVolumeInfo(const openvdb::GridBase& grid, const std::string& path, VolumeInfo* out) {
  VolumeInfo& info = *out;
  info.sourcePath = path;
  info.sourceFormat = "OpenVDB";
  const openvdb::Vec3d voxel = grid.voxelSize();
  info.scan.spacing = {voxel[0], voxel[1], voxel[2]};
  const openvdb::Vec3d origin = grid.indexToWorld(openvdb::Vec3d(0, 0, 0));
  info.scan.origin = {origin[0], origin[1], origin[2]};
  info.scan.units = metaOr<std::string>(grid, "units", "mm");
  if (grid.isType<UInt8Grid>()) info.storage = StorageType::UInt8;
  else if (grid.isType<UInt16Grid>()) info.storage = StorageType::UInt16;
  else if (grid.isType<openvdb::FloatGrid>()) info.storage = StorageType::Float;
  else throw io::InputError(path, "unsupported grid type " + grid.type() + " for \"" + grid.getName() + "\"");

  const openvdb::Vec3i dims = metaOr<openvdb::Vec3i>(grid, "ctvdb_dims", openvdb::Vec3i(0, 0, 0));
  if (dims[0] <= 0) return false;
  info.scan.dims = {dims[0], dims[1], dims[2]};
  info.offset = metaOr<double>(grid, "ctvdb_offset", 0.0);
  info.scale = metaOr<double>(grid, "ctvdb_scale", 1.0);
  const double qerr = metaOr<double>(grid, "ctvdb_quantization_error", std::nan(""));
  if (!std::isnan(qerr) && info.storage != StorageType::Float) info.quantizationError = qerr;
  info.minValue = metaOr<double>(grid, "ctvdb_min", 0.0);
  info.maxValue = metaOr<double>(grid, "ctvdb_max", 0.0);
  const auto type = io::parseVoxelType(metaOr<std::string>(grid, "ctvdb_source_type", "float32"));
  info.scan.type = type ? *type : io::VoxelType::Float32;
  const double air = metaOr<double>(grid, "ctvdb_lossy_air_below", std::nan(""));
  if (!std::isnan(air)) info.airBelow = air;
  info.contentHash = std::stoull(metaOr<std::string>(grid, "ctvdb_content_hash", "0"));
  info.scan.subvolume = metaOr<std::string>(grid, "ctvdb_subvolume", "");
  for (auto it = grid.beginMeta(); it != grid.endMeta(); ++it)
    if (it->first.rfind("ctvdb_meta_", 0) == 0 && it->second->typeName() == openvdb::StringMetadata::staticTypeName())
      info.scan.source.set(it->first.substr(11), it->second->str());
  io::validateScanInfo(path, info.scan);
  return true;
}

void writeVolumeVdb(const Volume& volume, const std::string& path, bool asFloat, io::Interrupter* progress) {
  initializeGrids();
  openvdb::GridBase::Ptr grid;
  if (asFloat) {
    grid = visitGrid(volume, [&](const auto& g) -> openvdb::GridBase::Ptr { return floatGridAsRead(g, volume.info().offset, volume.info().scale); });
  } else {
    grid = volume.impl().grid->copyGrid();  // shallow: shares the tree
  }
  grid->setName("density");
  addMetadata(*grid, volume.info(), asFloat);
  writeGridsAtomically(path, openvdb::GridCPtrVec{grid}, progress);
}

namespace {

// The grid named "density" of an open .vdb file (delayed loading), else its first FloatGrid.
openvdb::GridBase::Ptr readDensityGrid(const std::string& path) {
  openvdb::GridBase::Ptr grid;
  try {
    openvdb::io::File file(path);
    // Delayed loading: the file is memory-mapped and a leaf's voxels are read when first touched
    // (never a private copy in the temp folder).
    file.setCopyMaxBytes(0);
    file.open(true);
    if (file.hasGrid("density")) {
      grid = file.readGrid("density");
      file.close();
    } else {
      openvdb::GridPtrVecPtr grids = file.getGrids();
      file.close();
      for (const auto& g : *grids)
        if (g->isType<openvdb::FloatGrid>()) {
          grid = g;
          break;
        }
    }
  } catch (const std::exception& e) {
    throw io::InputError(path, std::string("not a readable OpenVDB file: ") + e.what());
  }
  if (!grid) throw io::InputError(path, "no grid named \"density\" and no FloatGrid in the file");
  return grid;
}

// A foreign FloatGrid as a scan: its active bounding box, moved to start at index 0, its voxels
// finite; fills info's dims, type, origin, value range and content hash.
openvdb::FloatGrid::Ptr foreignGridAsScan(const openvdb::FloatGrid& fgrid, const std::string& path, VolumeInfo& info) {
  const openvdb::CoordBBox box = fgrid.evalActiveVoxelBoundingBox();
  if (box.empty()) throw io::InputError(path, "the FloatGrid \"" + fgrid.getName() + "\" has no active voxels");
  const openvdb::Coord d = box.dim();
  info.scan.dims = {d.x(), d.y(), d.z()};
  info.scan.type = io::VoxelType::Float32;
  io::validateScanInfo(path, info.scan);
  auto moved = openvdb::FloatGrid::create(fgrid.background());
  auto acc = moved->getAccessor();
  double lo = INFINITY, hi = -INFINITY;
  const auto src = fgrid.getConstAccessor();
  // The cache key hashes the voxels slice by slice, X fastest, as for a float32 raw file of
  // these dims: the same voxels give the same key whatever the file, edited ones another.
  ContentHash hash(info.scan, IngestOptions{});
  std::vector<float> slice(static_cast<std::size_t>(info.scan.sliceVoxels()));
  for (int z = box.min().z(); z <= box.max().z(); ++z) {
    std::size_t n = 0;
    for (int y = box.min().y(); y <= box.max().y(); ++y)
      for (int x = box.min().x(); x <= box.max().x(); ++x) {
        const float v = src.getValue(openvdb::Coord(x, y, z));
        if (!std::isfinite(v)) throw io::InputError(path, "NaN or Inf at index (" + std::to_string(x) + ", " +
                                                              std::to_string(y) + ", " + std::to_string(z) + ")");
        lo = std::min<double>(lo, v);
        hi = std::max<double>(hi, v);
        slice[n++] = v;
        if (v != fgrid.background()) acc.setValue(openvdb::Coord(x, y, z) - box.min(), v);
      }
    hash.update(slice.data(), slice.size() * sizeof(float));
  }
  moved->tree().prune();
  auto xform = fgrid.transform().copy();
  xform->preTranslate(openvdb::Vec3d(box.min().x(), box.min().y(), box.min().z()));
  moved->setTransform(xform);
  const openvdb::Vec3d o = moved->indexToWorld(openvdb::Vec3d(0, 0, 0));
  info.scan.origin = {o[0], o[1], o[2]};
  info.minValue = lo;
  info.maxValue = hi;
  info.contentHash = hash.digest();
  return moved;
}

}  // namespace

Volume readVolumeVdb(const std::string& path) {
  initializeGrids();
  // Pages of the mapping that are touched (reading the topology passes every page of the file)
  // would count in the resident set on top of the leaves loaded from them (an 8 GB scan's render
  // peaked at 19 GB): a thread gives them back from the first read on, as long as the tree lives.
  auto releaser = std::make_shared<MappedPageReleaser>(path, 50);
  openvdb::GridBase::Ptr grid = readDensityGrid(path);
  auto impl = std::make_shared<Volume::Impl>();
  releaseMappedPages(path);
  impl->keepAlive = releaser;
  VolumeInfo& info = impl->info;
  if (readVolumeInfo(*grid, path, &info)) {
    impl->grid = grid;
  } else {
    const auto fgrid = openvdb::gridPtrCast<openvdb::FloatGrid>(grid);
    if (!fgrid)
      throw io::InputError(path, "the " + grid->type() + " \"" + grid->getName() + "\" has no ctvdb_dims metadata");
    impl->grid = foreignGridAsScan(*fgrid, path, info);
  }
  io::validateScanInfo(path, info.scan);
  return Volume(impl);
}

}  // namespace ctvdb::sparse
