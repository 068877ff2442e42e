#include "io/dicom_reader.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcpxitem.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/oflog/oflog.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "io/dicom_series.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

void registerCodecs() {
  static std::once_flag once;
  std::call_once(once, [] {
    OFLog::configure(OFLogger::FATAL_LOG_LEVEL);  // DCMTK's warnings would clutter stderr
    DJDecoderRegistration::registerCodecs();
    DJLSDecoderRegistration::registerCodecs();
    DcmRLEDecoderRegistration::registerCodecs();
  });
}

// The smallest and largest stored value BitsStored allows.
std::pair<double, double> storedRange(const DicomSeries& s) {
  const double bits = s.bitsStored;
  return s.isSigned ? std::make_pair(-std::pow(2.0, bits - 1), std::pow(2.0, bits - 1) - 1)
                    : std::make_pair(0.0, std::pow(2.0, bits) - 1);
}

// The type that holds every value stored * slope + intercept exactly.
VoxelType valueType(const DicomSeries& s) {
  const auto [lo, hi] = storedRange(s);
  double vlo = std::numeric_limits<double>::infinity(), vhi = -vlo;
  for (const auto& f : s.slices) {
    if (f.slope != 1.0 || f.intercept != std::floor(f.intercept)) return VoxelType::Float32;
    vlo = std::min(vlo, lo + f.intercept);
    vhi = std::max(vhi, hi + f.intercept);
  }
  if (s.bitsAllocated == 8 && vlo >= 0 && vhi <= 255) return VoxelType::UInt8;
  if (vlo >= 0 && vhi <= 65535) return VoxelType::UInt16;
  if (vlo >= -32768 && vhi <= 32767) return VoxelType::Int16;
  return VoxelType::Float32;
}

void describeSeries(const std::vector<DicomSeries>& all, SourceMetadata* m) {
  m->set("series", all.front().uid);
  m->set("series_description", all.front().description);
  m->set("series_count", std::to_string(all.size()));
  for (std::size_t i = 1; i < all.size(); ++i)
    m->set("other_series_" + std::to_string(i), all[i].uid + " (" + all[i].modality + ", " +
                                                  std::to_string(all[i].slices.size()) + " slices" +
                                                  (all[i].description.empty() ? "" : ", " + all[i].description) + ")");
}

class DicomSource final : public SliceSource {
 public:
  DicomSource(std::string path, DicomSeries series) : path_(std::move(path)), s_(std::move(series)) {
    info_.dims = {s_.columns, s_.rows, static_cast<std::int64_t>(s_.slices.size())};
    info_.type = valueType(s_);
    info_.spacing = s_.spacing;
    info_.origin = s_.origin;
    info_.source = s_.metadata;
    validateScanInfo(path_, info_);
    frameBytes_ = static_cast<std::size_t>(s_.rows * s_.columns) * (s_.bitsAllocated / 8);
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    auto* out = static_cast<unsigned char*>(dst);
    for (std::int64_t k = 0; k < count; ++k) readSlice(z0 + k, out + k * info_.sliceBytes());
  }

  ScanInfo& mutableInfo() { return info_; }

 private:
  DcmDataset* dataset(const std::string& file) {
    if (!file_ || file != currentFile_) {
      file_ = std::make_unique<DcmFileFormat>();
      currentFile_.clear();
      if (file_->loadFile(file.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect).bad())
        throw InputError(file, "cannot read the DICOM file");
      currentFile_ = file;
    }
    return file_->getDataset();
  }

  // DCMTK 3.6.7's RLE decoder reads out of bounds on a fragment whose header's segment offsets lie
  // outside it (found by fuzz_dicom), so every fragment's header (PS3.5 Annex G.5: 16 little-endian
  // uint32, the segment count, then the offsets) is checked first: one segment per byte of a
  // sample, the first at 64, each after the one before and inside the fragment.
  static void checkRleFragments(DcmPixelData& pixels, const std::string& file, unsigned segments) {
    DcmPixelSequence* sequence = nullptr;
    if (pixels.getEncapsulatedRepresentation(EXS_RLELossless, nullptr, sequence).bad() || !sequence)
      throw InputError(file, "RLE pixel data without its fragments");
    for (unsigned long i = 1; i < sequence->card(); ++i) {
      DcmPixelItem* item = nullptr;
      Uint8* data = nullptr;
      const std::string which = "RLE fragment " + std::to_string(i);
      if (sequence->getItem(item, i).bad() || !item || item->getUint8Array(data).bad() || !data)
        throw InputError(file, which + " cannot be read");
      const Uint32 length = item->getLength();
      if (length < 64) throw InputError(file, which + " is shorter than its 64-byte header");
      auto word = [&](int k) {
        return Uint32(data[4 * k]) | Uint32(data[4 * k + 1]) << 8 | Uint32(data[4 * k + 2]) << 16 | Uint32(data[4 * k + 3]) << 24;
      };
      if (word(0) != segments)
        throw InputError(file, which + " has " + std::to_string(word(0)) + " segments, not " + std::to_string(segments));
      for (unsigned k = 0; k < segments; ++k) {
        const Uint32 offset = word(1 + static_cast<int>(k));
        if ((k == 0 && offset != 64) || (k > 0 && offset <= word(static_cast<int>(k))) || offset >= length)
          throw InputError(file, which + ": segment " + std::to_string(k + 1) + " starts at " + std::to_string(offset) +
                                     ", outside the fragment's " + std::to_string(length) + " bytes or out of order");
      }
    }
  }

  void decode(const DicomFrame& f) {
    DcmDataset* ds = dataset(f.file);
    DcmElement* element = nullptr;
    if (ds->findAndGetElement(DCM_PixelData, element).bad() || !element)
      throw InputError(f.file, "no pixel data");
    if (element->ident() != EVR_PixelData)  // e.g. a PixelData tag with a VR DCMTK does not decode
      throw InputError(f.file, "the pixel data element is not pixel data (VR " +
                                   std::string(DcmVR(element->getVR()).getVRName()) + ")");
    auto* pixels = OFstatic_cast(DcmPixelData*, element);
    Uint32 size = 0;
    if (pixels->getUncompressedFrameSize(ds, size).bad() || size < frameBytes_)
      throw InputError(f.file, "truncated or corrupt pixel data: the frame size does not match Rows x Columns");
    // Native pixel data states its length: a header claiming more frame than the file holds is
    // refused before a buffer of the claimed size is made.
    const Uint32 length = pixels->getLengthField();
    if (!DcmXfer(ds->getOriginalXfer()).isEncapsulated() && length != DCM_UndefinedLength &&
        static_cast<std::uint64_t>(length) < (static_cast<std::uint64_t>(f.frame) + 1) * size)
      throw InputError(f.file, "truncated pixel data: frame " + std::to_string(f.frame) + " of " + std::to_string(size) +
                                   " bytes is not in its " + std::to_string(length) + " bytes");
    if (DcmXfer(ds->getOriginalXfer()).getXfer() == EXS_RLELossless) checkRleFragments(*pixels, f.file, s_.bitsAllocated / 8);
    frame_.resize(frameBytes_);
    // DCMTK wants an odd frame size rounded up to even (it may swap bytes in place).
    std::vector<unsigned char> buffer(size + (size & 1u));
    Uint32 fragment = 0;
    OFString colour;
    const OFCondition c = pixels->getUncompressedFrame(ds, f.frame, fragment, buffer.data(),
                                                       static_cast<Uint32>(buffer.size()), colour, nullptr);
    if (c.bad()) {
      const std::string syntax = DcmXfer(ds->getOriginalXfer()).getXferName();
      throw InputError(f.file, "cannot decode frame " + std::to_string(f.frame) + " (" + syntax + "): " + c.text() +
                                   (syntax.find("2000") != std::string::npos ? "; Debian's DCMTK has no JPEG 2000 decoder" : ""));
    }
    std::memcpy(frame_.data(), buffer.data(), frameBytes_);
  }

  // The stored value of pixel i, BitsStored wide, sign-extended.
  double stored(std::size_t i) const {
    std::uint32_t raw = 0;
    if (s_.bitsAllocated == 8) raw = frame_[i];
    else {
      std::uint16_t v;
      std::memcpy(&v, frame_.data() + 2 * i, 2);
      raw = v;
    }
    const int bits = s_.bitsStored;
    raw &= bits >= 32 ? 0xFFFFFFFFu : ((1u << bits) - 1);
    if (s_.isSigned && (raw >> (bits - 1)) & 1u) return static_cast<double>(raw) - std::pow(2.0, bits);
    return static_cast<double>(raw);
  }

  template <typename T>
  void convert(const DicomFrame& f, T* out) const {
    const std::size_t n = static_cast<std::size_t>(info_.sliceVoxels());
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(stored(i) * f.slope + f.intercept);
  }

  void readSlice(std::int64_t z, unsigned char* dst) {
    const DicomFrame& f = s_.slices.at(static_cast<std::size_t>(z));
    decode(f);
    switch (info_.type) {
      case VoxelType::UInt8: return convert(f, dst);
      case VoxelType::Int16: return convert(f, reinterpret_cast<std::int16_t*>(dst));
      case VoxelType::UInt16: return convert(f, reinterpret_cast<std::uint16_t*>(dst));
      case VoxelType::Float32: return convert(f, reinterpret_cast<float*>(dst));
    }
  }

  std::string path_;
  DicomSeries s_;
  ScanInfo info_;
  std::unique_ptr<DcmFileFormat> file_;
  std::string currentFile_;
  std::size_t frameBytes_ = 0;
  std::vector<unsigned char> frame_;  // made at the first decode
};

}  // namespace

SliceSourcePtr openDicom(const std::string& path, const std::string& series) {
  registerCodecs();
  std::vector<DicomSeries> all = scanDicomSeries(path, series);
  if (all.size() > 1 && series.empty())
    std::fprintf(stderr, "note: %s holds %zu series; reading %s (%zu slices, the most); --series UID picks another\n",
                 path.c_str(), all.size(), all.front().uid.c_str(), all.front().slices.size());
  auto source = std::make_unique<DicomSource>(path, all.front());
  describeSeries(all, &source->mutableInfo().source);
  return source;
}

}  // namespace ctvdb::io
