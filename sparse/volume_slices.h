// A scan's tree read back as Z slices (io::SliceSource), for the writers of io/ (MetaImage, NRRD,
// TIFF): the values as read, in the scan's own type (sparse/dense_window.h), one slab at a time.
#pragma once
#include "io/slice_source.h"
#include "sparse/volume.h"

namespace ctvdb::sparse {

io::SliceSourcePtr volumeSlices(const Volume& volume);

}  // namespace ctvdb::sparse
