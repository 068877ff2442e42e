// The pores panel: the pores of the feature-size pass in an ImGui table, sortable by any column and
// filtered by size (panel::PoreTable does both); a click turns the camera to the pore, cuts the
// part open to it and circles it; export to .vdb and .csv (sparse/pore_export.h).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>

#include "sparse/pore_export.h"
#include "ui/viewer/viewer_app.h"

namespace ctvdb::viewer {

void ViewerApp::drawPoresPanel() {
  const FeatureResult* features = pre_.features();
  if (!features) {
    if (!pre_.scan()) {
      ImGui::TextDisabled("No scan.");
    } else if (pre_.running(Preprocessing::Kind::FeatureSize)) {
      ImGui::TextUnformatted("Finding pores ... (see the progress bar in Render)");
    } else if (ImGui::Button("Find pores")) {
      pre_.startFeatureSize();
    }
    return;
  }
  if (poreGeneration_ != pre_.scanGeneration()) {
    pores_.setPores(features->pores);
    poreGeneration_ = pre_.scanGeneration();
  }
  const std::string& units = pre_.scan()->volume.scan().units;
  ImGui::Text("%zu pores (%zu shown)", pores_.pores().size(), pores_.rows().size());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(200);
  if (ImGui::DragFloatRange2("Diameter", &poreMinDiameter_, &poreMaxDiameter_, 0.05f, 0.0f, 1000.0f, "min %.2f",
                             poreMaxDiameter_ <= 0 ? "max any" : "max %.2f"))
    pores_.setDiameterFilter(poreMinDiameter_ <= 0 ? -1.0 : poreMinDiameter_, poreMaxDiameter_ <= 0 ? -1.0 : poreMaxDiameter_);
  ImGui::SetNextItemWidth(120);
  ImGui::InputText("##vdb", &poreVdbPath_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  ImGui::InputText("##csv", &poreCsvPath_);
  ImGui::SameLine();
  if (ImGui::Button("Export .vdb + .csv")) exportPores(poreVdbPath_, poreCsvPath_);

  static const panel::PoreColumn columns[] = {
      panel::PoreColumn::Id,        panel::PoreColumn::Voxels,      panel::PoreColumn::Volume,
      panel::PoreColumn::EquivalentDiameter, panel::PoreColumn::CentroidX, panel::PoreColumn::CentroidY,
      panel::PoreColumn::CentroidZ, panel::PoreColumn::SurfaceArea, panel::PoreColumn::Sphericity,
      panel::PoreColumn::MeanDensity, panel::PoreColumn::DistanceToSurface};
  const ImGuiTableFlags flags = ImGuiTableFlags_Sortable | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_ScrollX | ImGuiTableFlags_BordersOuter | ImGuiTableFlags_Resizable;
  if (!ImGui::BeginTable("pores", panel::kPoreColumnCount, flags)) return;
  ImGui::TableSetupScrollFreeze(1, 1);
  for (int c = 0; c < panel::kPoreColumnCount; ++c)
    ImGui::TableSetupColumn(panel::columnTitle(columns[c]), c == 0 ? ImGuiTableColumnFlags_DefaultSort : 0, 0.0f,
                            static_cast<ImGuiID>(c));
  ImGui::TableHeadersRow();
  if (ImGuiTableSortSpecs* sort = ImGui::TableGetSortSpecs()) {
    if (sort->SpecsDirty && sort->SpecsCount > 0) {
      const auto& s = sort->Specs[0];
      pores_.sortBy(columns[s.ColumnUserID], s.SortDirection == ImGuiSortDirection_Ascending);
      sort->SpecsDirty = false;
    }
  }
  ImGuiListClipper clipper;
  clipper.Begin(static_cast<int>(pores_.rows().size()));
  while (clipper.Step()) {
    for (int r = clipper.DisplayStart; r < clipper.DisplayEnd; ++r) {
      const sparse::Pore& pore = pores_.row(r);
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      char label[32];
      std::snprintf(label, sizeof label, "%d", pore.id);
      if (ImGui::Selectable(label, pore.id == pores_.selectedId(), ImGuiSelectableFlags_SpanAllColumns)) goToPore(pores_.selectRow(r));
      for (int c = 1; c < panel::kPoreColumnCount; ++c) {
        ImGui::TableSetColumnIndex(c);
        const double v = panel::columnValue(pore, columns[c]);
        if (columns[c] == panel::PoreColumn::Voxels) ImGui::Text("%.0f", v);
        else ImGui::Text("%.4g", v);
      }
    }
  }
  ImGui::EndTable();
  (void)units;
}

void ViewerApp::exportPores(const std::string& vdb, const std::string& csv) {
  const FeatureResult* features = pre_.features();
  const LoadedScan* scan = pre_.scan();
  if (!features || !scan) return;
  try {
    if (!vdb.empty()) sparse::writePoresVdb(scan->volume, features->features, features->pores, scan->poreSettings, vdb);
    if (!csv.empty()) sparse::writePoresCsv(scan->volume, features->pores, csv);
    info("exported " + std::to_string(features->pores.size()) + " pores to " + vdb + " and " + csv);
  } catch (const std::exception& e) {
    error(e.what());
  }
}

}  // namespace ctvdb::viewer
