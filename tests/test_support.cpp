#include "tests/test_support.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ctvdb::test {

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "ctvdb-test-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void writeBytes(const std::string& path, const void* data, std::size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw std::runtime_error("cannot write " + path);
}

void writeText(const std::string& path, const std::string& text) { writeBytes(path, text.data(), text.size()); }

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<unsigned char> readBytes(const std::string& path) {
  const std::string s = readText(path);
  return std::vector<unsigned char>(s.begin(), s.end());
}

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }

std::vector<std::uint16_t> rampVolume(int nx, int ny, int nz) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(nx) * ny * nz);
  std::size_t i = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) v[i++] = static_cast<std::uint16_t>((x * 7 + y * 131 + z * 1031) % 65521);
  return v;
}

}  // namespace ctvdb::test
