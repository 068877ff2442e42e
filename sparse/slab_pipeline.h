// Ingest's loop over a scan's slabs (8 slices, one block layer) as a TBB pipeline, so that
// reading slab k + 1 runs while slab k is built, and building slab k + 1 while slab k is inserted
// into the tree (two slabs in flight: two slab buffers, as many leaves as two slabs hold):
//   read(bz, slot)    in z order, one slab at a time (the reader streams; the content hash and
//                     anything that must see the slabs in order go here);
//   build(bz, slot)   any thread, up to kSlabSlots slabs at once (itself a parallel loop);
//   insert(bz, slot)  in z order, one at a time (the tree, the reductions in a fixed order).
// `slot` in [0, kSlabSlots) names the buffers a slab uses: a slot is free again once its slab is
// inserted, because at most kSlabSlots slabs are in flight and they leave in z order.
// `slots` (at most kSlabSlots) may be 1: one slab at a time, read and built in turn, for windows
// that build few of a slab's blocks. Exceptions (a truncated file, io::Cancelled) stop the
// pipeline and propagate. No OpenVDB here.
#pragma once
#include <tbb/parallel_pipeline.h>

#include <cstdint>

namespace ctvdb::sparse {

constexpr int kSlabSlots = 2;

template <typename Read, typename Build, typename Insert>
void runSlabPipeline(std::int64_t bz0, std::int64_t bz1, Read&& read, Build&& build, Insert&& insert,
                     int slots = kSlabSlots) {
  if (bz0 >= bz1) return;
  std::int64_t next = bz0;
  tbb::parallel_pipeline(
      static_cast<std::size_t>(slots),
      tbb::make_filter<void, std::int64_t>(tbb::filter_mode::serial_in_order,
                                           [&](tbb::flow_control& fc) -> std::int64_t {
                                             if (next >= bz1) {
                                               fc.stop();
                                               return 0;
                                             }
                                             const std::int64_t bz = next++;
                                             read(bz, static_cast<int>(bz % slots));
                                             return bz;
                                           }) &
          tbb::make_filter<std::int64_t, std::int64_t>(tbb::filter_mode::parallel,
                                                       [&](std::int64_t bz) {
                                                         build(bz, static_cast<int>(bz % slots));
                                                         return bz;
                                                       }) &
          tbb::make_filter<std::int64_t, void>(tbb::filter_mode::serial_in_order, [&](std::int64_t bz) {
            insert(bz, static_cast<int>(bz % slots));
          }));
}

}  // namespace ctvdb::sparse
