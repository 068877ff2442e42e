#include "gpu/program_cache.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <stdexcept>
#include <vector>

namespace ctvdb::gpu {
namespace {

GLuint compile(GLenum stage, const std::string& source, const std::string& key) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length) + 1, '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw std::runtime_error("shader compile failed (" + key + "):\n" + log.data());
  }
  return shader;
}

}  // namespace

ProgramCache::~ProgramCache() {
  for (const auto& [key, program] : programs_) glDeleteProgram(program);
}

unsigned ProgramCache::program(const ShaderRecipe& vertex, const ShaderRecipe& fragment) {
  const std::string key = vertex.key() + "|" + fragment.key();
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;
  const GLuint vs = compile(GL_VERTEX_SHADER, composeShader(vertex), vertex.key());
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, composeShader(fragment), fragment.key());
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length) + 1, '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw std::runtime_error("program link failed (" + key + "):\n" + log.data());
  }
  programs_[key] = program;
  return program;
}

}  // namespace ctvdb::gpu
