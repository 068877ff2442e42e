#include "ui/viewer/render_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace ctvdb::viewer {

void RenderPanel::drawJobs(ViewerState& s) {
  auto jobs = s.pre.jobs();
  if (jobs.empty()) ImGui::TextDisabled("No preprocessing running.");
  for (BackgroundJob* job : jobs) {
    ImGui::PushID(job);
    char overlay[160];
    const std::string stage = job->stage();
    std::snprintf(overlay, sizeof overlay, "%s%s%s %d%% (%.1f s)", job->name().c_str(), stage.empty() ? "" : ": ",
                  stage.c_str(), job->percent(), job->seconds());
    ImGui::ProgressBar(job->percent() / 100.0f, ImVec2(-70, 0), overlay);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job->cancel();
    ImGui::PopID();
  }
  if (!s.pre.scan()) return;
  if (!s.pre.lh() && !s.pre.running(Preprocessing::Kind::Lh)) {
    if (ImGui::SmallButton("Compute LH values")) s.pre.startLh();
    ImGui::SameLine();
  }
  if (!s.pre.features() && !s.pre.running(Preprocessing::Kind::FeatureSize))
    if (ImGui::SmallButton("Find pores (feature size)")) s.pre.startFeatureSize();
}

void RenderPanel::drawAtlasBudget(ViewerState& s, const RendererStatus& r) {
  if (atlasBudgetEdit_.empty()) atlasBudgetEdit_ = s.atlasBudget.text();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s", atlasBudgetEdit_.c_str());
  ImGui::SetNextItemWidth(100);
  if (ImGui::InputText("Atlas budget (MiB or auto)", buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue)) {
    if (const auto b = panel::parseAtlasBudget(buf)) s.setAtlasBudget(*b), atlasBudgetEdit_ = b->text();
    else s.messages.error(std::string("atlas budget: \"") + buf + "\" is not a number of MiB > 0 or auto");
  } else {
    atlasBudgetEdit_ = buf;
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("Auto")) s.setAtlasBudget(panel::AtlasBudgetSetting{}), atlasBudgetEdit_ = "auto";
  if (!r.ready) return;
  const gpu::BrickAtlasStats& a = r.atlas;
  ImGui::Text("In use: %.1f MB of %.1f MB (%s); %lld of %lld bricks resident", a.atlasBytes / 1e6, r.budgetBytes / 1e6,
              s.atlasBudget.source(r.gpuMemory).c_str(), static_cast<long long>(a.residentBricks),
              static_cast<long long>(r.bricks[0]) * r.bricks[1] * r.bricks[2]);
  const auto lines = panel::bricksAtLevelLines(a.bricksAtLevel);
  if (lines.empty()) ImGui::TextDisabled("No active bricks.");
  for (const std::string& line : lines) ImGui::BulletText("%s", line.c_str());
  const LoadedScan* scan = s.pre.scan();
  ImGui::TextDisabled("Coarser levels: %d from the cache, %d held", scan ? static_cast<int>(scan->levels.size()) : 0,
                      r.levelsBuilt - 1);
}

void RenderPanel::drawQuality(ViewerState& s) {
  float step = static_cast<float>(s.params.stepVoxels), coarse = static_cast<float>(s.coarseStep);
  float et = static_cast<float>(s.params.earlyTermination);
  ImGui::SetNextItemWidth(160);
  if (ImGui::SliderFloat("Step (voxels)", &step, 0.125f, 4.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) s.params.stepVoxels = step;
  ImGui::SameLine();
  ImGui::Checkbox("Progressive", &s.progressive);
  ImGui::SetNextItemWidth(160);
  if (ImGui::SliderFloat("Moving step", &coarse, 0.5f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) s.coarseStep = coarse;
  ImGui::SameLine();
  ImGui::TextDisabled("(while the camera moves)");
  ImGui::SetNextItemWidth(160);
  if (ImGui::SliderFloat("Early termination", &et, 0.5f, 1.0f, "%.3f")) s.params.earlyTermination = et;
  ImGui::SameLine();
  ImGui::Checkbox("Jitter", &s.params.jitter);
  ImGui::SetNextItemWidth(160);
  ImGui::SliderFloat("Resolution", &s.renderScale, 0.25f, 1.0f, "%.2f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(100);
  ImGui::SliderFloat("moving", &s.movingScale, 0.125f, 1.0f, "%.2f");
  ImGui::SameLine();
  ImGui::Checkbox("Empty-space skipping", &s.params.skipping);
  bool precomputed = s.params.gradient == render::GradientOperator::Precomputed;
  if (ImGui::Checkbox("Precomputed gradients", &precomputed))
    s.params.gradient = precomputed ? render::GradientOperator::Precomputed : render::GradientOperator::Central;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Shaded modes read one stored gradient a sample instead of six samples: faster on a CPU "
                      "renderer, 8 bytes a voxel more GPU memory (fewer bricks at full resolution within the budget)");
}

void RenderPanel::drawClipBox(ViewerState& s) {
  render::ClipBox& clip = s.params.clip;
  ImGui::Checkbox("Clip (Alt+K)", &clip.enabled);
  ImGui::SameLine();
  ImGui::Checkbox("Illuminated", &clip.illuminated);
  ImGui::SameLine();
  float layer = static_cast<float>(clip.layer);
  ImGui::SetNextItemWidth(120);
  if (ImGui::SliderFloat("Layer", &layer, 0.0f, 20.0f, "%.2f")) clip.layer = layer;
  if (!s.pre.scan()) return;
  const auto& d = s.pre.scan()->volume.scan().dims;
  static const char* axes[3] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) {
    int lo = static_cast<int>(clip.min[i]), hi = static_cast<int>(clip.max[i]);
    ImGui::SetNextItemWidth(260);
    if (ImGui::DragIntRange2(axes[i], &lo, &hi, 0.5f, 0, static_cast<int>(d[i] - 1), "min %d", "max %d")) {
      clip.min[i] = std::clamp(lo, 0, int(d[i] - 1));
      clip.max[i] = std::clamp(hi, 0, int(d[i] - 1));
      clip.enabled = true;
    }
  }
  if (ImGui::SmallButton("Whole scan")) {
    clip.min = {0, 0, 0};
    clip.max = {double(d[0] - 1), double(d[1] - 1), double(d[2] - 1)};
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("Cut off the front half")) {
    clip.enabled = true;
    clip.min = {0, 0, 0};
    clip.max = {double(d[0] - 1), double(d[1] - 1), double(d[2] - 1)};
    clip.max[1] = std::floor((d[1] - 1) / 2.0);
  }
}

void RenderPanel::drawCamera(ViewerState& s) {
  render::Camera c = s.camera.camera();
  float az = float(c.azimuthDeg), el = float(c.elevationDeg), dist = float(c.distance);
  bool changed = ImGui::SliderFloat("Azimuth", &az, -180, 180, "%.1f");
  changed |= ImGui::SliderFloat("Elevation", &el, -89, 89, "%.1f");
  changed |= ImGui::SliderFloat("Distance", &dist, 0.05f, 5.0f, "%.2f");
  if (changed) {
    c.azimuthDeg = az;
    c.elevationDeg = el;
    c.distance = dist;
    s.camera.setCamera(c);
  }
  if (ImGui::SmallButton("Reset camera (Home)")) s.camera.reset();
  const auto& t = s.camera.target();
  ImGui::Text("Looking at centre + (%.1f, %.1f, %.1f) voxels", t[0], t[1], t[2]);
  ImGui::TextDisabled("Left drag: orbit; right / middle / Shift+left drag: pan; wheel: zoom.");
}

void RenderPanel::draw(ViewerState& s, const RendererStatus& renderer, double lastRenderMs, int frameWidth, int frameHeight) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::Text("%.1f fps (%.1f ms a frame), last raycast %.1f ms at %dx%d (on the render thread)", io.Framerate,
              1000.0f / std::max(io.Framerate, 0.001f), lastRenderMs, frameWidth, frameHeight);
  drawJobs(s);
  ImGui::Separator();
  static const render::RenderMode modes[] = {render::RenderMode::Iso,        render::RenderMode::Dvr,   render::RenderMode::DvrShaded,
                                             render::RenderMode::GmModulated, render::RenderMode::Gm2d, render::RenderMode::Gm2dShaded,
                                             render::RenderMode::Lh,         render::RenderMode::LhShaded, render::RenderMode::Fs,
                                             render::RenderMode::FsShaded};
  ImGui::SetNextItemWidth(180);
  if (ImGui::BeginCombo("Render mode", render::toString(s.params.mode))) {
    for (render::RenderMode m : modes)
      if (ImGui::Selectable(render::toString(m), m == s.params.mode)) s.setRenderMode(m);
    ImGui::EndCombo();
  }
  if (s.params.mode == render::RenderMode::Iso && s.pre.scan()) {
    const auto& info = s.pre.scan()->volume.info();
    float iso = static_cast<float>(s.params.isoValue);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(160);
    if (ImGui::SliderFloat("Iso value", &iso, float(info.minValue), float(info.maxValue), "%.0f")) s.params.isoValue = iso;
  }
  if (ImGui::CollapsingHeader("Quality", ImGuiTreeNodeFlags_DefaultOpen)) drawQuality(s);
  if (ImGui::CollapsingHeader("Clip box", ImGuiTreeNodeFlags_DefaultOpen)) drawClipBox(s);
  if (ImGui::CollapsingHeader("GPU memory")) drawAtlasBudget(s, renderer);
  if (ImGui::CollapsingHeader("Camera")) drawCamera(s);
}

}  // namespace ctvdb::viewer
