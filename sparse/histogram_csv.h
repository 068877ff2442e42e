// A 256 x 256 histogram (index y * 256 + x) as CSV: 256 rows, y bin 0 first, of 256
// comma-separated counts, x bin 0 first. The layout of every 2D histogram ctvdb writes.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ctvdb::sparse {

inline std::string histogram2dCsv(const std::vector<std::uint64_t>& h) {
  std::string s;
  s.reserve(256 * 256 * 4);
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      if (x) s += ',';
      s += std::to_string(h[static_cast<std::size_t>(y) * 256 + x]);
    }
    s += '\n';
  }
  return s;
}

}  // namespace ctvdb::sparse
