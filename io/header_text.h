// Small helpers for the text headers of MetaImage and NRRD: reading lines with their byte offsets,
// strict number parsing whose errors name the key, and resolving data file names.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace ctvdb::io::header {

std::string trim(std::string_view text);
std::string toLower(std::string_view text);
// Splits on spaces and tabs.
std::vector<std::string> splitWords(std::string_view text);

// Strict parsers: the whole word must be a number. Errors are InputError(file, "KEY: ...").
std::int64_t parseInt(const std::string& file, const std::string& key, const std::string& word);
double parseDouble(const std::string& file, const std::string& key, const std::string& word);
// Exactly `count` numbers separated by spaces.
std::vector<std::int64_t> parseInts(const std::string& file, const std::string& key, const std::string& value,
                                    std::size_t count);
std::vector<double> parseDoubles(const std::string& file, const std::string& key, const std::string& value,
                                 std::size_t count);
// True/False (any case), also 1/0 and yes/no.
bool parseBool(const std::string& file, const std::string& key, const std::string& value);

// `name` relative to the folder of `headerPath`, unless it is absolute.
std::string resolvePath(const std::string& headerPath, const std::string& name);
// Size in bytes; throws InputError "cannot open" if it does not exist or is not a regular file.
std::int64_t fileSize(const std::string& path);

// The file names of a printf pattern such as "slice%03d.raw" for first, first+step, ... up to last.
// Only one integer conversion (%d or %i with flags and width) is allowed, so a hostile header
// cannot smuggle in other conversions.
std::vector<std::string> expandFilePattern(const std::string& file, const std::string& pattern, std::int64_t first,
                                           std::int64_t last, std::int64_t step);

// Reads a header line by line and knows the byte offset just after the last line returned, which
// is where attached voxel data starts.
class LineReader {
 public:
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  // The next line without its "\n" or "\r\n"; false at the end of the file.
  bool next(std::string* line);
  std::int64_t offset() const { return offset_; }
  int lineNumber() const { return lineNumber_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::int64_t offset_ = 0;
  int lineNumber_ = 0;
};

}  // namespace ctvdb::io::header
