#include "sparse/freed_memory.h"

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

#include <dlfcn.h>

namespace ctvdb::sparse {

Mallctl jemallocMallctl() { return reinterpret_cast<Mallctl>(::dlsym(RTLD_DEFAULT, "mallctl")); }

namespace {

void writeDecay(Mallctl mallctl, const std::string& name, ssize_t ms) {
  mallctl(name.c_str(), nullptr, nullptr, &ms, sizeof(ms));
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

}  // namespace ctvdb::sparse
