// TIFF stacks read with libtiff, one page at a time.
//
// A stack is a list of pages: every page of every file, files in natural name order. At open we
// open each file once to count its pages and check its first page's format (header data only);
// pixels are decoded only in readSlices, straight into the caller's buffer.
//
// Spacing: CT tools rarely write meaningful XRESOLUTION/YRESOLUTION, so spacing is 1 1 1 unless the
// first page carries an ImageJ ImageDescription ("ImageJ=..."), whose writer does set them: then
// x/y spacing is 1/resolution, z spacing is "spacing=" and the unit is "unit=".
#include "io/tiff_reader.h"

#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <vector>

#include "io/input_error.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

// libtiff reports through global handlers. Ours keep the first error of the current operation in a
// thread-local string (so concurrent readers don't mix messages) and drop warnings, which libtiff
// emits for harmless things like unknown private tags.
thread_local std::string tlsTiffError;

void recordTiffError(const char* module, const char* fmt, va_list args) {
  if (!tlsTiffError.empty()) return;
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, args);
  tlsTiffError = buf;
  (void)module;
}
void ignoreTiffWarning(const char*, const char*, va_list) {}

void installTiffHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(recordTiffError);
    TIFFSetWarningHandler(ignoreTiffWarning);
  });
}

// " (libtiff: ...)" for the last recorded error, or "".
std::string takeTiffError() {
  std::string msg = tlsTiffError.empty() ? "" : " (libtiff: " + tlsTiffError + ")";
  tlsTiffError.clear();
  return msg;
}

// The format of one page, as far as a slice needs it.
struct PageFormat {
  std::uint32_t width = 0, height = 0;
  VoxelType type = VoxelType::UInt8;
  bool invert = false;  // min-is-white
};

std::string describe(const PageFormat& f) {
  return std::to_string(f.width) + "x" + std::to_string(f.height) + " " + toString(f.type);
}

std::uint16_t fieldOr(TIFF* tif, ttag_t tag, std::uint16_t fallback) {
  std::uint16_t v = 0;
  return TIFFGetField(tif, tag, &v) ? v : fallback;
}

VoxelType voxelTypeOf(const std::string& file, std::uint16_t bits, std::uint16_t format) {
  if (bits == 8 && format == SAMPLEFORMAT_UINT) return VoxelType::UInt8;
  if (bits == 16 && format == SAMPLEFORMAT_UINT) return VoxelType::UInt16;
  if (bits == 16 && format == SAMPLEFORMAT_INT) return VoxelType::Int16;
  if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) return VoxelType::Float32;
  const char* kind = format == SAMPLEFORMAT_INT ? "signed integer" : format == SAMPLEFORMAT_IEEEFP ? "float" : "unsigned integer";
  throw InputError(file, "unsupported sample type: " + std::to_string(bits) + "-bit " + kind +
                             " (supported: 8-bit unsigned, 16-bit signed or unsigned, 32-bit float)");
}

// Reads the current directory's format; throws for anything but single-sample greyscale.
PageFormat readPageFormat(TIFF* tif, const std::string& file) {
  PageFormat f;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &f.width) || !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &f.height))
    throw InputError(file, "corrupt TIFF: no image width or height" + takeTiffError());
  const std::uint16_t samples = fieldOr(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
  const std::uint16_t photometric = fieldOr(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  if (photometric == PHOTOMETRIC_PALETTE) throw InputError(file, "unsupported palette (colour-mapped) TIFF: need greyscale");
  if (photometric == PHOTOMETRIC_RGB || samples == 3 || samples == 4)
    throw InputError(file, "unsupported RGB TIFF (" + std::to_string(samples) + " samples per pixel): need greyscale");
  if (samples != 1) throw InputError(file, "unsupported TIFF with " + std::to_string(samples) + " samples per pixel: need 1");
  if (photometric != PHOTOMETRIC_MINISBLACK && photometric != PHOTOMETRIC_MINISWHITE)
    throw InputError(file, "unsupported TIFF photometric interpretation " + std::to_string(photometric) + ": need greyscale");
  const std::uint16_t bits = fieldOr(tif, TIFFTAG_BITSPERSAMPLE, 1);
  const std::uint16_t format = fieldOr(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  f.type = voxelTypeOf(file, bits, format);
  // Min-is-white is inverted for unsigned types, so that brighter still means denser as in every
  // other format we read. Signed and float data have no natural "white", so we refuse them.
  if (photometric == PHOTOMETRIC_MINISWHITE) {
    if (f.type == VoxelType::Int16 || f.type == VoxelType::Float32)
      throw InputError(file, "unsupported min-is-white " + std::string(toString(f.type)) + " TIFF");
    f.invert = true;
  }
  return f;
}

// ImageJ hyperstack metadata: "spacing=0.05" (z) and "unit=mm" in the ImageDescription.
void applyImageJSpacing(TIFF* tif, ScanInfo* info) {
  char* desc = nullptr;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &desc) || !desc || std::strncmp(desc, "ImageJ=", 7) != 0) return;
  const std::string text = desc;
  auto value = [&](const std::string& key) -> std::string {
    const auto at = text.find("\n" + key + "=");
    if (at == std::string::npos) return "";
    const auto start = at + key.size() + 2;
    return text.substr(start, text.find('\n', start) - start);
  };
  float xres = 0, yres = 0;
  if (TIFFGetField(tif, TIFFTAG_XRESOLUTION, &xres) && xres > 0) info->spacing[0] = 1.0 / xres;
  if (TIFFGetField(tif, TIFFTAG_YRESOLUTION, &yres) && yres > 0) info->spacing[1] = 1.0 / yres;
  const std::string z = value("spacing");
  if (!z.empty()) info->spacing[2] = std::atof(z.c_str());
  std::string unit = value("unit");
  if (unit == "micron" || unit == "um" || unit == "\\u00B5m" || unit == "\xC2\xB5m") unit = "um";
  if (!unit.empty() && unit != "pixel") info->units = unit;
}

// Natural order: runs of digits compare by value, so slice2 < slice10.
bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      while (i < a.size() && a[i] == '0') ++i;
      while (j < b.size() && b[j] == '0') ++j;
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      if (ei - i != ej - j) return ei - i < ej - j;
      const int c = a.compare(i, ei - i, b, j, ej - j);
      if (c != 0) return c < 0;
      i = ei, j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
  return a < b;  // equal by value ("01" vs "1"): any fixed order
}

bool hasTiffExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".tif" || ext == ".tiff";
}

// Slice files in a folder; hidden files (macOS "._slice1.tif" resource forks) are skipped.
std::vector<std::string> listSliceFiles(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || !hasTiffExtension(it->path())) continue;
    if (it->is_regular_file(ec)) names.push_back(name);
  }
  if (ec) throw InputError(folder, "cannot list folder: " + ec.message());
  std::sort(names.begin(), names.end(), naturalLess);
  for (auto& n : names) n = (fs::path(folder) / n).string();
  return names;
}

// A bad magic number means "not a TIFF"; a good one that libtiff can't open means damage.
bool hasTiffMagic(const std::string& file) {
  unsigned char m[4] = {0, 0, 0, 0};
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(m), 4);
  const bool ii = m[0] == 'I' && m[1] == 'I' && (m[2] == 42 || m[2] == 43) && m[3] == 0;
  const bool mm = m[0] == 'M' && m[1] == 'M' && m[2] == 0 && (m[3] == 42 || m[3] == 43);
  return in && (ii || mm);
}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffHandle = std::unique_ptr<TIFF, TiffCloser>;

TiffHandle openTiffFile(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file, "no such file");
  if (!hasTiffMagic(file)) throw InputError(file, "not a TIFF file (bad magic number)");
  tlsTiffError.clear();
  // "m": no memory mapping, so a file truncated while we read gives an error, not SIGBUS.
  TIFF* tif = TIFFOpen(file.c_str(), "rm");
  if (!tif) throw InputError(file, "truncated or corrupt TIFF data: cannot read the first directory" + takeTiffError());
  return TiffHandle(tif);
}

class TiffStackSource final : public SliceSource {
 public:
  explicit TiffStackSource(std::string path) : path_(std::move(path)) {}

  // Counts pages of every file and checks each file's first page against the stack's first.
  void scan(const std::vector<std::string>& files) {
    for (const auto& file : files) {
      TiffHandle tif = openTiffFile(file);
      const PageFormat f = readPageFormat(tif.get(), file);
      if (files_.empty()) {
        first_ = f;
        info_.type = f.type;
        applyImageJSpacing(tif.get(), &info_);
      }
      checkSameFormat(f, static_cast<std::int64_t>(pages_.size()), file);
      tlsTiffError.clear();
      const tdir_t count = TIFFNumberOfDirectories(tif.get());
      if (!tlsTiffError.empty() || count == 0)
        throw InputError(file, "truncated or corrupt TIFF data: cannot read the list of pages" + takeTiffError());
      const int index = static_cast<int>(files_.size());
      files_.push_back(file);
      for (tdir_t d = 0; d < count; ++d) pages_.push_back({index, d});
    }
    info_.dims = {first_.width, first_.height, static_cast<std::int64_t>(pages_.size())};
    validateScanInfo(path_, info_);
  }

  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    if (z0 < 0 || count < 0 || z0 + count > info_.dims[2])
      throw InputError(path_, "slices " + std::to_string(z0) + ".." + std::to_string(z0 + count) + " are out of range");
    auto* out = static_cast<unsigned char*>(dst);
    for (std::int64_t i = 0; i < count; ++i) readSlice(z0 + i, out + i * info_.sliceBytes());
  }

 private:
  struct Page {
    int file;
    tdir_t dir;
  };

  void checkSameFormat(const PageFormat& f, std::int64_t z, const std::string& file) const {
    if (f.width != first_.width || f.height != first_.height)
      throw InputError(file, "slice " + std::to_string(z) + " is " + std::to_string(f.width) + "x" +
                                 std::to_string(f.height) + ", the first slice is " + std::to_string(first_.width) +
                                 "x" + std::to_string(first_.height));
    if (f.type != first_.type || f.invert != first_.invert)
      throw InputError(file, "slice " + std::to_string(z) + " is " + describe(f) + ", the first slice is " + describe(first_));
  }

  // Makes page z the current directory, reading the next directory when access is sequential
  // (TIFFSetDirectory walks from the start of the file each time).
  void selectPage(std::int64_t z) {
    const Page& page = pages_[static_cast<std::size_t>(z)];
    const std::string& file = files_[static_cast<std::size_t>(page.file)];
    if (!tif_ || page.file != currentFile_) {
      tif_.reset();
      tif_ = openTiffFile(file);
      currentFile_ = page.file;
      currentDir_ = 0;
    }
    if (page.dir == currentDir_) return;
    tlsTiffError.clear();
    const bool ok = page.dir == currentDir_ + 1 ? TIFFReadDirectory(tif_.get()) == 1 : TIFFSetDirectory(tif_.get(), page.dir) == 1;
    currentDir_ = page.dir;
    if (!ok) {
      tif_.reset();  // its current directory is unknown now
      throw InputError(file, "truncated or corrupt TIFF data: cannot read page " + std::to_string(page.dir) + takeTiffError());
    }
  }

  void readSlice(std::int64_t z, unsigned char* dst) {
    selectPage(z);
    const std::string& file = files_[static_cast<std::size_t>(currentFile_)];
    const PageFormat f = readPageFormat(tif_.get(), file);
    checkSameFormat(f, z, file);
    tlsTiffError.clear();
    const bool ok = TIFFIsTiled(tif_.get()) ? readTiled(dst) : readStrips(dst);
    if (!ok) {
      const std::string why = takeTiffError();
      tif_.reset();
      throw InputError(file, "truncated or corrupt TIFF data in slice " + std::to_string(z) + why);
    }
    if (f.invert) invert(dst);
  }

  std::size_t rowBytes() const { return static_cast<std::size_t>(first_.width) * bytesPerVoxel(first_.type); }

  // Each strip decodes straight into its rows of the slice.
  bool readStrips(unsigned char* dst) {
    TIFF* tif = tif_.get();
    if (static_cast<std::uint64_t>(TIFFScanlineSize64(tif)) != rowBytes()) return false;
    std::uint32_t rowsPerStrip = 0;
    if (!TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rowsPerStrip) || rowsPerStrip == 0) return false;
    rowsPerStrip = std::min(rowsPerStrip, first_.height);
    const std::uint32_t strips = TIFFNumberOfStrips(tif);
    for (std::uint32_t s = 0; s < strips; ++s) {
      const std::uint64_t row = static_cast<std::uint64_t>(s) * rowsPerStrip;
      if (row >= first_.height) break;
      const std::uint64_t rows = std::min<std::uint64_t>(rowsPerStrip, first_.height - row);
      const tmsize_t want = static_cast<tmsize_t>(rows * rowBytes());
      if (TIFFReadEncodedStrip(tif, s, dst + row * rowBytes(), want) != want) return false;
    }
    return tlsTiffError.empty();
  }

  // Tiles decode into a scratch tile, then their visible rows are copied into place.
  bool readTiled(unsigned char* dst) {
    TIFF* tif = tif_.get();
    std::uint32_t tw = 0, th = 0;
    if (!TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw) || !TIFFGetField(tif, TIFFTAG_TILELENGTH, &th) || tw == 0 || th == 0)
      return false;
    const std::size_t bpv = bytesPerVoxel(first_.type);
    const tmsize_t tileBytes = TIFFTileSize(tif);
    if (tileBytes != static_cast<tmsize_t>(std::size_t{tw} * th * bpv)) return false;
    // A tile may overhang the page (libtiff's default tile is 256^2 for any page), but one wider
    // or longer than both the page and 4096 is a corrupt header (65536^2 tiles would be 16 GB).
    if (tw > std::max<std::uint64_t>(first_.width + 15ull, 4096) || th > std::max<std::uint64_t>(first_.height + 15ull, 4096))
      return false;
    tile_.resize(static_cast<std::size_t>(tileBytes));
    for (std::uint32_t y = 0; y < first_.height; y += th) {
      for (std::uint32_t x = 0; x < first_.width; x += tw) {
        if (TIFFReadTile(tif, tile_.data(), x, y, 0, 0) != tileBytes) return false;
        const std::size_t cols = std::min(tw, first_.width - x) * bpv;
        const std::uint32_t rows = std::min(th, first_.height - y);
        for (std::uint32_t r = 0; r < rows; ++r)
          std::memcpy(dst + (std::size_t{y} + r) * rowBytes() + x * bpv, tile_.data() + std::size_t{r} * tw * bpv, cols);
      }
    }
    return tlsTiffError.empty();
  }

  void invert(unsigned char* dst) const {
    const std::size_t n = static_cast<std::size_t>(info_.sliceVoxels());
    if (first_.type == VoxelType::UInt8) {
      for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<unsigned char>(255 - dst[i]);
    } else {
      auto* p = reinterpret_cast<std::uint16_t*>(dst);
      for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint16_t>(65535 - p[i]);
    }
  }

  std::string path_;
  ScanInfo info_;
  PageFormat first_;
  std::vector<std::string> files_;
  std::vector<Page> pages_;
  TiffHandle tif_;
  int currentFile_ = -1;
  tdir_t currentDir_ = 0;
  std::vector<unsigned char> tile_;
};

}  // namespace

SliceSourcePtr openTiffStack(const std::string& path) {
  installTiffHandlers();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "no such file or folder");
  std::vector<std::string> files;
  if (fs::is_directory(st)) {
    files = listSliceFiles(path);
    if (files.empty()) throw InputError(path, "no TIFF slices in folder (expected *.tif or *.tiff files)");
  } else {
    files.push_back(path);
  }
  return openTiffFiles(path, files);
}

SliceSourcePtr openTiffFiles(const std::string& label, const std::vector<std::string>& files) {
  installTiffHandlers();
  if (files.empty()) throw InputError(label, "no TIFF slices");
  auto source = std::make_unique<TiffStackSource>(label);
  source->scan(files);
  return source;
}

}  // namespace ctvdb::io
