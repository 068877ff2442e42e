// How soon the memory a chunked (out-of-core) job frees goes back to the system. Each window of
// a chunked job is allocated and freed in turn; jemalloc (the allocator the ctvdb binary links,
// CMakeLists.txt) keeps freed pages resident for 10 s by default, so a job's peak holds several
// windows' worth of freed pages where the budget allows one (bench/RESULTS.md: 1 s gives 516 MB
// instead of 615 MB on a 1 GB scan at 256 MB, for 7 % more time). In memory the default stays:
// there the pages are reused (a second ingest runs at twice the speed of the first).
#pragma once
#include <cstddef>
#include <cstdint>

namespace ctvdb::sparse {

// jemalloc's mallctl, looked up where malloc is: present where jemalloc is linked (the ctvdb
// binary), null elsewhere (the Python module, the sanitizer builds).
using Mallctl = int (*)(const char*, void*, std::size_t*, void*, std::size_t);
Mallctl jemallocMallctl();

// Sets jemalloc's dirty-page decay for every arena, present and future, to `milliseconds`, and
// its muzzy decay to 0. Returns the dirty decay now in force (read back), or -1 where malloc is
// not jemalloc (the Python module, the sanitizer builds): then it does nothing.
std::int64_t returnFreedMemoryWithin(std::int64_t milliseconds);

// Out of core, the memory budget the process's resident memory should keep within (0: none, the
// default). Set by the job that plans chunks (sparse/load_scan.h: openScanWithin). Returns false
// where malloc is not jemalloc: then the budget is not watched.
bool keepResidentWithin(std::int64_t budgetBytes);

// Called before each window of a chunked job, once the last one is freed: where the resident
// memory (jemalloc's pages and the mapped files: the libraries) has reached 3/4 of that budget,
// gives every arena's freed pages back to the system now, so that the next window starts from
// the pages in use. Returns true when it did. Nothing where no budget is set or malloc is not
// jemalloc.
bool returnFreedMemoryNearBudget();
// The same whatever the resident memory, where a budget is set: for a step that frees a large
// part of it and makes the next from other threads (whose arenas would not reuse those pages).
bool returnFreedMemoryWhenBudgeted();

}  // namespace ctvdb::sparse
