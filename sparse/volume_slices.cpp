#include "sparse/volume_slices.h"

#include "sparse/dense_window.h"

namespace ctvdb::sparse {
namespace {

class VolumeSlices final : public io::SliceSource {
 public:
  explicit VolumeSlices(const Volume& v) : volume_(v), info_(v.scan()), path_(v.info().sourcePath) {}
  const io::ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    copyDenseWindow(volume_, {0, 0, z0}, {info_.dims[0], info_.dims[1], z0 + count}, dst);
  }

 private:
  Volume volume_;
  io::ScanInfo info_;
  std::string path_;
};

}  // namespace

io::SliceSourcePtr volumeSlices(const Volume& volume) { return std::make_unique<VolumeSlices>(volume); }

}  // namespace ctvdb::sparse
