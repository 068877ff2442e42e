#include "io/header_text.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <regex>
#include <sys/stat.h>

#include "io/input_error.h"

namespace ctvdb::io::header {

std::string trim(std::string_view text) {
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  std::size_t b = 0, e = text.size();
  while (b < e && isSpace(text[b])) ++b;
  while (e > b && isSpace(text[e - 1])) --e;
  return std::string(text.substr(b, e - b));
}

std::string toLower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string> splitWords(std::string_view text) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r') ++j;
    if (j > i) words.emplace_back(text.substr(i, j - i));
    i = j;
  }
  return words;
}

std::int64_t parseInt(const std::string& file, const std::string& key, const std::string& word) {
  std::int64_t value = 0;
  const char* begin = word.data() + (!word.empty() && word[0] == '+' ? 1 : 0);
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) throw InputError(file, key + ": number out of range '" + word + "'");
  if (ec != std::errc() || ptr != end || begin == end) throw InputError(file, key + ": bad number '" + word + "'");
  return value;
}

double parseDouble(const std::string& file, const std::string& key, const std::string& word) {
  // strtod accepts "nan" and "inf"; validateScanInfo rejects them with a clearer message later.
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size()) throw InputError(file, key + ": bad number '" + word + "'");
  if (errno == ERANGE && (value > 1.0 || value < -1.0))
    throw InputError(file, key + ": number out of range '" + word + "'");
  return value;
}

namespace {
void checkCount(const std::string& file, const std::string& key, const std::vector<std::string>& words,
                std::size_t count) {
  if (words.size() != count)
    throw InputError(file, key + ": expected " + std::to_string(count) + " numbers, got " +
                               std::to_string(words.size()));
}
}  // namespace

std::vector<std::int64_t> parseInts(const std::string& file, const std::string& key, const std::string& value,
                                    std::size_t count) {
  const auto words = splitWords(value);
  checkCount(file, key, words, count);
  std::vector<std::int64_t> out;
  for (const auto& w : words) out.push_back(parseInt(file, key, w));
  return out;
}

std::vector<double> parseDoubles(const std::string& file, const std::string& key, const std::string& value,
                                 std::size_t count) {
  const auto words = splitWords(value);
  checkCount(file, key, words, count);
  std::vector<double> out;
  for (const auto& w : words) out.push_back(parseDouble(file, key, w));
  return out;
}

bool parseBool(const std::string& file, const std::string& key, const std::string& value) {
  const std::string v = toLower(trim(value));
  if (v == "true" || v == "1" || v == "yes") return true;
  if (v == "false" || v == "0" || v == "no") return false;
  throw InputError(file, key + ": expected True or False, got '" + value + "'");
}

std::string resolvePath(const std::string& headerPath, const std::string& name) {
  if (!name.empty() && name[0] == '/') return name;
  const auto slash = headerPath.find_last_of('/');
  if (slash == std::string::npos) return name;
  return headerPath.substr(0, slash + 1) + name;
}

std::int64_t fileSize(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path, "cannot open: not a regular file");
  return static_cast<std::int64_t>(st.st_size);
}

std::vector<std::string> expandFilePattern(const std::string& file, const std::string& pattern, std::int64_t first,
                                           std::int64_t last, std::int64_t step) {
  static const std::regex onePercentD(R"(^[^%]*%[-+ 0#]*[0-9]{0,3}[di][^%]*$)");
  if (!std::regex_match(pattern, onePercentD))
    throw InputError(file, "file name pattern '" + pattern + "' needs exactly one %d conversion");
  if (step == 0 || (last - first) / step < 0)
    throw InputError(file, "file name pattern: cannot go from " + std::to_string(first) + " to " +
                               std::to_string(last) + " in steps of " + std::to_string(step));
  const std::int64_t count = (last - first) / step + 1;
  if (count > 10'000'000) throw InputError(file, "file name pattern: too many files (" + std::to_string(count) + ")");
  std::vector<std::string> names;
  for (std::int64_t i = 0; i < count; ++i) {
    char buf[4096];
    const long long index = static_cast<long long>(first + i * step);
    // The regex above guarantees a single integer conversion, so passing a long long via %lld is safe:
    // rewrite the conversion to take one.
    std::string fmt = pattern;
    const auto pos = fmt.find_first_of("di", fmt.find('%'));
    fmt.insert(pos, "ll");
    const int n = std::snprintf(buf, sizeof buf, fmt.c_str(), index);
    if (n < 0 || n >= static_cast<int>(sizeof buf)) throw InputError(file, "file name pattern: name too long");
    names.push_back(resolvePath(file, buf));
  }
  return names;
}

LineReader::LineReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
}

LineReader::~LineReader() {
  if (file_) std::fclose(file_);
}

bool LineReader::next(std::string* line) {
  // A header line longer than this means we are reading binary data, not a header.
  constexpr std::size_t kMaxLine = 1 << 20;
  line->clear();
  int c = std::getc(file_);
  if (c == EOF) return false;
  while (c != EOF) {
    ++offset_;
    if (c == '\n') break;
    if (c == '\0') throw InputError(path_, "line " + std::to_string(lineNumber_ + 1) + ": binary data in the header");
    line->push_back(static_cast<char>(c));
    if (line->size() > kMaxLine) throw InputError(path_, "header line too long: not a text header");
    c = std::getc(file_);
  }
  if (!line->empty() && line->back() == '\r') line->pop_back();
  ++lineNumber_;
  return true;
}

}  // namespace ctvdb::io::header
