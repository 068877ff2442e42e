// The 1D transfer-function panel: control points over the log density histogram (the editing is
// panel::Tf1dEditor's), a colour picker for the clicked point, presets, load and save.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>

#include "ui/viewer/viewer_app.h"

namespace ctvdb::viewer {
namespace {

ImU32 colourOf(const std::array<double, 4>& rgba, double alpha = 1.0) {
  auto c = [](double v) { return static_cast<int>(std::clamp(v, 0.0, 1.0) * 255 + 0.5); };
  return IM_COL32(c(rgba[0]), c(rgba[1]), c(rgba[2]), c(alpha));
}

}  // namespace

void ViewerApp::drawTf1dPanel() {
  const LoadedScan* scan = pre_.scan();
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("Preset", tf1dPreset_.c_str())) {
    for (const auto& name : io::transferFunctionPresetNames())
      if (ImGui::Selectable(name.c_str(), name == tf1dPreset_)) {
        tf1dPreset_ = name;
        tf1d_.applyPreset(name);
      }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 110));
  ImGui::InputText("##tf1dpath", &tf1dPath_);
  ImGui::SameLine();
  if (ImGui::Button("Load##1d")) {
    try {
      tf1d_.load(tf1dPath_);
      info("loaded " + tf1dPath_);
    } catch (const std::exception& e) {
      error(e.what());
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Save##1d")) {
    try {
      tf1d_.save(tf1dPath_);
      info("saved " + tf1dPath_);
    } catch (const std::exception& e) {
      error(e.what());
    }
  }

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float w = std::max(64.0f, avail.x), h = std::max(48.0f, avail.y - ImGui::GetTextLineHeightWithSpacing());
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), p1(p0.x + w, p0.y + h);
  tf1dRect_ = {p0.x, p0.y, w, h};
  ImGui::InvisibleButton("tf1d", ImVec2(w, h), ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const ImGuiIO& io = ImGui::GetIO();
  auto toPoint = [&](ImVec2 m) {
    return panel::Point{std::clamp((m.x - p0.x) / w, 0.0f, 1.0f), std::clamp(1.0f - (m.y - p0.y) / h, 0.0f, 1.0f)};
  };
  const panel::Point p = toPoint(io.MousePos);
  if (ImGui::IsItemHovered()) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) tf1d_.mouseDown(p, panel::MouseButton::Left);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) tf1d_.mouseDown(p, panel::MouseButton::Right);
  }
  if (tf1d_.dragging()) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) tf1d_.mouseMove(p);
    else tf1d_.mouseUp(p);
  }
  if (auto request = tf1d_.takeColourRequest()) {
    tf1dColourPoint_ = *request;
    const auto& c = tf1d_.tf().points.at(static_cast<std::size_t>(*request)).rgba;
    colourEdit_ = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
    ImGui::OpenPopup("tf1d colour");
  }
  if (ImGui::BeginPopup("tf1d colour")) {
    if (tf1dColourPoint_ >= 0 && tf1dColourPoint_ < static_cast<int>(tf1d_.tf().points.size()) &&
        ImGui::ColorPicker4("##c1d", colourEdit_.data(), ImGuiColorEditFlags_AlphaBar))
      tf1d_.setColour(tf1dColourPoint_, {colourEdit_[0], colourEdit_[1], colourEdit_[2], colourEdit_[3]});
    ImGui::EndPopup();
  }

  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(p0, p1, IM_COL32(20, 20, 24, 255));
  if (scan) {
    // The log histogram, drawn as bars (panel::histogramBars gives the levels).
    const auto bars = panel::histogramBars(scan->analysis.histograms.density, histogramOptions_);
    const float bw = w / static_cast<float>(bars.size());
    for (std::size_t i = 0; i < bars.size(); ++i) {
      const float top = p1.y - static_cast<float>(bars[i]) * h;
      draw->AddRectFilled(ImVec2(p0.x + i * bw, top), ImVec2(p0.x + (i + 1) * bw, p1.y), IM_COL32(90, 90, 110, 255));
    }
  }
  // The function: its opacity curve, coloured by the function's colour, and its points.
  const auto& tf = tf1d_.tf();
  const int n = 128;
  for (int i = 0; i < n; ++i) {
    const double t0 = double(i) / n, t1 = double(i + 1) / n;
    const auto c0 = tf.evaluate(t0, 0, 1), c1 = tf.evaluate(t1, 0, 1);
    draw->AddLine(ImVec2(p0.x + float(t0) * w, p1.y - float(c0[3]) * h), ImVec2(p0.x + float(t1) * w, p1.y - float(c1[3]) * h),
                  colourOf(c0), 2.0f);
  }
  for (std::size_t i = 0; i < tf.points.size(); ++i) {
    const auto& pt = tf.points[i];
    const ImVec2 c(p0.x + float(pt.x) * w, p1.y - float(pt.rgba[3]) * h);
    draw->AddCircleFilled(c, 5.0f, colourOf(pt.rgba));
    draw->AddCircle(c, 5.0f, static_cast<int>(i) == tf1d_.selected() ? IM_COL32(255, 220, 0, 255) : IM_COL32(0, 0, 0, 255), 12, 1.5f);
  }
  draw->AddRect(p0, p1, IM_COL32(120, 120, 140, 255));
  ImGui::TextDisabled("Left: add / drag a point, click: colour; right: remove. x: density, y: opacity.");
}

}  // namespace ctvdb::viewer
