#include "sparse/memory_budget.h"

#include <unistd.h>

namespace ctvdb::sparse {

std::int64_t physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || size <= 0) return 0;
  return static_cast<std::int64_t>(pages) * size;
}

std::int64_t defaultMemoryBudgetBytes() {
  const std::int64_t ram = physicalMemoryBytes();
  return ram > 0 ? ram / 4 * 3 : std::int64_t{1} << 30;
}

std::int64_t memoryBudgetBytes(std::int64_t megabytes) {
  return megabytes > 0 ? megabytes * (std::int64_t{1} << 20) : defaultMemoryBudgetBytes();
}

}  // namespace ctvdb::sparse
