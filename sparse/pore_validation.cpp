#include "sparse/pore_validation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "io/input_error.h"

namespace ctvdb::sparse {

double TruthPore::equivalentRadius() const { return std::cbrt(3.0 * volumeVoxels / (4.0 * M_PI)); }

std::vector<TruthPore> readPhantomTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::InputError(path, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
    std::map<int, TruthPore> groups;
    std::map<int, double> weight;
    for (const auto& p : j.at("pores")) {
      const int g = p.at("group").get<int>();
      const double v = p.at("volume_voxels").get<double>();
      TruthPore& t = groups[g];
      t.group = g;
      for (int a = 0; a < 3; ++a) t.center[a] += v * p.at("center_index")[a].get<double>();
      weight[g] += v;
    }
    for (auto& [g, t] : groups)
      for (int a = 0; a < 3; ++a) t.center[a] /= weight[g];
    for (const auto& g : j.at("groups")) groups[g.at("group").get<int>()].volumeVoxels = g.at("volume_voxels").get<double>();
    std::vector<TruthPore> out;
    for (auto& [g, t] : groups) out.push_back(t);
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError(path, std::string("not a phantom truth file: ") + e.what());
  }
}

namespace {

// Greedy one-to-one matching, closest pairs first (ties by index): a found pore matches a true
// one within max(2, its equivalent radius) voxels of its centre. Fills v.matchOfTruth and
// v.matchOfFound (-1: unmatched).
void matchPores(const std::vector<TruthPore>& truth, const std::vector<Pore>& found, PoreValidation& v) {
  struct Pair {
    double d;
    std::size_t t, f;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t f = 0; f < found.size(); ++f) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(truth[t].center[a] - found[f].centroidIndex[a], 2);
      const double d = std::sqrt(d2);
      if (d <= std::max(2.0, truth[t].equivalentRadius())) pairs.push_back({d, t, f});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d < b.d || (a.d == b.d && (a.t < b.t || (a.t == b.t && a.f < b.f)));
  });
  v.matchOfTruth.assign(truth.size(), -1);
  v.matchOfFound.assign(found.size(), -1);
  for (const auto& p : pairs)
    if (v.matchOfTruth[p.t] < 0 && v.matchOfFound[p.f] < 0) {
      v.matchOfTruth[p.t] = static_cast<int>(p.f);
      v.matchOfFound[p.f] = static_cast<int>(p.t);
    }
}

// The size classes by equivalent radius (< 1.5, 1.5 - 3, 3 - 5, >= 5) and >= 1.5 (all).
void addSizeClasses(PoreValidation& v) {
  const double edges[] = {0.0, 1.5, 3.0, 5.0, 1e30};
  const char* labels[] = {"< 1.5", "1.5 - 3", "3 - 5", ">= 5"};
  for (int c = 0; c < 4; ++c) v.classes.push_back({labels[c], edges[c], edges[c + 1]});
  v.atLeast1_5 = {">= 1.5 (all)", 1.5, 1e30};
}

// The classes a radius r counts in.
std::vector<SizeClassScore*> classesOf(PoreValidation& v, double r) {
  std::vector<SizeClassScore*> out;
  for (auto& c : v.classes)
    if (r >= c.radiusMin && r < c.radiusMax) out.push_back(&c);
  if (r >= 1.5) out.push_back(&v.atLeast1_5);
  return out;
}

// The mean and the median of a class's relative volume errors e.
void finishVolumeErrors(SizeClassScore& c, std::vector<double>& e) {
  if (c.matchedTruth) c.meanAbsVolumeError /= c.matchedTruth;
  if (e.empty()) return;
  std::sort(e.begin(), e.end());
  c.medianAbsVolumeError = e.size() % 2 ? e[e.size() / 2] : 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);
}

}  // namespace

PoreValidation validatePores(const std::vector<TruthPore>& truth, const std::vector<Pore>& found) {
  PoreValidation v;
  matchPores(truth, found, v);
  addSizeClasses(v);
  const std::vector<SizeClassScore*> all{&v.classes[0], &v.classes[1], &v.classes[2], &v.classes[3], &v.atLeast1_5};
  std::map<const SizeClassScore*, std::vector<double>> errors;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (SizeClassScore* c : classesOf(v, truth[t].equivalentRadius())) {
      c->truth++;
      if (v.matchOfTruth[t] < 0) continue;
      c->matchedTruth++;
      const double e = std::abs(found[v.matchOfTruth[t]].volumeVoxels - truth[t].volumeVoxels) / truth[t].volumeVoxels;
      c->meanAbsVolumeError += e;
      errors[c].push_back(e);
    }
  }
  for (std::size_t f = 0; f < found.size(); ++f) {
    // A matched pore counts in its truth's class; an unmatched one in the class of its own size.
    const double r = v.matchOfFound[f] >= 0 ? truth[v.matchOfFound[f]].equivalentRadius()
                                            : std::cbrt(3.0 * found[f].volumeVoxels / (4.0 * M_PI));
    for (SizeClassScore* c : classesOf(v, r)) {
      c->found++;
      if (v.matchOfFound[f] >= 0) c->matchedFound++;
    }
  }
  for (SizeClassScore* c : all) finishVolumeErrors(*c, errors[c]);
  return v;
}

std::string PoreValidation::table() const {
  std::string s =
      "| equivalent radius (voxels) | true pores | found | recall | precision | median volume error | mean volume error |\n";
  s += "| --- | --- | --- | --- | --- | --- | --- |\n";
  char line[256];
  for (const auto* c : {&classes[0], &classes[1], &classes[2], &classes[3], &atLeast1_5}) {
    std::snprintf(line, sizeof(line), "| %s | %d | %d | %.3f | %.3f | %.1f %% | %.1f %% |\n", c->label.c_str(), c->truth,
                  c->found, c->recall(), c->precision(), 100.0 * c->medianAbsVolumeError, 100.0 * c->meanAbsVolumeError);
    s += line;
  }
  return s;
}

}  // namespace ctvdb::sparse
