// Linked GL programs, one per combination of vertex and fragment recipe: a frame with the same
// mode and features as an earlier one reuses its program. Needs a current GL context; the cache
// deletes its programs when destroyed (with that context current).
#pragma once
#include <map>
#include <string>

#include "gpu/shader_composer.h"

namespace ctvdb::gpu {

class ProgramCache {
 public:
  ProgramCache() = default;
  ~ProgramCache();
  ProgramCache(const ProgramCache&) = delete;
  ProgramCache& operator=(const ProgramCache&) = delete;

  // The program for this combination, compiled and linked on first use. Throws
  // std::runtime_error with the compiler's log on failure.
  unsigned program(const ShaderRecipe& vertex, const ShaderRecipe& fragment);
  std::size_t size() const { return programs_.size(); }

 private:
  std::map<std::string, unsigned> programs_;
};

}  // namespace ctvdb::gpu
