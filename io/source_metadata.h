// What the scanner's software recorded about a scan besides its voxels: tube voltage and current,
// voxel size, date, the DICOM patient or component fields... Readers fill it in; `info --json`
// shows it under "source", .vdb files keep it as metadata, the report reads it from info --json.
// Fields marked personal (names, birth dates, IDs of people) are shown only with
// --show-personal and written nowhere else.
#pragma once
#include <string>
#include <vector>

namespace ctvdb::io {

struct SourceField {
  std::string key;    // lower_case_with_underscores: "voltage_kv", "current_ua", "date", "patient_name"
  std::string value;  // as the file has it (trimmed)
  bool personal = false;
};

struct SourceMetadata {
  std::vector<SourceField> fields;  // in the order the reader found them; keys are unique

  // Adds or replaces `key`; an empty value is ignored.
  void set(const std::string& key, const std::string& value, bool personal = false);
  const std::string* find(const std::string& key) const;
  bool empty() const { return fields.empty(); }
};

}  // namespace ctvdb::io
