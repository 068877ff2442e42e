// What this process runs with: peak and current resident memory (/proc/self/status), and the
// worker threads in force (TBB's limit: --threads, else all cores), which every bench reports.
#pragma once
#include <cstdint>

namespace ctvdb::bench {

std::int64_t peakResidentBytes();     // VmHWM
std::int64_t currentResidentBytes();  // VmRSS
int threadsInForce();

}  // namespace ctvdb::bench
