#include "io/tiff_writer.h"

#include <tiffio.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

struct TiffCloser {
  void operator()(TIFF* t) const {
    if (t) TIFFClose(t);
  }
};
using TiffOut = std::unique_ptr<TIFF, TiffCloser>;

std::string imageJDescription(const ScanInfo& info, std::int64_t pages) {
  std::ostringstream d;
  d.precision(17);
  d << "ImageJ=1.11a\nimages=" << pages << "\nslices=" << pages << "\nunit=" << info.units << "\nspacing=" << info.spacing[2]
    << "\nloop=false\n";
  return d.str();
}

void setPageTags(TIFF* tif, const ScanInfo& info, const std::string& description) {
  const int bits = static_cast<int>(bytesPerVoxel(info.type) * 8);
  const int format = info.type == VoxelType::Float32 ? SAMPLEFORMAT_IEEEFP
                     : info.type == VoxelType::Int16 ? SAMPLEFORMAT_INT
                                                     : SAMPLEFORMAT_UINT;
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(info.dims[0]));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(info.dims[1]));
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, format);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tif, 0));
  TIFFSetField(tif, TIFFTAG_XRESOLUTION, static_cast<float>(1.0 / info.spacing[0]));
  TIFFSetField(tif, TIFFTAG_YRESOLUTION, static_cast<float>(1.0 / info.spacing[1]));
  TIFFSetField(tif, TIFFTAG_RESOLUTIONUNIT, RESUNIT_NONE);
  if (!description.empty()) TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
}

void writePage(TIFF* tif, const ScanInfo& info, const unsigned char* slice, const std::string& target) {
  const std::size_t row = static_cast<std::size_t>(info.dims[0]) * bytesPerVoxel(info.type);
  for (std::int64_t y = 0; y < info.dims[1]; ++y)
    if (TIFFWriteScanline(tif, const_cast<unsigned char*>(slice + y * row), static_cast<std::uint32_t>(y), 0) < 0)
      throw OutputError(target, "write failed (libtiff)");
  if (!TIFFWriteDirectory(tif)) throw OutputError(target, "write failed (libtiff: cannot write a page)");
}

TiffOut openOut(const std::string& file, bool big, const std::string& target) {
  TIFF* tif = TIFFOpen(file.c_str(), big ? "w8" : "w");
  if (!tif) throw OutputError(target, "cannot create the TIFF file");
  return TiffOut(tif);
}

void writeMultiPage(const std::string& path, SliceSource& source, Interrupter* progress) {
  const ScanInfo& info = source.info();
  AtomicFile out(path);
  std::vector<unsigned char> slice(static_cast<std::size_t>(info.sliceBytes()));
  {
    TiffOut tif = openOut(out.tempPath(), info.totalBytes() > (2ll << 30) - (64 << 20), path);
    for (std::int64_t z = 0; z < info.dims[2]; ++z) {
      source.readSlices(z, 1, slice.data());
      setPageTags(tif.get(), info, z == 0 ? imageJDescription(info, info.dims[2]) : "");
      writePage(tif.get(), info, slice.data(), path);
      if (progress && progress->wasInterrupted(percentOf(z + 1, info.dims[2]))) throw Cancelled();
    }
    TIFF* t = tif.release();
    TIFFClose(t);
  }
  out.commitWritten();
}

void writeFolder(const std::string& path, SliceSource& source, Interrupter* progress) {
  const ScanInfo& info = source.info();
  fs::path target = fs::path(path);
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  if (fs::exists(target, ec) && !(fs::is_directory(target, ec) && fs::is_empty(target, ec)))
    throw OutputError(target.string(), "exists and is not an empty folder: a TIFF slice folder is written new");
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(temp, ec);
  if (!fs::create_directories(temp, ec)) throw OutputError(target.string(), "cannot create the folder: " + ec.message());
  try {
    std::vector<unsigned char> slice(static_cast<std::size_t>(info.sliceBytes()));
    const std::string stem = target.filename().string();
    for (std::int64_t z = 0; z < info.dims[2]; ++z) {
      char name[64];
      std::snprintf(name, sizeof name, "_%05lld.tif", static_cast<long long>(z));
      source.readSlices(z, 1, slice.data());
      TiffOut tif = openOut((temp / (stem + name)).string(), false, target.string());
      setPageTags(tif.get(), info, imageJDescription(info, 1));
      writePage(tif.get(), info, slice.data(), target.string());
      if (progress && progress->wasInterrupted(percentOf(z + 1, info.dims[2]))) throw Cancelled();
    }
    fs::remove(target, ec);  // an empty folder only (checked above)
    fs::rename(temp, target, ec);
    if (ec) throw OutputError(target.string(), "cannot rename the finished folder into place: " + ec.message());
  } catch (...) {
    fs::remove_all(temp, ec);
    throw;
  }
}

}  // namespace

bool isTiffFolderPath(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && path.back() == '/') return true;
  return fs::is_directory(path, ec);
}

void writeTiff(const std::string& path, SliceSource& source, Interrupter* progress) {
  if (progress) progress->start("writing TIFF");
  if (isTiffFolderPath(path)) writeFolder(path, source, progress);
  else writeMultiPage(path, source, progress);
  if (progress) progress->end();
}

}  // namespace ctvdb::io
