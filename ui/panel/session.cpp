#include "ui/panel/session.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/input_error.h"

namespace ctvdb::panel {
namespace {

using nlohmann::json;

// A problem with one key; parseSession adds the file name.
class KeyError {
 public:
  KeyError(std::string key, std::string problem) : key_(std::move(key)), problem_(std::move(problem)) {}
  std::string message() const { return key_ + ": " + problem_; }

 private:
  std::string key_, problem_;
};

const char* kindName(io::WidgetKind k) {
  switch (k) {
    case io::WidgetKind::Solid: return "solid";
    case io::WidgetKind::Peak: return "peak";
    case io::WidgetKind::Gauss: return "gauss";
    case io::WidgetKind::Free: return "free";
  }
  return "?";
}

json rgbaJson(const std::array<double, 4>& c) { return json::array({c[0], c[1], c[2], c[3]}); }
json vec3Json(const std::array<double, 3>& v) { return json::array({v[0], v[1], v[2]}); }

// ---- reading helpers: every one names the key it reads ----

const json* member(const json& obj, const char* name) {
  const auto it = obj.find(name);
  return it == obj.end() || it->is_null() ? nullptr : &*it;
}

void requireObject(const json& j, const std::string& key) {
  if (!j.is_object()) throw KeyError(key, "must be an object");
}

double getNumber(const json& obj, const char* name, const std::string& prefix, double fallback) {
  const json* j = member(obj, name);
  if (!j) return fallback;
  if (!j->is_number()) throw KeyError(prefix + name, "must be a number");
  const double v = j->get<double>();
  if (!std::isfinite(v)) throw KeyError(prefix + name, "must be finite");
  return v;
}

double getPositive(const json& obj, const char* name, const std::string& prefix, double fallback) {
  const double v = getNumber(obj, name, prefix, fallback);
  if (!(v > 0)) throw KeyError(prefix + name, "must be a number > 0");
  return v;
}

bool getBool(const json& obj, const char* name, const std::string& prefix, bool fallback) {
  const json* j = member(obj, name);
  if (!j) return fallback;
  if (!j->is_boolean()) throw KeyError(prefix + name, "must be true or false");
  return j->get<bool>();
}

std::string getString(const json& obj, const char* name, const std::string& prefix, const std::string& fallback) {
  const json* j = member(obj, name);
  if (!j) return fallback;
  if (!j->is_string()) throw KeyError(prefix + name, "must be a string");
  return j->get<std::string>();
}

std::int64_t getInteger(const json& obj, const char* name, const std::string& prefix, std::int64_t fallback) {
  const json* j = member(obj, name);
  if (!j) return fallback;
  if (!j->is_number_integer()) throw KeyError(prefix + name, "must be a whole number");
  return j->get<std::int64_t>();
}

std::vector<double> numberArray(const json& j, const std::string& key, std::size_t size) {
  if (!j.is_array() || (size > 0 && j.size() != size))
    throw KeyError(key, size > 0 ? "must be an array of " + std::to_string(size) + " numbers" : "must be an array of numbers");
  std::vector<double> out;
  for (const json& e : j) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) throw KeyError(key, "must hold only finite numbers");
    out.push_back(e.get<double>());
  }
  return out;
}

template <std::size_t N>
std::array<double, N> getArray(const json& obj, const char* name, const std::string& prefix, const std::array<double, N>& fallback) {
  const json* j = member(obj, name);
  if (!j) return fallback;
  const auto v = numberArray(*j, prefix + name, N);
  std::array<double, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
  return out;
}

std::array<double, 4> colour(const json& j, const std::string& key) {
  const auto v = numberArray(j, key, 4);
  for (double c : v)
    if (c < 0 || c > 1) throw KeyError(key, "colour components must be in [0,1]");
  return {v[0], v[1], v[2], v[3]};
}

io::Widget readWidget(const json& j, const std::string& key) {
  requireObject(j, key);
  io::Widget w;
  const std::string kind = getString(j, "kind", key + ".", "");
  if (kind == "solid") w.kind = io::WidgetKind::Solid;
  else if (kind == "peak") w.kind = io::WidgetKind::Peak;
  else if (kind == "gauss") w.kind = io::WidgetKind::Gauss;
  else if (kind == "free") w.kind = io::WidgetKind::Free;
  else throw KeyError(key + ".kind", "must be solid, peak, gauss or free");
  for (const char* name : {"x", "y", "w", "h"})
    if (!member(j, name)) throw KeyError(key + "." + name, "missing");
  w.x = getNumber(j, "x", key + ".", 0);
  w.y = getNumber(j, "y", key + ".", 0);
  w.w = getPositive(j, "w", key + ".", 1);
  w.h = getPositive(j, "h", key + ".", 1);
  const json* c = member(j, "rgba");
  if (!c) throw KeyError(key + ".rgba", "missing");
  if (c->is_array() && !c->empty() && c->at(0).is_array()) {
    if (c->size() != 4) throw KeyError(key + ".rgba", "must be one colour or four (free widgets)");
    for (std::size_t v = 0; v < 4; ++v) w.rgba[v] = colour(c->at(v), key + ".rgba[" + std::to_string(v) + "]");
    if (w.kind != io::WidgetKind::Free && !(w.rgba[1] == w.rgba[0] && w.rgba[2] == w.rgba[0] && w.rgba[3] == w.rgba[0]))
      throw KeyError(key + ".rgba", "only a free widget has four colours");
  } else {
    const auto one = colour(*c, key + ".rgba");
    w.rgba = {one, one, one, one};
  }
  return w;
}

json widgetJson(const io::Widget& w) {
  json j = {{"kind", kindName(w.kind)}, {"x", w.x}, {"y", w.y}, {"w", w.w}, {"h", w.h}};
  const bool one = w.rgba[1] == w.rgba[0] && w.rgba[2] == w.rgba[0] && w.rgba[3] == w.rgba[0];
  if (w.kind != io::WidgetKind::Free || one) {
    j["rgba"] = rgbaJson(w.rgba[0]);
  } else {
    json all = json::array();
    for (const auto& c : w.rgba) all.push_back(rgbaJson(c));
    j["rgba"] = all;
  }
  return j;
}

void readViews(const json& j, SessionViews& v) {
  const json* vj = member(j, "views");
  if (!vj) return;
  requireObject(*vj, "views");
  const std::string layout = getString(*vj, "layout", "views.", toString(v.layout));
  if (!parseViewLayout(layout, &v.layout)) throw KeyError("views.layout", "must be 2x2, 3d, axial, coronal, sagittal or oblique");
  if (const json* c = member(*vj, "crosshair")) {
    const auto ijk = numberArray(*c, "views.crosshair", 3);
    std::array<std::int64_t, 3> out;
    for (int a = 0; a < 3; ++a) {
      if (ijk[a] < 0 || ijk[a] != std::floor(ijk[a])) throw KeyError("views.crosshair", "must be three whole numbers >= 0");
      out[a] = static_cast<std::int64_t>(ijk[a]);
    }
    v.crosshair = out;
  }
  v.overlayPores = getBool(*vj, "overlay_pores", "views.", v.overlayPores);
  const std::string by = getString(*vj, "colour_by", "views.", toString(v.colouring));
  if (!parsePoreColouring(by, &v.colouring)) throw KeyError("views.colour_by", "must be size or significance");
  const json* wj = member(*vj, "windows");
  if (!wj) return;
  requireObject(*wj, "views.windows");
  for (int o = 0; o < sparse::kSliceOrientationCount; ++o) {
    const char* name = sparse::toString(static_cast<sparse::SliceOrientation>(o));
    const json* w = member(*wj, name);
    if (!w) continue;
    const auto lh = numberArray(*w, std::string("views.windows.") + name, 2);
    if (!(lh[1] > lh[0])) throw KeyError(std::string("views.windows.") + name, "must be [low, high] with low < high");
    v.windows[static_cast<std::size_t>(o)] = GreyWindow{lh[0], lh[1]};
  }
}

json viewsJson(const SessionViews& v) {
  json j = {{"layout", toString(v.layout)}, {"overlay_pores", v.overlayPores}, {"colour_by", toString(v.colouring)}};
  j["crosshair"] = v.crosshair ? json::array({(*v.crosshair)[0], (*v.crosshair)[1], (*v.crosshair)[2]}) : json(nullptr);
  json windows = json::object();
  for (int o = 0; o < sparse::kSliceOrientationCount; ++o) {
    const auto& w = v.windows[static_cast<std::size_t>(o)];
    windows[sparse::toString(static_cast<sparse::SliceOrientation>(o))] = w ? json::array({w->low, w->high}) : json(nullptr);
  }
  j["windows"] = windows;
  return j;
}

}  // namespace

bool SessionViews::operator==(const SessionViews& o) const {
  return layout == o.layout && crosshair == o.crosshair && overlayPores == o.overlayPores && colouring == o.colouring &&
         windows == o.windows;
}

bool SessionScan::operator==(const SessionScan& o) const {
  return path == o.path && dims == o.dims && type == o.type && spacing == o.spacing && endian == o.endian &&
         headerBytes == o.headerBytes && air == o.air && noCache == o.noCache && quantize == o.quantize;
}

const std::array<double, 3>& Session::target() const {
  const auto& t = render.camera.target;
  return t[0] != 0 || t[1] != 0 || t[2] != 0 ? t : cameraTarget;
}

bool Session::operator==(const Session& o) const {
  const auto& a = render;
  const auto& b = o.render;
  const bool renderEqual =
      a.mode == b.mode && a.stepVoxels == b.stepVoxels && a.earlyTermination == b.earlyTermination &&
      a.jitter == b.jitter && a.jitterSeed == b.jitterSeed && a.isoValue == b.isoValue &&
      a.isoRefinement == b.isoRefinement && a.skipping == b.skipping && a.gradient == b.gradient &&
      a.camera.azimuthDeg == b.camera.azimuthDeg &&
      a.camera.elevationDeg == b.camera.elevationDeg && a.camera.distance == b.camera.distance &&
      a.camera.fovYDeg == b.camera.fovYDeg && a.clip.enabled == b.clip.enabled && a.clip.min == b.clip.min &&
      a.clip.max == b.clip.max && a.clip.layer == b.clip.layer && a.clip.illuminated == b.clip.illuminated &&
      a.light.ka == b.light.ka && a.light.kd == b.light.kd && a.light.ks == b.light.ks &&
      a.light.shininess == b.light.shininess && a.background == b.background;
  bool tf1dEqual = tf1d.space == o.tf1d.space && tf1d.points.size() == o.tf1d.points.size();
  for (std::size_t i = 0; tf1dEqual && i < tf1d.points.size(); ++i)
    tf1dEqual = tf1d.points[i].x == o.tf1d.points[i].x && tf1d.points[i].rgba == o.tf1d.points[i].rgba;
  return scan == o.scan && renderEqual && coarseStep == o.coarseStep && atlasBudgetMb == o.atlasBudgetMb && target() == o.target() && tf1dEqual &&
         tf2dMode == o.tf2dMode && tf2d == o.tf2d && histogram.colour == o.histogram.colour &&
         histogram.capFraction == o.histogram.capFraction && views == o.views;
}

std::string formatSession(const Session& s) {
  json j;
  j["ctvdb-session"] = kSessionVersion;
  json scan = {{"path", s.scan.path},           {"dims", s.scan.dims},
               {"type", s.scan.type},           {"spacing", s.scan.spacing},
               {"endian", s.scan.endian},       {"header_bytes", s.scan.headerBytes},
               {"no_cache", s.scan.noCache},    {"quantize", s.scan.quantize}};
  scan["air"] = s.scan.air ? json(*s.scan.air) : json(nullptr);
  j["scan"] = scan;
  const render::RenderParams& r = s.render;
  j["render"] = {{"mode", render::toString(r.mode)},
                 {"step", r.stepVoxels},
                 {"coarse_step", s.coarseStep},
                 {"early_termination", r.earlyTermination},
                 {"jitter", r.jitter},
                 {"jitter_seed", r.jitterSeed},
                 {"iso_value", r.isoValue},
                 {"iso_refinement", r.isoRefinement},
                 {"skipping", r.skipping},
                 {"gradient", render::toString(r.gradient)},
                 {"background", json::array({r.background[0], r.background[1], r.background[2], r.background[3]})},
                 {"light", {{"ka", r.light.ka}, {"kd", r.light.kd}, {"ks", r.light.ks}, {"shininess", r.light.shininess}}}};
  j["render"]["atlas_budget_mb"] = s.atlasBudgetMb ? json(*s.atlasBudgetMb) : json("auto");
  j["camera"] = {{"azimuth", r.camera.azimuthDeg}, {"elevation", r.camera.elevationDeg},
                 {"distance", r.camera.distance},  {"fov_y", r.camera.fovYDeg},
                 {"target", vec3Json(s.target())}};
  j["clip"] = {{"enabled", r.clip.enabled}, {"min", vec3Json(r.clip.min)}, {"max", vec3Json(r.clip.max)},
               {"layer", r.clip.layer}, {"illuminated", r.clip.illuminated}};
  json points = json::array();
  for (const auto& p : s.tf1d.points) points.push_back({p.x, p.rgba[0], p.rgba[1], p.rgba[2], p.rgba[3]});
  j["tf1d"] = {{"space", s.tf1d.space == io::TransferFunction1D::Space::Values ? "values" : "normalized"},
               {"points", points}};
  j["tf2d_mode"] = toString(s.tf2dMode);
  json tf2d = json::object();
  for (int m = 0; m < kTf2dModeCount; ++m) {
    json widgets = json::array();
    for (const auto& w : s.tf2d[static_cast<std::size_t>(m)].widgets) widgets.push_back(widgetJson(w));
    tf2d[toString(static_cast<Tf2dMode>(m))] = widgets;
  }
  j["tf2d"] = tf2d;
  j["histogram"] = {{"colour", s.histogram.colour}, {"cap_fraction", s.histogram.capFraction}};
  j["views"] = viewsJson(s.views);
  // nlohmann writes doubles with enough digits to read back exactly.
  return j.dump(2) + "\n";
}

namespace {

json parseJson(const std::string& text, const std::string& nameForErrors) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers past a double
    // e.what() carries "line L, column C" for syntax errors.
    std::string what = e.what();
    const auto at = what.find("parse error");
    throw io::InputError(nameForErrors, "not a valid session (JSON " + (at == std::string::npos ? what : what.substr(at)) + ")");
  }
}

void readVersion(const json& j) {
  if (!j.is_object()) throw KeyError("session", "must be a JSON object");
  const json* version = member(j, "ctvdb-session");
  if (!version) throw KeyError("ctvdb-session", "missing (not a ctvdb session file?)");
  if (!version->is_number_integer()) throw KeyError("ctvdb-session", "must be the format version, a whole number");
  const auto v = version->get<std::int64_t>();
  if (v < 1) throw KeyError("ctvdb-session", "version " + std::to_string(v) + " is not valid");
  if (v > kSessionVersion)
    throw KeyError("ctvdb-session", "version " + std::to_string(v) + " is newer than this ctvdb reads (" +
                                        std::to_string(kSessionVersion) + ")");
}

void readScan(const json& j, SessionScan& scan) {
  const json* sj = member(j, "scan");
  if (!sj) throw KeyError("scan", "missing");
  requireObject(*sj, "scan");
  if (!member(*sj, "path")) throw KeyError("scan.path", "missing");
  scan.path = getString(*sj, "path", "scan.", "");
  if (scan.path.empty()) throw KeyError("scan.path", "must not be empty");
  if (const json* d = member(*sj, "dims")) {
    const auto dims = numberArray(*d, "scan.dims", 0);
    if (!dims.empty() && dims.size() != 3) throw KeyError("scan.dims", "must be empty or three whole numbers > 0");
    for (double x : dims) {
      if (!(x > 0) || x != std::floor(x)) throw KeyError("scan.dims", "must be empty or three whole numbers > 0");
      scan.dims.push_back(static_cast<std::int64_t>(x));
    }
  }
  scan.type = getString(*sj, "type", "scan.", "");
  if (!scan.type.empty() && scan.type != "uint8" && scan.type != "int16" && scan.type != "uint16" && scan.type != "float32")
    throw KeyError("scan.type", "must be uint8, int16, uint16 or float32 (or empty)");
  if (const json* sp = member(*sj, "spacing")) {
    const auto spacing = numberArray(*sp, "scan.spacing", 0);
    if (!spacing.empty() && spacing.size() != 3) throw KeyError("scan.spacing", "must be empty or three numbers > 0");
    for (double x : spacing)
      if (!(x > 0)) throw KeyError("scan.spacing", "must be empty or three numbers > 0");
    scan.spacing = spacing;
  }
  scan.endian = getString(*sj, "endian", "scan.", "little");
  if (scan.endian != "little" && scan.endian != "big") throw KeyError("scan.endian", "must be little or big");
  scan.headerBytes = getInteger(*sj, "header_bytes", "scan.", 0);
  if (scan.headerBytes < 0) throw KeyError("scan.header_bytes", "must be >= 0");
  if (member(*sj, "air")) scan.air = getNumber(*sj, "air", "scan.", 0);
  scan.noCache = getBool(*sj, "no_cache", "scan.", false);
  scan.quantize = getBool(*sj, "quantize", "scan.", false);
}

void readAtlasBudget(const json& rj, Session& s) {
  const json* budget = member(rj, "atlas_budget_mb");
  if (!budget) return;
  if (budget->is_string() && budget->get<std::string>() == "auto") s.atlasBudgetMb.reset();
  else if (budget->is_number() && budget->get<double>() > 0) s.atlasBudgetMb = budget->get<double>();
  else throw KeyError("render.atlas_budget_mb", "must be a number of MiB > 0 or \"auto\"");
}

void readLight(const json& rj, render::Lighting& light) {
  const json* lj = member(rj, "light");
  if (!lj) return;
  requireObject(*lj, "render.light");
  light.ka = getNumber(*lj, "ka", "render.light.", light.ka);
  light.kd = getNumber(*lj, "kd", "render.light.", light.kd);
  light.ks = getNumber(*lj, "ks", "render.light.", light.ks);
  light.shininess = getNumber(*lj, "shininess", "render.light.", light.shininess);
}

void readRender(const json& j, Session& s) {
  render::RenderParams& r = s.render;
  const json* rj = member(j, "render");
  if (!rj) return;
  requireObject(*rj, "render");
  const std::string mode = getString(*rj, "mode", "render.", render::toString(r.mode));
  if (!render::parseRenderMode(mode, &r.mode)) throw KeyError("render.mode", "unknown render mode '" + mode + "'");
  r.stepVoxels = getPositive(*rj, "step", "render.", r.stepVoxels);
  s.coarseStep = getPositive(*rj, "coarse_step", "render.", s.coarseStep);
  readAtlasBudget(*rj, s);
  r.earlyTermination = getNumber(*rj, "early_termination", "render.", r.earlyTermination);
  if (!(r.earlyTermination > 0 && r.earlyTermination <= 1)) throw KeyError("render.early_termination", "must be in (0, 1]");
  r.jitter = getBool(*rj, "jitter", "render.", r.jitter);
  const std::int64_t seed = getInteger(*rj, "jitter_seed", "render.", r.jitterSeed);
  if (seed < 0 || seed > 0xFFFFFFFFll) throw KeyError("render.jitter_seed", "must be in 0..4294967295");
  r.jitterSeed = static_cast<std::uint32_t>(seed);
  r.isoValue = getNumber(*rj, "iso_value", "render.", r.isoValue);
  const std::int64_t refinement = getInteger(*rj, "iso_refinement", "render.", r.isoRefinement);
  if (refinement < 0 || refinement > 64) throw KeyError("render.iso_refinement", "must be in 0..64");
  r.isoRefinement = static_cast<int>(refinement);
  r.skipping = getBool(*rj, "skipping", "render.", r.skipping);
  const std::string gradient = getString(*rj, "gradient", "render.", render::toString(r.gradient));
  if (!render::parseGradientOperator(gradient, &r.gradient))
    throw KeyError("render.gradient", "must be central, precomputed or sobel");
  if (const json* bg = member(*rj, "background")) {
    const auto c = colour(*bg, "render.background");
    for (int k = 0; k < 4; ++k) r.background[static_cast<std::size_t>(k)] = static_cast<float>(c[static_cast<std::size_t>(k)]);
  }
  readLight(*rj, r.light);
}

void readCamera(const json& j, Session& s) {
  render::Camera& c = s.render.camera;
  const json* cj = member(j, "camera");
  if (!cj) return;
  requireObject(*cj, "camera");
  c.azimuthDeg = getNumber(*cj, "azimuth", "camera.", c.azimuthDeg);
  c.elevationDeg = getNumber(*cj, "elevation", "camera.", c.elevationDeg);
  if (std::abs(c.elevationDeg) > 90) throw KeyError("camera.elevation", "must be in [-90, 90]");
  c.distance = getPositive(*cj, "distance", "camera.", c.distance);
  c.fovYDeg = getNumber(*cj, "fov_y", "camera.", c.fovYDeg);
  if (!(c.fovYDeg > 0 && c.fovYDeg < 180)) throw KeyError("camera.fov_y", "must be in (0, 180)");
  s.cameraTarget = getArray<3>(*cj, "target", "camera.", s.cameraTarget);
  c.target = s.cameraTarget;
}

void readClip(const json& j, render::ClipBox& clip) {
  const json* kj = member(j, "clip");
  if (!kj) return;
  requireObject(*kj, "clip");
  clip.enabled = getBool(*kj, "enabled", "clip.", clip.enabled);
  clip.min = getArray<3>(*kj, "min", "clip.", clip.min);
  clip.max = getArray<3>(*kj, "max", "clip.", clip.max);
  clip.layer = getNumber(*kj, "layer", "clip.", clip.layer);
  if (clip.layer < 0) throw KeyError("clip.layer", "must be >= 0");
  clip.illuminated = getBool(*kj, "illuminated", "clip.", clip.illuminated);
}

void readTf1d(const json& j, io::TransferFunction1D& tf) {
  const json* tj = member(j, "tf1d");
  if (!tj) return;
  requireObject(*tj, "tf1d");
  const std::string space = getString(*tj, "space", "tf1d.", "normalized");
  if (space == "normalized") tf.space = io::TransferFunction1D::Space::Normalized;
  else if (space == "values") tf.space = io::TransferFunction1D::Space::Values;
  else throw KeyError("tf1d.space", "must be normalized or values");
  const json* pj = member(*tj, "points");
  if (!pj) return;
  if (!pj->is_array()) throw KeyError("tf1d.points", "must be an array of [x, r, g, b, a]");
  for (std::size_t i = 0; i < pj->size(); ++i) {
    const std::string key = "tf1d.points[" + std::to_string(i) + "]";
    const auto xs = numberArray(pj->at(i), key, 5);
    io::ControlPoint p;
    p.x = xs[0];
    for (std::size_t k = 0; k < 4; ++k) {
      if (xs[k + 1] < 0 || xs[k + 1] > 1) throw KeyError(key, "colour components must be in [0,1]");
      p.rgba[k] = xs[k + 1];
    }
    if (!tf.points.empty() && p.x < tf.points.back().x) throw KeyError(key, "points must be sorted by x");
    tf.points.push_back(p);
  }
}

void readTf2d(const json& j, Session& s) {
  const std::string mode = getString(j, "tf2d_mode", "", "gm");
  if (!parseTf2dMode(mode, &s.tf2dMode)) throw KeyError("tf2d_mode", "must be gm, lh or fs");
  const json* tj = member(j, "tf2d");
  if (!tj) return;
  requireObject(*tj, "tf2d");
  for (auto it = tj->begin(); it != tj->end(); ++it) {
    Tf2dMode m;
    if (!parseTf2dMode(it.key(), &m)) throw KeyError("tf2d." + it.key(), "unknown mode (gm, lh, fs)");
    if (!it->is_array()) throw KeyError("tf2d." + it.key(), "must be an array of widgets");
    auto& tf = s.tf2d[static_cast<std::size_t>(m)];
    tf.widgets.clear();
    for (std::size_t i = 0; i < it->size(); ++i)
      tf.widgets.push_back(readWidget(it->at(i), "tf2d." + it.key() + "[" + std::to_string(i) + "]"));
  }
}

void readHistogram(const json& j, HistogramViewOptions& h) {
  const json* hj = member(j, "histogram");
  if (!hj) return;
  requireObject(*hj, "histogram");
  h.colour = getBool(*hj, "colour", "histogram.", false);
  h.capFraction = getNumber(*hj, "cap_fraction", "histogram.", 0);
  if (h.capFraction > 1) throw KeyError("histogram.cap_fraction", "must be at most 1");
}

}  // namespace

Session parseSession(const std::string& text, const std::string& nameForErrors) {
  const json j = parseJson(text, nameForErrors);
  Session s;
  try {
    readVersion(j);
    readScan(j, s.scan);
    readRender(j, s);
    readCamera(j, s);
    readClip(j, s.render.clip);
    readTf1d(j, s.tf1d);
    readTf2d(j, s);
    readHistogram(j, s.histogram);
    readViews(j, s.views);
  } catch (const KeyError& e) {
    throw io::InputError(nameForErrors, e.message());
  } catch (const json::exception& e) {
    throw io::InputError(nameForErrors, std::string("not a valid session (") + e.what() + ")");
  }
  return s;
}

void writeSession(const std::string& path, const Session& session) {
  io::writeFileAtomically(path, formatSession(session));
}

Session readSession(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "cannot open the session file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw io::InputError(path, "cannot read the session file");
  return parseSession(text.str(), path);
}

std::string resolveScanPath(const Session& session, const std::string& sessionPath) {
  const std::string& p = session.scan.path;
  if (p.empty() || p[0] == '/') return p;
  const auto slash = sessionPath.find_last_of('/');
  if (slash == std::string::npos) return p;
  return sessionPath.substr(0, slash + 1) + p;
}

}  // namespace ctvdb::panel
