#include "io/info_override.h"

#include "io/input_error.h"

namespace ctvdb::io {
namespace {

class InfoSource final : public SliceSource {
 public:
  InfoSource(SliceSourcePtr in, const ScanInfo& info) : in_(std::move(in)), info_(info) {}
  const ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return in_->path(); }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override { in_->readSlices(z0, count, dst); }
  bool seekable() const override { return in_->seekable(); }

 private:
  SliceSourcePtr in_;
  ScanInfo info_;
};

}  // namespace

SliceSourcePtr overrideInfo(SliceSourcePtr source, const ScanInfo& info) {
  if (info.dims != source->info().dims || info.type != source->info().type)
    throw InputError(source->path(), "internal: a new description must keep the dims and the type");
  validateScanInfo(source->path(), info);
  return std::make_unique<InfoSource>(std::move(source), info);
}

}  // namespace ctvdb::io
