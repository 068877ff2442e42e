// Helpers shared by the test executables: scratch folders and small files.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ctvdb::test {

// A fresh folder under the system temp dir, removed (recursively) when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void writeBytes(const std::string& path, const void* data, std::size_t bytes);
void writeText(const std::string& path, const std::string& text);
std::string readText(const std::string& path);
std::vector<unsigned char> readBytes(const std::string& path);
bool fileExists(const std::string& path);

// A deterministic test volume: value(x,y,z) for a small analytic pattern, X fastest.
std::vector<std::uint16_t> rampVolume(int nx, int ny, int nz);

}  // namespace ctvdb::test
