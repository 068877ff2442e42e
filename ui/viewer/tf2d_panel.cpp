// The 2D transfer-function panel as the thesis's Appendix A lays it out: (a) the mode selector,
// (b) the widget selector with icons, (c) Load, Save, Clear and Convert 1D TF, (d) the drawing
// canvas over the histogram (log scale, cap slider, colour code, help lines, the zoom of §5.2).
// Every rule of placing, moving, resizing, snapping and deleting is panel::Tf2dCanvas's; this file
// turns ImGui's mouse and keys into its calls and draws what it holds.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>

#include "ui/viewer/viewer_app.h"

namespace ctvdb::viewer {
namespace {

ImU32 colourOf(const std::array<double, 4>& rgba, double alphaScale = 1.0) {
  auto c = [](double v) { return static_cast<int>(std::clamp(v, 0.0, 1.0) * 255 + 0.5); };
  return IM_COL32(c(rgba[0]), c(rgba[1]), c(rgba[2]), c(rgba[3] * alphaScale));
}

const char* kindLabel(io::WidgetKind k) {
  switch (k) {
    case io::WidgetKind::Solid: return "Solid";
    case io::WidgetKind::Peak: return "Peak";
    case io::WidgetKind::Gauss: return "Gauss";
    case io::WidgetKind::Free: return "Free";
  }
  return "?";
}

}  // namespace

const std::vector<std::uint64_t>* ViewerApp::currentHistogram() const {
  const LoadedScan* scan = pre_.scan();
  if (!scan) return nullptr;
  switch (tf2dMode_) {
    case panel::Tf2dMode::GradientMagnitude: return &scan->analysis.histograms.densityGradient;
    case panel::Tf2dMode::LhValues: return pre_.lh() ? &pre_.lh()->lh.histogram() : nullptr;
    case panel::Tf2dMode::FeatureSize: return pre_.features() ? &pre_.features()->features.histogram() : nullptr;
  }
  return nullptr;
}

void ViewerApp::refreshHistogramTexture() {
  const auto* counts = currentHistogram();
  const std::string key = counts ? std::to_string(pre_.scanGeneration()) + "/" + panel::toString(tf2dMode_) + "/" +
                                       std::to_string(histogramOptions_.colour) + "/" + std::to_string(histogramOptions_.capFraction)
                                 : std::string();
  if (key == histogramKey_) return;
  histogramKey_ = key;
  if (counts) histogramTexture_.upload(256, 256, panel::histogramImageRgba(*counts, histogramOptions_), true);
}

void ViewerApp::drawWidgetIcon(io::WidgetKind kind, float size, bool selected) {
  // A small picture of each widget (A.4, figure A.4), drawn with ImDrawList.
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const std::string id = std::string("tool_") + kindLabel(kind);
  if (ImGui::InvisibleButton(id.c_str(), ImVec2(size, size))) canvas().setTool(kind);
  const bool hovered = ImGui::IsItemHovered();
  if (hovered) ImGui::SetTooltip("%s widget (Ctrl+%d)", kindLabel(kind), static_cast<int>(kind) + 1);
  ImDrawList* d = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size, p0.y + size);
  d->AddRectFilled(p0, p1, selected ? IM_COL32(70, 90, 140, 255) : hovered ? IM_COL32(60, 60, 70, 255) : IM_COL32(40, 40, 48, 255), 3);
  const float m = size * 0.18f;
  const ImVec2 a(p0.x + m, p0.y + m), b(p1.x - m, p1.y - m);
  const ImU32 white = IM_COL32(255, 255, 255, 255), clear = IM_COL32(255, 255, 255, 0);
  switch (kind) {
    case io::WidgetKind::Solid: d->AddRectFilled(a, b, white); break;
    case io::WidgetKind::Peak: {
      const float mid = 0.5f * (a.x + b.x);
      d->AddRectFilledMultiColor(a, ImVec2(mid, b.y), clear, white, white, clear);
      d->AddRectFilledMultiColor(ImVec2(mid, a.y), b, white, clear, clear, white);
      d->AddLine(ImVec2(a.x, b.y), ImVec2(mid, a.y), white, 1.5f);
      d->AddLine(ImVec2(mid, a.y), ImVec2(b.x, b.y), white, 1.5f);
      break;
    }
    case io::WidgetKind::Gauss: {
      const ImVec2 c(0.5f * (a.x + b.x), 0.5f * (a.y + b.y));
      const float r = 0.5f * (b.x - a.x);
      for (int i = 6; i >= 1; --i)
        d->AddCircleFilled(c, r * i / 6.0f, IM_COL32(255, 255, 255, static_cast<int>(255 * std::exp(-2.0 * (i / 6.0) * (i / 6.0)))), 24);
      break;
    }
    case io::WidgetKind::Free:
      d->AddRectFilledMultiColor(a, b, IM_COL32(255, 60, 60, 255), IM_COL32(60, 255, 60, 255), IM_COL32(60, 60, 255, 255),
                                 IM_COL32(255, 255, 60, 255));
      break;
  }
  if (selected) d->AddRect(p0, p1, IM_COL32(255, 220, 0, 255), 3, 0, 2.0f);
}

void ViewerApp::drawTf2dCanvas(float side) {
  refreshHistogramTexture();
  panel::Tf2dCanvas& cv = canvas();
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), p1(p0.x + side, p0.y + side);
  tf2dRect_ = {p0.x, p0.y, side, side};
  ImGui::InvisibleButton("canvas", ImVec2(side, side),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  const panel::CanvasView& view = cv.view();
  auto toCanvas = [&](ImVec2 m) { return view.toCanvas((m.x - p0.x) / side, (m.y - p0.y) / side); };
  auto toScreen = [&](double x, double y) {
    const auto f = view.toFraction({x, y});
    return ImVec2(p0.x + float(f[0]) * side, p0.y + float(f[1]) * side);
  };
  const panel::Point p = toCanvas(io.MousePos);
  if (ImGui::IsItemHovered()) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) cv.mouseDown(p, panel::MouseButton::Left, io.KeyShift);
    else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) cv.mouseDown(p, panel::MouseButton::Right, io.KeyShift);
    else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) cv.mouseDown(p, panel::MouseButton::Middle, io.KeyShift);
    if (io.MouseWheel != 0) {
      if (io.KeyCtrl) cv.zoomWheel(p, io.MouseWheel);  // §5.2: zoom about the cursor
      else cv.wheel(io.MouseWheel);                    // A.3: the alpha of the last widget used
    }
  }
  if (cv.dragKind() != panel::DragKind::None) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) || ImGui::IsMouseDown(ImGuiMouseButton_Middle)) cv.mouseMove(p, io.KeyShift);
    else cv.mouseUp(p);
  }
  if (auto request = cv.takeColourRequest()) {
    colourEdit_ = {float(request->rgba[0]), float(request->rgba[1]), float(request->rgba[2]), float(request->rgba[3])};
    ImGui::OpenPopup("tf2d colour");
  }
  if (ImGui::BeginPopup("tf2d colour")) {
    ImGui::TextUnformatted("Colour and alpha of the widget");
    bool changed = ImGui::ColorPicker4("##c2d", colourEdit_.data(), ImGuiColorEditFlags_AlphaBar | ImGuiColorEditFlags_AlphaPreviewHalf);
    int alpha = static_cast<int>(std::lround(colourEdit_[3] * 255));
    ImGui::SetNextItemWidth(120);
    if (ImGui::SliderInt("Alpha Channel", &alpha, 0, 255)) {
      colourEdit_[3] = alpha / 255.0f;
      changed = true;
    }
    if (changed) cv.setColour({colourEdit_[0], colourEdit_[1], colourEdit_[2], colourEdit_[3]});
    if (ImGui::Button("Close")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  ImDrawList* d = ImGui::GetWindowDrawList();
  d->PushClipRect(p0, p1, true);
  d->AddRectFilled(p0, p1, histogramOptions_.colour ? IM_COL32(255, 255, 255, 255) : IM_COL32(0, 0, 0, 255));
  if (histogramTexture_.valid() && !histogramKey_.empty()) {
    const auto uv = view.textureRect();
    d->AddImage(histogramTexture_.imguiId(), p0, p1, ImVec2(float(uv[0]), float(uv[1])), ImVec2(float(uv[2]), float(uv[3])));
  } else {
    const char* text = !pre_.scan() ? "no scan"
                       : tf2dMode_ == panel::Tf2dMode::LhValues ? "computing the LH histogram ..."
                                                               : "computing the feature-size histogram ...";
    d->AddText(ImVec2(p0.x + 8, p0.y + 8), IM_COL32(200, 200, 200, 255), text);
  }
  // The widgets, bottom first, as the model holds them: a tinted box, the peak's ramps, the
  // Gauss's ellipse, the free widget's corner colours.
  const auto& widgets = cv.tf().widgets;
  for (std::size_t i = 0; i < widgets.size(); ++i) {
    const io::Widget& wd = widgets[i];
    const ImVec2 a = toScreen(wd.x, wd.y), b = toScreen(wd.x + wd.w, wd.y + wd.h);
    const ImU32 line = colourOf({wd.rgba[0][0], wd.rgba[0][1], wd.rgba[0][2], 1.0});
    switch (wd.kind) {
      case io::WidgetKind::Solid: d->AddRectFilled(a, b, colourOf(wd.rgba[0], 0.45)); break;
      case io::WidgetKind::Peak: {
        const float mid = 0.5f * (a.x + b.x);
        const ImU32 full = colourOf(wd.rgba[0], 0.45), none = colourOf({wd.rgba[0][0], wd.rgba[0][1], wd.rgba[0][2], 0.0});
        d->AddRectFilledMultiColor(a, ImVec2(mid, b.y), none, full, full, none);
        d->AddRectFilledMultiColor(ImVec2(mid, a.y), b, full, none, none, full);
        d->AddLine(ImVec2(mid, a.y), ImVec2(mid, b.y), line, 1.0f);
        break;
      }
      case io::WidgetKind::Gauss: {
        const ImVec2 c(0.5f * (a.x + b.x), 0.5f * (a.y + b.y));
        const float rx = 0.5f * (b.x - a.x), ry = 0.5f * (b.y - a.y);
        for (int k = 0; k < 32; ++k) {
          const float t0 = float(k) / 32 * 6.2831853f, t1 = float(k + 1) / 32 * 6.2831853f;
          d->AddLine(ImVec2(c.x + rx * std::cos(t0), c.y + ry * std::sin(t0)), ImVec2(c.x + rx * std::cos(t1), c.y + ry * std::sin(t1)),
                     line, 1.5f);
        }
        d->AddCircleFilled(c, 3.0f, line);
        break;
      }
      case io::WidgetKind::Free:
        d->AddRectFilledMultiColor(a, b, colourOf(wd.rgba[0], 0.45), colourOf(wd.rgba[1], 0.45), colourOf(wd.rgba[2], 0.45),
                                   colourOf(wd.rgba[3], 0.45));
        break;
    }
    const bool sel = static_cast<int>(i) == cv.selected();
    d->AddRect(a, b, sel ? IM_COL32(255, 220, 0, 255) : line, 0, 0, sel ? 2.0f : 1.0f);
    if (sel || wd.kind == io::WidgetKind::Free) {
      const ImVec2 corners[4] = {a, ImVec2(b.x, a.y), b, ImVec2(a.x, b.y)};
      for (int k = 0; k < 4; ++k) {
        d->AddRectFilled(ImVec2(corners[k].x - 3, corners[k].y - 3), ImVec2(corners[k].x + 3, corners[k].y + 3),
                         colourOf({wd.rgba[k][0], wd.rgba[k][1], wd.rgba[k][2], 1.0}));
        d->AddRect(ImVec2(corners[k].x - 3, corners[k].y - 3), ImVec2(corners[k].x + 3, corners[k].y + 3), IM_COL32(0, 0, 0, 255));
      }
    }
  }
  if (cv.helpLinesShown()) {
    for (const panel::HelpLine& hl : cv.helpLines()) {
      const ImU32 c = IM_COL32(255, 255, 0, 110);
      if (hl.vertical) {
        const ImVec2 s = toScreen(hl.at, 0);
        d->AddLine(ImVec2(s.x, p0.y), ImVec2(s.x, p1.y), c);
      } else {
        const ImVec2 s = toScreen(0, hl.at);
        d->AddLine(ImVec2(p0.x, s.y), ImVec2(p1.x, s.y), c);
      }
    }
  }
  d->PopClipRect();
  d->AddRect(p0, p1, IM_COL32(120, 120, 140, 255));
  if (ImGui::IsItemHovered()) {
    const panel::Hit hit = cv.hitTest(p);
    static const char* parts[] = {"", "vertex", "edge", "body"};
    if (hit.widget >= 0 && hit.index >= 0)
      ImGui::SetTooltip("widget %d (%s), %s %d", hit.widget, kindLabel(widgets[hit.widget].kind), parts[int(hit.part)], hit.index);
    else if (hit.widget >= 0)
      ImGui::SetTooltip("widget %d (%s)", hit.widget, kindLabel(widgets[hit.widget].kind));
  }
}

void ViewerApp::drawTf2dPanel() {
  if (!ImGui::Begin("2D transfer function", nullptr, ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  // (a) The mode selector: the histogram and the render mode together.
  ImGui::TextUnformatted("Mode");
  ImGui::SameLine();
  for (int m = 0; m < panel::kTf2dModeCount; ++m) {
    const auto mode = static_cast<panel::Tf2dMode>(m);
    const bool active = tf2dMode_ == mode;
    if (ImGui::RadioButton(panel::label(mode), active)) setTf2dMode(mode);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Alt+%d", m + 1);
    ImGui::SameLine();
  }
  ImGui::NewLine();

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float toolColumn = 64.0f;
  const float bottom = 2.0f * ImGui::GetFrameHeightWithSpacing() + 4;
  const float side = std::max(96.0f, std::floor(std::min(avail.x - toolColumn - 8, avail.y - bottom)));
  // (d) The canvas, then (b) the widget selector on its right, as in the thesis's panel.
  drawTf2dCanvas(side);
  ImGui::SameLine();
  ImGui::BeginGroup();
  for (io::WidgetKind k : {io::WidgetKind::Solid, io::WidgetKind::Peak, io::WidgetKind::Gauss, io::WidgetKind::Free}) {
    drawWidgetIcon(k, 32.0f, canvas().tool() == k);
    ImGui::SameLine();
    ImGui::TextUnformatted(kindLabel(k));
  }
  bool help = canvas().helpLinesShown();
  if (ImGui::Checkbox("Helplines", &help)) canvas().setHelpLinesShown(help);
  ImGui::Checkbox("Colorize", &histogramOptions_.colour);
  if (ImGui::Checkbox("Shaded", &shaded2d_)) setTf2dMode(tf2dMode_);
  panel::Tf2dMode rendered;
  if (!panel::tf2dModeOf(params_.mode, &rendered) || rendered != tf2dMode_) {
    if (ImGui::SmallButton("Render it")) setTf2dMode(tf2dMode_);
  }
  ImGui::Text("Zoom %.1fx", canvas().view().zoom());
  if (ImGui::SmallButton("+")) {
    const auto& v = canvas().view();
    canvas().view().zoomAbout({v.x0 + v.size / 2, v.y0 + v.size / 2}, panel::Tf2dCanvas::kZoomStep);
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("-")) {
    const auto& v = canvas().view();
    canvas().view().zoomAbout({v.x0 + v.size / 2, v.y0 + v.size / 2}, 1.0 / panel::Tf2dCanvas::kZoomStep);
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("1:1")) canvas().view().reset();
  ImGui::Text("%zu widgets", canvas().tf().widgets.size());
  ImGui::EndGroup();

  // The cap slider and (c) Load, Save, Clear, Convert 1D TF.
  float cap = static_cast<float>(histogramOptions_.capFraction);
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderFloat("Cap", &cap, 0.0f, 1.0f, cap <= 0 ? "99th pct" : "%.3f", ImGuiSliderFlags_Logarithmic))
    histogramOptions_.capFraction = cap;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x));
  ImGui::InputText("##tf2dpath", &tf2dPath_);
  if (ImGui::Button("Load")) loadTf2d(tf2dPath_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) saveTf2d(tf2dPath_);
  ImGui::SameLine();
  if (ImGui::Button("Clear")) canvas().clear();
  ImGui::SameLine();
  if (ImGui::Button("Convert 1D TF")) convertTf1d();
  ImGui::SameLine();
  ImGui::TextDisabled("F1: hotkeys");
  ImGui::End();
}

void ViewerApp::loadTf2d(const std::string& path) {
  const LoadedScan* scan = pre_.scan();
  const double vmin = scan ? scan->volume.info().minValue : 0.0, vmax = scan ? scan->volume.info().maxValue : 1.0;
  try {
    canvas().load(path, vmin, vmax);  // unchanged on a broken file
    info("loaded " + path + " into the " + panel::label(tf2dMode_) + " panel");
  } catch (const std::exception& e) {
    error(e.what());
  }
}

void ViewerApp::saveTf2d(const std::string& path) {
  try {
    canvas().save(path);
    info("saved " + path);
  } catch (const std::exception& e) {
    error(e.what());
  }
}

void ViewerApp::convertTf1d() {
  const LoadedScan* scan = pre_.scan();
  // The 1D editor holds a normalized function, so the value range is only needed for the
  // conversion's bookkeeping.
  const double vmin = scan ? scan->volume.info().minValue : 0.0, vmax = scan ? scan->volume.info().maxValue : 1.0;
  canvas().convertTf1d(tf1d_.tf(), vmin, vmax);
  info("converted the 1D TF into the " + std::string(panel::label(tf2dMode_)) + " panel");
}

}  // namespace ctvdb::viewer
