// The tables, plot and CSV of `ctvdb bench accuracy` (bench/accuracy_bench.cpp): rows of knob,
// setting, time and error, printed as Markdown tables or gathered into one JSON object; the
// step knob's Pareto plot; where a curve of (log time, error) bends. No GL here.
#pragma once
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace ctvdb::bench {

constexpr int kAccuracyRepeats = 3;

struct AccuracyRow {
  std::string knob, setting;
  double ms = NAN;  // NAN: no time (the row was not run)
  std::string measure;
  double error = NAN;
};

// The median of kAccuracyRepeats timed calls of f, in ms.
template <typename F>
double medianMs(F&& f) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> ms;
  for (int i = 0; i < kAccuracyRepeats; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// printf-formats one number.
std::string fmt(const char* f, double v);
std::string stepName(double s);

// Where a table's curve bends: the row farthest from the chord between the cheapest and the
// dearest row, in (log10 ms, error) normalised to the unit square.
std::optional<std::size_t> bend(const std::vector<std::array<double, 2>>& pts);

// The tables of one run, printed as they come (Markdown) or, with json, kept for finish().
class AccuracyReport {
 public:
  explicit AccuracyReport(bool json) : json_(json) {}
  void table(const std::string& knob, const std::string& title, const std::vector<AccuracyRow>& rows,
             const std::vector<std::string>& notes);
  void header(const std::string& key, const nlohmann::json& value);
  void finish();
  const std::vector<AccuracyRow>& rows() const { return all_; }

 private:
  bool json_;
  nlohmann::json j_;
  std::vector<AccuracyRow> all_;
};

// One line of the step knob's plot: (ms, PSNR) per step.
struct StepSeries {
  std::string name;
  std::vector<std::array<double, 2>> msPsnr;
};

// PREFIX_step.png (PSNR against log10 ms), PREFIX_step_legend.txt and PREFIX_accuracy.csv.
void writeAccuracyPlot(const std::string& prefix, const std::vector<StepSeries>& steps,
                       const std::vector<AccuracyRow>& rows, const std::string& scan);

}  // namespace ctvdb::bench
