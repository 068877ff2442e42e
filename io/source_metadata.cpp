#include "io/source_metadata.h"

#include "io/header_text.h"

namespace ctvdb::io {

void SourceMetadata::set(const std::string& key, const std::string& value, bool personal) {
  const std::string v = header::trim(value);
  if (v.empty()) return;
  for (auto& f : fields)
    if (f.key == key) {
      f.value = v;
      f.personal = personal;
      return;
    }
  fields.push_back({key, v, personal});
}

const std::string* SourceMetadata::find(const std::string& key) const {
  for (const auto& f : fields)
    if (f.key == key) return &f.value;
  return nullptr;
}

}  // namespace ctvdb::io
