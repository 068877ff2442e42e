// Peak and current resident memory of this process, from /proc/self/status, and its CPU time.
#pragma once
#include <cstdint>

namespace ctvdb::bench {

std::int64_t peakResidentBytes();     // VmHWM
std::int64_t currentResidentBytes();  // VmRSS
double cpuSeconds();                  // user + system time of every thread so far (getrusage)

}  // namespace ctvdb::bench
