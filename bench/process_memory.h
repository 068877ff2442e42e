// What this process runs with: peak and current resident memory (/proc/self/status), the
// worker threads in force (TBB's limit: --threads, else all cores), which every bench reports,
// its CPU time, its minor page faults and its allocator.
#pragma once
#include <cstdint>
#include <string>

namespace ctvdb::bench {

std::int64_t peakResidentBytes();     // VmHWM
std::int64_t currentResidentBytes();  // VmRSS
double cpuSeconds();                  // user + system time of every thread so far (getrusage)
int threadsInForce();
std::int64_t minorPageFaults();       // of every thread so far (getrusage)
// "jemalloc, thp always" (its opt.thp) when jemalloc is malloc, else "not jemalloc".
std::string allocatorInUse();

}  // namespace ctvdb::bench
