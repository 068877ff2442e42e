// Peak and current resident memory of this process, from /proc/self/status.
#pragma once
#include <cstdint>

namespace ctvdb::bench {

std::int64_t peakResidentBytes();     // VmHWM
std::int64_t currentResidentBytes();  // VmRSS

}  // namespace ctvdb::bench
