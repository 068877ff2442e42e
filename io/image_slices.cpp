#include "io/image_slices.h"

#include <stb_image.h>

#include <cstring>
#include <memory>

#include "io/header_text.h"
#include "io/input_error.h"

namespace ctvdb::io {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

struct ImageFormat {
  int width = 0, height = 0;
  bool sixteen = false;
};

ImageFormat probe(const std::string& file) {
  header::fileSize(file);
  ImageFormat f;
  int channels = 0;
  if (!stbi_info(file.c_str(), &f.width, &f.height, &channels))
    throw InputError(file, std::string("not a readable BMP, PNG or JPEG image (stb_image: ") + stbi_failure_reason() + ")");
  f.sixteen = stbi_is_16_bit(file.c_str()) != 0;
  return f;
}

class ImageSliceSource final : public SliceSource {
 public:
  ImageSliceSource(std::string label, std::vector<std::string> files, const ScanInfo& geometry)
      : label_(std::move(label)), files_(std::move(files)), info_(geometry) {
    first_ = probe(files_.front());
    info_.dims = {first_.width, first_.height, static_cast<std::int64_t>(files_.size())};
    info_.type = first_.sixteen ? VoxelType::UInt16 : VoxelType::UInt8;
    validateScanInfo(label_, info_);
  }
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return label_; }

  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    auto* out = static_cast<unsigned char*>(dst);
    for (std::int64_t k = 0; k < count; ++k) readSlice(z0 + k, out + k * info_.sliceBytes());
  }

 private:
  void readSlice(std::int64_t z, unsigned char* dst) const {
    const std::string& file = files_.at(static_cast<std::size_t>(z));
    const ImageFormat f = probe(file);
    if (f.width != first_.width || f.height != first_.height || f.sixteen != first_.sixteen)
      throw InputError(file, "slice " + std::to_string(z) + " is " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                                 (f.sixteen ? " 16-bit" : " 8-bit") + ", the first slice is " + std::to_string(first_.width) +
                                 "x" + std::to_string(first_.height) + (first_.sixteen ? " 16-bit" : " 8-bit"));
    int w = 0, h = 0, channels = 0;
    std::unique_ptr<void, StbFree> pixels(first_.sixteen ? static_cast<void*>(stbi_load_16(file.c_str(), &w, &h, &channels, 1))
                                                         : static_cast<void*>(stbi_load(file.c_str(), &w, &h, &channels, 1)));
    if (!pixels) throw InputError(file, std::string("truncated or corrupt image data (stb_image: ") + stbi_failure_reason() + ")");
    std::memcpy(dst, pixels.get(), static_cast<std::size_t>(info_.sliceBytes()));
  }

  std::string label_;
  std::vector<std::string> files_;
  ScanInfo info_;
  ImageFormat first_;
};

}  // namespace

SliceSourcePtr openImageSlices(const std::string& label, const std::vector<std::string>& files, const ScanInfo& geometry) {
  if (files.empty()) throw InputError(label, "no slice images");
  return std::make_unique<ImageSliceSource>(label, files, geometry);
}

}  // namespace ctvdb::io
