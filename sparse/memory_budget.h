// How much memory preprocessing may use (`--memory-budget-mb N`), and the default: three
// quarters of the machine's physical RAM. No OpenVDB here.
#pragma once
#include <cstdint>

namespace ctvdb::sparse {

// The machine's physical RAM in bytes (sysconf), or 0 when it cannot be told.
std::int64_t physicalMemoryBytes();

// The default budget: 3/4 of physical RAM (1 GiB where RAM cannot be told).
std::int64_t defaultMemoryBudgetBytes();

// `megabytes` MiB, or the default when megabytes <= 0.
std::int64_t memoryBudgetBytes(std::int64_t megabytes);

}  // namespace ctvdb::sparse
