#include "io/skyscan_reader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "io/header_text.h"
#include "io/image_slices.h"
#include "io/info_override.h"
#include "io/ini_keys.h"
#include "io/input_error.h"
#include "io/tiff_reader.h"

namespace ctvdb::io {
namespace {

namespace fs = std::filesystem;

std::string findLog(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return path;
  std::vector<std::string> logs;
  for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = header::toLower(it->path().filename().string());
    if (name.size() > 8 && name.compare(name.size() - 8, 8, "_rec.log") == 0) logs.push_back(it->path().string());
  }
  if (logs.empty()) throw InputError(path, "no *_rec.log file: not a SkyScan reconstruction folder");
  std::sort(logs.begin(), logs.end());
  if (logs.size() > 1) throw InputError(path, "several *_rec.log files; name the one to read");
  return logs.front();
}

std::string extensionOf(const std::string& type) {
  const std::string t = header::toLower(header::trim(type));
  if (t == "bmp" || t == "png" || t == "jpg" || t == "jpeg") return t == "jpeg" ? "jpg" : t;
  if (t == "tif" || t == "tiff") return "tif";
  return "";
}

// PREFIX<digits>.<ext> files of the folder by their number.
std::map<std::int64_t, std::string> numberedSlices(const fs::path& dir, const std::string& prefix) {
  std::map<std::int64_t, std::string> slices;
  std::error_code ec;
  const std::string lp = header::toLower(prefix);
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string(), lower = header::toLower(name);
    const std::string dotExt = it->path().extension().string();
    if (dotExt.size() < 2 || extensionOf(dotExt.substr(1)).empty() || lower.compare(0, lp.size(), lp) != 0) continue;
    if (name.size() < lp.size() + dotExt.size()) continue;
    const std::string digits = name.substr(lp.size(), name.size() - lp.size() - dotExt.size());
    if (digits.empty() || digits.size() > 12 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    slices.emplace(std::stoll(digits), it->path().string());
  }
  return slices;
}

std::vector<std::string> sliceFiles(const std::string& log, const ini::Keys& k, const std::string& prefix) {
  const fs::path dir = fs::path(log).parent_path();
  const auto slices = numberedSlices(dir.empty() ? fs::path(".") : dir, prefix);
  const std::string* first = ini::find(k, {"reconstruction/first section"});
  const std::string* last = ini::find(k, {"reconstruction/last section"});
  std::vector<std::string> files;
  if (!first || !last) {
    for (const auto& [n, f] : slices) files.push_back(f);
    if (files.empty()) throw InputError(log, "no slice images named " + prefix + "<number>.bmp|png|tif|jpg beside the log");
    return files;
  }
  const std::int64_t a = ini::integer(log, "First Section", *first), b = ini::integer(log, "Last Section", *last);
  const std::string* stepText = ini::find(k, {"reconstruction/section to section step"});
  const std::int64_t step = stepText ? ini::integer(log, "Section to Section Step", *stepText) : 1;
  if (step <= 0 || b < a || (b - a) / step > 10'000'000)
    throw InputError(log, "sections " + *first + " to " + *last + " in steps of " + std::to_string(step) + " are impossible");
  for (std::int64_t n = a; n <= b; n += step) {
    const auto it = slices.find(n);
    if (it == slices.end()) throw InputError(log, "slice " + std::to_string(n) + " (" + prefix + std::to_string(n) + ".*) is missing");
    files.push_back(it->second);
  }
  return files;
}

void keepMetadata(const ini::Keys& k, SourceMetadata* m) {
  static const std::pair<const char*, const char*> kept[] = {
      {"system/scanner", "scanner"}, {"acquisition/source voltage (kv)", "voltage_kv"},
      {"acquisition/source current (ua)", "current_ua"}, {"acquisition/study date and time", "date"},
      {"acquisition/filter", "filter"}, {"acquisition/exposure (ms)", "exposure_ms"},
      {"reconstruction/reconstruction program", "reconstruction"}, {"reconstruction/pixel size (um)", "voxel_size_um"}};
  for (const auto& [from, to] : kept)
    if (const std::string* v = ini::find(k, {from})) m->set(to, *v);
  m->set("manufacturer", "Bruker SkyScan");
}

}  // namespace

SliceSourcePtr openSkyScan(const std::string& path) {
  const std::string log = findLog(path);
  const ini::Keys k = ini::parseKeys(ini::readHeaderText(log, "SkyScan log"));
  const std::string* pixel = ini::find(k, {"reconstruction/pixel size (um)", "acquisition/image pixel size (um)"});
  if (!pixel) throw InputError(log, "no Pixel Size (um) in [Reconstruction] or Image Pixel Size (um): not a SkyScan log?");
  const double um = ini::number(log, "Pixel Size (um)", *pixel);
  const std::string* prefixText = ini::find(k, {"reconstruction/filename prefix"});
  std::string prefix = prefixText ? header::trim(*prefixText) : fs::path(log).stem().string();
  const std::vector<std::string> files = sliceFiles(log, k, prefix);
  const std::string* stepText = ini::find(k, {"reconstruction/section to section step"});
  const double step = stepText ? static_cast<double>(ini::integer(log, "Section to Section Step", *stepText)) : 1.0;
  const bool tiff = extensionOf(fs::path(files.front()).extension().string().substr(1)) == "tif";
  ScanInfo geometry;
  SliceSourcePtr slices = tiff ? openTiffFiles(log, files) : openImageSlices(log, files, geometry);
  ScanInfo info = slices->info();
  info.spacing = {um / 1000, um / 1000, um * step / 1000};  // mm, as every other reader
  info.origin = {0, 0, 0};
  info.units = "mm";
  keepMetadata(k, &info.source);
  return overrideInfo(std::move(slices), info);
}

}  // namespace ctvdb::io
