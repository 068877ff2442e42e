// Errors about bad input and failed output. Every message names the file and the problem.
#pragma once
#include <stdexcept>
#include <string>

namespace ctvdb::io {

// A file that cannot be read as what it claims to be: missing, truncated, a wrong header,
// impossible dimensions, an unsupported type. what() is "FILE: PROBLEM".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(file), problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, problem_;
};

// A file that could not be written (full disk, no permission). The previous file is left intact.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace ctvdb::io
