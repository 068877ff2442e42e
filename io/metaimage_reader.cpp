// Placeholder until the reader lands.
#include "io/metaimage_reader.h"

#include "io/input_error.h"

namespace ctvdb::io {
SliceSourcePtr openMetaImage(const std::string& path) { throw InputError(path, "this format is not implemented yet"); }
}  // namespace ctvdb::io
