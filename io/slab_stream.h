// Streams every slice of a SliceSource, little-endian, in slabs of about 32 MB, to a sink: what
// the single-file writers (.mha, .nrrd) append after their header. The volume is never whole.
#pragma once
#include <cstddef>
#include <functional>

#include "io/progress.h"
#include "io/slice_source.h"

namespace ctvdb::io {

using ByteSink = std::function<void(const void* data, std::size_t bytes)>;

// Calls progress->wasInterrupted after each slab; throws Cancelled when it says so.
void streamLittleEndian(SliceSource& source, const ByteSink& sink, Interrupter* progress = nullptr);

}  // namespace ctvdb::io
