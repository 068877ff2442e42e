// Composes GLSL programs from the small units in shaders/*.glsl: `#version 450 core`, the
// scene's #defines, then only the units the scene uses, in order. No GLSL lives in C++.
//
// Hook points (after Inviwo's raycaster components): a unit's text may hold placeholders,
// `#pragma ctvdb hook NAME` on a line of their own (the main template holds most), and sections,
// `#pragma ctvdb section NAME` up to the next section or the end of the file. A unit's text
// before its first section is its declarations, emitted in unit order; each placeholder is
// replaced by the sections of that name of every unit of the recipe, in unit order. A section
// that no placeholder of the recipe takes is an error (a misspelt hook never goes unnoticed).
// Each unit is one GLSL source string: `#line N*10000+L N` before its text and before each of
// its sections, N its number (ComposedShader::sourceNames), L the line in its file, so a
// compiler message "N:N00L(C): ..." points at line L of unit N (the number is in the line too:
// Mesa reports some errors in source string 0); ProgramCache names the file (nameUnitsInLog).
//
// The units are read from, first found: $CTVDB_SHADERS, ../share/ctvdb/shaders (an install) or
// ../shaders next to the executable, the source tree's shaders/ (CTVDB_SHADER_DIR).
#pragma once
#include <string>
#include <vector>

namespace ctvdb::gpu {

struct ShaderUnitUse {
  std::string file;        // in the shader folder, e.g. "gradient.glsl"
  bool fillsHooks = true;  // false: only its declarations (helpers another unit calls)
};

struct ShaderRecipe {
  std::vector<std::string> defines;   // "NAME" or "NAME VALUE"
  std::vector<ShaderUnitUse> units;   // in order; the main template last
  // The sampler uniforms the units declare; sampler i gets texture unit i (ProgramCache sets it
  // when it links the program), so no unit writes a layout(binding) of its own.
  std::vector<std::string> samplers;
  // A key naming the combination (defines, units, samplers), for the program cache.
  std::string key() const;
  // The texture unit of a sampler; -1: none of the units declares it.
  int textureUnit(const std::string& sampler) const;
};

struct ComposedShader {
  std::string source;
  // By GLSL source-string number: 0 the version and defines, then the units' files.
  std::vector<std::string> sourceNames;
};

// The folder the units are read from; throws std::runtime_error when none has them.
std::string shaderDirectory();
// One unit's text, read from the folder (not cached); throws std::runtime_error naming the
// file when it cannot be read.
std::string readShaderUnit(const std::string& name);
// The full source of one stage: version line, defines, the units' declarations each after a
// `// unit: NAME` line, the hooks filled (each section after `// NAME: section HOOK`), so a
// dump shows what was composed. Throws std::runtime_error naming the unit on a malformed
// pragma, a placeholder given twice or a section no placeholder takes.
ComposedShader composeShader(const ShaderRecipe& recipe);
// A compiler log with the source-string numbers of "N:L(C)" (Mesa) and "N(L)" (NVIDIA) messages
// replaced by the units' names: "classify_1d.glsl:12(3): error: ...".
std::string nameUnitsInLog(const std::string& log, const std::vector<std::string>& sourceNames);

}  // namespace ctvdb::gpu
