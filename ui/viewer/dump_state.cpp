// --dump-state FILE.json: the state at exit, for tests and users' own automation: the transfer
// functions (as .tf2d / .tf1d text, and the widget count per 2D domain), the modes, the camera,
// the clip box, the pores, the errors shown, the panels' rectangles, the atlas, the render
// worker, and (issue 15) the layout and each slice view: its index, window, rectangle on screen,
// the image's rectangle and size, and the pores drawn in it.
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "ui/viewer/viewer_app.h"

namespace ctvdb::viewer {
namespace {

nlohmann::json rectJson(const panel::Rect& r) { return nlohmann::json{r.x, r.y, r.w, r.h}; }

nlohmann::json atlasJson(const ViewerState& s, const RendererStatus& r) {
  if (!r.ready) return {{"budget_setting", s.atlasBudget.text()}};
  const gpu::BrickAtlasStats& st = r.atlas;
  return {{"budget_setting", s.atlasBudget.text()},
          {"budget_bytes", r.budgetBytes},
          {"atlas_bytes", st.atlasBytes},
          {"active_bricks", st.activeBricks},
          {"bricks_at_level", st.bricksAtLevel},
          {"finest_level", st.finestLevel()},
          {"coarsest_level", st.coarsestLevel()},
          {"levels_loaded", static_cast<int>(s.pre.scan() ? s.pre.scan()->levels.size() : 0)},
          {"levels_available", r.levelsBuilt - 1}};
}

nlohmann::json slicesJson(const ViewerApp& app) {
  const ViewerState& s = app.state();
  nlohmann::json j = nlohmann::json::object();
  for (panel::ViewCell cell : {panel::ViewCell::Axial, panel::ViewCell::Coronal, panel::ViewCell::Sagittal, panel::ViewCell::Oblique}) {
    const SlicePanel::ViewInfo v = app.slicePanel().info(s, cell);
    const panel::GreyWindow& w = s.slices.window(cell);
    nlohmann::json view = {{"shown", v.shown}, {"window", {w.low, w.high}}, {"rect", rectJson(v.rect)},
                           {"image_rect", rectJson(v.imageRect)}, {"width", v.width}, {"height", v.height},
                           {"pores", v.poreIds}, {"zoom", s.slices.view(cell).zoom()}};
    if (cell != panel::ViewCell::Oblique) {
      sparse::SliceOrientation o;
      sparse::parseSliceOrientation(panel::toString(cell), &o);
      view["index"] = s.slices.sliceIndex(o);
    }
    j[panel::toString(cell)] = view;
  }
  return j;
}

nlohmann::json measurementJson(const MeasurePanel::Result& r) {
  if (!r.valid) return nullptr;
  nlohmann::json j = {{"tool", panel::toString(r.measurement.tool)}, {"view", panel::toString(r.measurement.cell)},
                      {"length", r.length}};
  if (!r.profile.values.empty()) j["profile"] = r.profile.values;
  if (r.measurement.tool == panel::SliceTool::Box)
    j["box"] = {{"pixels", r.box.pixels}, {"mean", r.box.mean}, {"stddev", r.box.stddev}, {"min", r.box.minValue},
                {"max", r.box.maxValue}, {"counts", r.box.counts}};
  return j;
}

}  // namespace

void ViewerApp::writeDumpState(const std::string& path) const {
  const ViewerState& s = *state_;
  nlohmann::json j;
  j["scan"] = s.pre.scan() ? s.pre.scan()->args.path : "";
  j["render_mode"] = render::toString(s.params.mode);
  j["effective_mode"] = render::toString(s.effectiveMode());
  j["tf2d_mode"] = panel::toString(s.tf2dMode);
  j["tool"] = static_cast<int>(s.canvas().tool());
  j["help_lines"] = s.canvas().helpLinesShown();
  j["histogram_colour"] = s.histogramOptions.colour;
  j["canvas_zoom"] = s.canvas().view().zoom();
  for (int m = 0; m < panel::kTf2dModeCount; ++m) {
    const char* name = panel::toString(static_cast<panel::Tf2dMode>(m));
    j["tf2d"][name] = io::formatTransferFunction2D(s.canvases[m].tf());
    j["tf2d_widgets"][name] = s.canvases[m].tf().widgets.size();
  }
  j["tf1d"] = io::formatTransferFunction1D(s.tf1d.tf());
  j["tf1d_preset"] = s.tf1dPreset;
  const render::Camera& c = s.camera.camera();
  j["camera"] = {{"azimuth", c.azimuthDeg}, {"elevation", c.elevationDeg}, {"distance", c.distance}, {"target", c.target}};
  j["clip"] = {{"enabled", s.params.clip.enabled}, {"min", s.params.clip.min}, {"max", s.params.clip.max},
               {"layer", s.params.clip.layer}, {"illuminated", s.params.clip.illuminated}};
  j["step"] = s.params.stepVoxels;
  const RendererStatus r = view3d_->status();
  j["atlas"] = atlasJson(s, r);
  j["render_worker"] = {{"frames_drawn", r.framesDrawn},
                        {"frames_dropped", r.framesDropped},
                        {"context", renderContextName(r.context)}};
  j["pores"] = s.pores.pores().size();
  j["selected_pore"] = s.pores.selectedId();
  if (const auto circle = view3d_->poreCircle()) j["pore_circle"] = *circle;
  j["errors"] = s.messages.errors();
  j["frames"] = frameIndex_;
  j["lh_ready"] = s.pre.lh() != nullptr;
  j["features_ready"] = s.pre.features() != nullptr;
  j["rects"] = {{"view", rectJson(view3d_->rect())}, {"tf2d", rectJson(tf2dPanel_.rect())}, {"tf1d", rectJson(tf1dPanel_.rect())}};
  j["layout"] = panel::toString(s.slices.layout);
  j["crosshair"] = s.slices.crosshair();
  j["overlay_pores"] = s.slices.overlayPores;
  j["slices"] = slicesJson(*this);
  j["slices_out_of_core"] = s.pre.scan() && s.pre.scan()->sliceChunks != nullptr;
  j["measurement"] = measurementJson(measurePanel_.result());
  j["first_image_s"] = stats_.firstImageSeconds();
  io::writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace ctvdb::viewer
