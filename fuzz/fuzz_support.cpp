#include "fuzz/fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace ctvdb::fuzz {

const std::string& scratchDir() {
  static const std::string dir = [] {
    struct stat st {};
    std::string base = ::stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode) ? "/dev/shm" : "/tmp";
    std::string tmpl = base + "/ctvdb-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a scratch folder");
    // Detached data files that seed headers name: 64 and 48 bytes of a ramp.
    for (const auto& [name, bytes] : {std::pair<const char*, int>{"data.raw", 64}, {"data.vol", 48}, {"input.vol", 48},
                                     {"input_1.nsidat", 48}, {"volume.raw", 64}}) {
      std::string ramp;
      for (int i = 0; i < bytes; ++i) ramp.push_back(static_cast<char>(i * 3));
      std::FILE* f = std::fopen((tmpl + "/" + name).c_str(), "wb");
      if (!f) throw std::runtime_error("cannot write a data file");
      std::fwrite(ramp.data(), 1, ramp.size(), f);
      std::fclose(f);
    }
    return tmpl;
  }();
  return dir;
}

std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratchDir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

void readAll(io::SliceSource& source, std::int64_t maxBytes) {
  const io::ScanInfo& info = source.info();
  if (info.totalBytes() > maxBytes || info.totalBytes() <= 0) return;
  std::vector<unsigned char> slab(static_cast<std::size_t>(info.sliceBytes()) * 8);
  for (std::int64_t z = 0; z < info.dims[2]; z += 8) {
    const std::int64_t n = std::min<std::int64_t>(8, info.dims[2] - z);
    source.readSlices(z, n, slab.data());
  }
}

}  // namespace ctvdb::fuzz
