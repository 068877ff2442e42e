#include "bench/process_memory.h"

#include "sparse/freed_memory.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <cstring>
#include <algorithm>

#include <sys/resource.h>

namespace ctvdb::bench {
namespace {
std::int64_t statusField(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  std::int64_t kb = -1;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof(line), f))
    if (std::strncmp(line, key, n) == 0) {
      std::sscanf(line + n, " %lld", reinterpret_cast<long long*>(&kb));
      break;
    }
  std::fclose(f);
  return kb < 0 ? -1 : kb * 1024;
}
}  // namespace

std::int64_t peakResidentBytes() { return statusField("VmHWM:"); }
std::int64_t currentResidentBytes() { return statusField("VmRSS:"); }

double cpuSeconds() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::int64_t minorPageFaults() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return -1;
  return u.ru_minflt;
}

std::string allocatorInUse() {
  const sparse::Mallctl mallctl = sparse::jemallocMallctl();
  if (!mallctl) return "not jemalloc";
  const char* thp = nullptr;
  std::size_t size = sizeof(thp);
  if (mallctl("opt.thp", &thp, &size, nullptr, 0) != 0 || !thp) return "jemalloc";
  return std::string("jemalloc, thp ") + thp;
}

int threadsInForce() {
  const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min<std::size_t>(limit, static_cast<std::size_t>(tbb::info::default_concurrency())));
}

}  // namespace ctvdb::bench
