// What this process runs with: peak and current resident memory (/proc/self/status), the
// worker threads in force (TBB's limit: --threads, else all cores), which every bench reports,
// and its CPU time.
#pragma once
#include <cstdint>

namespace ctvdb::bench {

std::int64_t peakResidentBytes();     // VmHWM
std::int64_t currentResidentBytes();  // VmRSS
double cpuSeconds();                  // user + system time of every thread so far (getrusage)
int threadsInForce();

}  // namespace ctvdb::bench
