// How much GPU memory the driver says is free, for the brick atlas's budget (issue 7). Where the
// driver tells (GL_NVX_gpu_memory_info: current available video memory; GL_ATI_meminfo: free
// texture memory), the default budget is 3/4 of it; elsewhere (Mesa's llvmpipe, Intel) it is
// kDefaultAtlasBudgetBytes, and `ctvdb render --atlas-budget-mb N` or the viewer sets it.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace ctvdb::gpu {

inline constexpr std::int64_t kDefaultAtlasBudgetBytes = std::int64_t(512) << 20;  // 512 MiB

struct GpuMemoryInfo {
  std::optional<std::int64_t> freeBytes;  // none: the driver does not tell
  std::string source;                     // the extension that told, or "none"
};

// Needs a current GL context.
GpuMemoryInfo queryGpuMemory();
// 3/4 of the free memory where the driver tells it, else kDefaultAtlasBudgetBytes.
std::int64_t defaultAtlasBudget(const GpuMemoryInfo& info);

}  // namespace ctvdb::gpu
