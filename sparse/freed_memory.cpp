#include "sparse/freed_memory.h"

#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include <dlfcn.h>

namespace ctvdb::sparse {

Mallctl jemallocMallctl() { return reinterpret_cast<Mallctl>(::dlsym(RTLD_DEFAULT, "mallctl")); }

namespace {

constexpr unsigned kAllArenas = 4096;  // MALLCTL_ARENAS_ALL
std::atomic<std::int64_t> residentBudget{0};

// The resident pages of mapped files (the libraries' code, mostly): /proc/self/statm's third
// field (shared pages), in bytes; 0 where it cannot be read.
std::int64_t mappedFileBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long long size = 0, resident = 0, shared = 0;
  const int n = std::fscanf(f, "%lld %lld %lld", &size, &resident, &shared);
  std::fclose(f);
  return n == 3 ? shared * static_cast<std::int64_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

void writeDecay(Mallctl mallctl, const std::string& name, ssize_t ms) {
  mallctl(name.c_str(), nullptr, nullptr, &ms, sizeof(ms));
}

bool purgeAllArenas(Mallctl mallctl) {
  return mallctl(("arena." + std::to_string(kAllArenas) + ".purge").c_str(), nullptr, nullptr, nullptr, 0) == 0;
}

}  // namespace

std::int64_t returnFreedMemoryWithin(std::int64_t milliseconds) {
  const Mallctl mallctl = jemallocMallctl();
  if (!mallctl) return -1;
  const ssize_t dirty = static_cast<ssize_t>(milliseconds);
  // The arenas made from now on, then each one there is (arena.<i>.dirty_decay_ms takes no
  // all-arenas index; an index not yet in use refuses the write, and takes the new default later).
  std::vector<std::string> prefixes = {"arenas."};
  unsigned arenas = 0;
  std::size_t arenasSize = sizeof(arenas);
  if (mallctl("arenas.narenas", &arenas, &arenasSize, nullptr, 0) == 0)
    for (unsigned i = 0; i < arenas; ++i) prefixes.push_back("arena." + std::to_string(i) + ".");
  for (const std::string& prefix : prefixes) {
    writeDecay(mallctl, prefix + "dirty_decay_ms", dirty);
    writeDecay(mallctl, prefix + "muzzy_decay_ms", 0);
  }
  ssize_t inForce = -1;
  std::size_t size = sizeof(inForce);
  if (mallctl("arena.0.dirty_decay_ms", &inForce, &size, nullptr, 0) != 0) return -1;
  return static_cast<std::int64_t>(inForce);
}

bool keepResidentWithin(std::int64_t budgetBytes) {
  residentBudget.store(budgetBytes);
  return jemallocMallctl() != nullptr;
}

bool returnFreedMemoryNearBudget() {
  const std::int64_t budget = residentBudget.load();
  const Mallctl mallctl = jemallocMallctl();
  if (budget <= 0 || !mallctl) return false;
  std::uint64_t epoch = 1;
  std::size_t epochSize = sizeof(epoch);
  mallctl("epoch", &epoch, &epochSize, &epoch, epochSize);  // refreshes the statistics
  std::size_t resident = 0, size = sizeof(resident);
  if (mallctl("stats.resident", &resident, &size, nullptr, 0) != 0) return false;
  if (static_cast<std::int64_t>(resident) + mappedFileBytes() < budget / 4 * 3) return false;
  return purgeAllArenas(mallctl);
}

bool returnFreedMemoryWhenBudgeted() {
  const Mallctl mallctl = jemallocMallctl();
  return residentBudget.load() > 0 && mallctl && purgeAllArenas(mallctl);
}

}  // namespace ctvdb::sparse
