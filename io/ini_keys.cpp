#include "io/ini_keys.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/header_text.h"
#include "io/input_error.h"

namespace ctvdb::io::ini {
namespace {
constexpr std::uintmax_t kMaxHeaderBytes = 16u << 20;  // real headers are a few KB
}

std::string readHeaderText(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "no such file");
  if (fs::file_size(path, ec) > kMaxHeaderBytes) throw InputError(path, "not a " + what + " header: the file is too large");
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path, "cannot read the file");
  std::string text = ss.str();
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (text.find('\0') != std::string::npos) throw InputError(path, "not a " + what + " header: binary data");
  return text;
}

Keys parseKeys(const std::string& text) {
  Keys keys;
  std::istringstream lines(text);
  std::string line, section;
  while (std::getline(lines, line)) {
    line = header::trim(line);
    if (line.empty() || line[0] == ';' || line[0] == '#' || line.front() == '{') continue;
    if (line.front() == '[' && line.back() == ']') {
      section = header::toLower(header::trim(line.substr(1, line.size() - 2)));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    keys.emplace(section + "/" + header::toLower(header::trim(line.substr(0, eq))), header::trim(line.substr(eq + 1)));
  }
  return keys;
}

const std::string* find(const Keys& keys, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const auto it = keys.find(name);
    if (it != keys.end()) return &it->second;
  }
  return nullptr;
}

const std::string* findAnySection(const Keys& keys, const std::string& key) {
  for (const auto& [k, v] : keys) {
    const auto slash = k.find('/');
    if (k.compare(slash + 1, std::string::npos, key) == 0) return &v;
  }
  return nullptr;
}

double number(const std::string& path, const std::string& key, const std::string& value) {
  return header::parseDouble(path, key, header::trim(value));
}

std::int64_t integer(const std::string& path, const std::string& key, const std::string& value) {
  return header::parseInt(path, key, header::trim(value));
}

}  // namespace ctvdb::io::ini
