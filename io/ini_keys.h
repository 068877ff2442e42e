// INI-style text headers ("key = value" lines under [sections]) as VGStudio .vgi, Nikon .xtekct
// and SkyScan _rec.log files write them. Keys are "section/key", lower case; the first
// occurrence wins. Lines starting with ';' or '#' and {block} lines are skipped.
#pragma once
#include <initializer_list>
#include <map>
#include <string>

namespace ctvdb::io::ini {

using Keys = std::map<std::string, std::string>;

// The file as text (a UTF-8 byte order mark removed). Throws InputError(path, "not a WHAT
// header: ...") for a missing file, one over 16 MB or one holding NUL bytes.
std::string readHeaderText(const std::string& path, const std::string& what);
Keys parseKeys(const std::string& text);

// The first of `names` present, or nullptr.
const std::string* find(const Keys& keys, std::initializer_list<const char*> names);
// The value of the first key, in any section, whose key part is `key` (lower case).
const std::string* findAnySection(const Keys& keys, const std::string& key);

// Strict numbers: the whole value must parse. Throw InputError(path, "KEY: ...").
double number(const std::string& path, const std::string& key, const std::string& value);
std::int64_t integer(const std::string& path, const std::string& key, const std::string& value);

}  // namespace ctvdb::io::ini
