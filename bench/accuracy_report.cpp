#include "bench/accuracy_report.h"

#include <cstdio>
#include <iostream>

#include "bench/pareto_plot.h"
#include "io/atomic_file.h"
#include "io/png_writer.h"

namespace ctvdb::bench {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string stepName(double s) { return fmt("%g", s); }

std::optional<std::size_t> bend(const std::vector<std::array<double, 2>>& pts) {
  if (pts.size() < 3) return std::nullopt;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : pts) {
    x0 = std::min(x0, p[0]);
    x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  }
  if (x1 <= x0 || y1 <= y0) return std::nullopt;
  auto nx = [&](double x) { return (x - x0) / (x1 - x0); };
  auto ny = [&](double y) { return (y - y0) / (y1 - y0); };
  const auto a = pts.front(), b = pts.back();
  const double ax = nx(a[0]), ay = ny(a[1]), bx = nx(b[0]), by = ny(b[1]);
  const double len = std::hypot(bx - ax, by - ay);
  if (len <= 0) return std::nullopt;
  std::size_t best = 0;
  double bestD = -1;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double d = std::abs((bx - ax) * (ay - ny(pts[i][1])) - (ax - nx(pts[i][0])) * (by - ay)) / len;
    if (d > bestD) {
      bestD = d;
      best = i;
    }
  }
  return best;
}

void AccuracyReport::table(const std::string& knob, const std::string& title, const std::vector<AccuracyRow>& rows,
                           const std::vector<std::string>& notes) {
  for (const auto& r : rows) all_.push_back(r);
  nlohmann::json t;
  t["knob"] = knob;
  t["title"] = title;
  t["notes"] = notes;
  nlohmann::json jr = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json o{{"setting", r.setting}, {"error_measure", r.measure}};
    o["time_ms"] = std::isfinite(r.ms) ? nlohmann::json(r.ms) : nlohmann::json(nullptr);
    o["error"] = std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json(std::isinf(r.error) ? "inf" : "n/a");
    jr.push_back(o);
  }
  t["rows"] = jr;
  j_["tables"].push_back(t);
  if (json_) return;
  std::printf("\n### %s\n\n", title.c_str());
  std::printf("| setting | time (ms, median of %d) | error measure | error |\n|---|---:|---|---:|\n", kAccuracyRepeats);
  for (const auto& r : rows)
    std::printf("| %s | %s | %s | %s |\n", r.setting.c_str(), std::isfinite(r.ms) ? fmt("%.1f", r.ms).c_str() : "-",
                r.measure.c_str(),
                std::isfinite(r.error) ? fmt("%.4g", r.error).c_str() : (std::isinf(r.error) ? "inf" : "-"));
  for (const auto& n : notes) std::printf("\n%s\n", n.c_str());
  std::fflush(stdout);
}

void AccuracyReport::header(const std::string& key, const nlohmann::json& value) {
  j_[key] = value;
  if (!json_) std::printf("%s: %s\n", key.c_str(), value.is_string() ? value.get<std::string>().c_str() : value.dump().c_str());
}

void AccuracyReport::finish() {
  if (json_) std::cout << j_.dump(2) << std::endl;
}

namespace {

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void writeAccuracyPlot(const std::string& prefix, const std::vector<StepSeries>& steps,
                       const std::vector<AccuracyRow>& rows, const std::string& scan) {
  static const std::array<std::array<std::uint8_t, 3>, 4> colours{
      {{{200, 40, 40}}, {{40, 90, 200}}, {{230, 140, 20}}, {{40, 160, 70}}}};
  std::vector<PlotSeries> series;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    PlotSeries s;
    s.name = steps[i].name;
    s.colour = colours[i % colours.size()];
    for (const auto& p : steps[i].msPsnr)
      s.points.push_back({std::log10(std::max(p[0], 1e-3)), std::isinf(p[1]) ? NAN : p[1]});
    series.push_back(s);
  }
  const PlotAxes axes = fitAxes(series);
  io::writePng(prefix + "_step.png", plotSeries(series, axes));
  io::writeFileAtomically(prefix + "_step_legend.txt",
                          "ctvdb bench accuracy " + scan + ": sampling step, error against time (points in step order 4 ... 0.25)\n" +
                              plotLegend(series, axes, "log10 time (ms)", "PSNR (dB) against the CPU reference at step 0.0625"));
  std::string csv = "# ctvdb bench accuracy " + scan + "; " + prefix + "_step.png: x = log10 time_ms, y = PSNR dB (legend: " +
                    prefix + "_step_legend.txt)\nknob,setting,time_ms,error_measure,error\n";
  for (const auto& r : rows)
    csv += csvCell(r.knob) + "," + csvCell(r.setting) + "," + (std::isfinite(r.ms) ? fmt("%.3f", r.ms) : "") + "," +
           csvCell(r.measure) + "," + (std::isfinite(r.error) ? fmt("%.6g", r.error) : std::isinf(r.error) ? "inf" : "") +
           "\n";
  io::writeFileAtomically(prefix + "_accuracy.csv", csv);
}

}  // namespace ctvdb::bench
