// The pores panel's table as a model: rows from the pore measurement (sparse/pores.h), sorted by
// any column, filtered by equivalent diameter, with a selection that survives sorting and
// filtering. No ImGui.
//
// Sorting is stable and deterministic: rows compare by the column's value, ties broken by pore
// id ascending (in both directions), so the order never depends on the input order.
// The filter keeps rows with minDiameter <= equivalentDiameter <= maxDiameter (world units; a
// bound < 0 is open). The selection is a pore id (0 for none); it is kept while its row is visible
// and cleared when the filter hides it.
#pragma once
#include <string>
#include <vector>

#include "sparse/pores.h"

namespace ctvdb::panel {

enum class PoreColumn {
  Id, Voxels, Volume, EquivalentDiameter, CentroidX, CentroidY, CentroidZ, SurfaceArea, Sphericity,
  MeanDensity, DistanceToSurface,
};
inline constexpr int kPoreColumnCount = 11;

// "id", "voxels", "volume", "diameter", "x", "y", "z", "area", "sphericity", "density", "depth"
const char* toString(PoreColumn column);
bool parsePoreColumn(const std::string& name, PoreColumn* column);
// Header text for the table, e.g. "Eq. diameter".
const char* columnTitle(PoreColumn column);
// The value a row sorts by (centroids: world units, as the table shows them).
double columnValue(const sparse::Pore& pore, PoreColumn column);

class PoreTable {
 public:
  PoreTable() = default;
  explicit PoreTable(std::vector<sparse::Pore> pores) { setPores(std::move(pores)); }

  void setPores(std::vector<sparse::Pore> pores);  // keeps sort and filter, drops a vanished selection
  const std::vector<sparse::Pore>& pores() const { return pores_; }

  void sortBy(PoreColumn column, bool ascending);
  // Clicking a column header: the same column flips the direction, another sorts it ascending.
  void clickHeader(PoreColumn column);
  PoreColumn sortColumn() const { return column_; }
  bool ascending() const { return ascending_; }

  void setDiameterFilter(double minDiameter, double maxDiameter);
  double minDiameter() const { return minDiameter_; }
  double maxDiameter() const { return maxDiameter_; }

  // The visible rows, in display order: indices into pores().
  const std::vector<int>& rows() const { return rows_; }
  const sparse::Pore& row(int visibleRow) const { return pores_.at(static_cast<std::size_t>(rows_.at(static_cast<std::size_t>(visibleRow)))); }

  // Selects the pore in visible row `visibleRow` (std::out_of_range if none); returns it.
  const sparse::Pore& selectRow(int visibleRow);
  // Selects a pore by id; false (selection unchanged) if no visible row has it.
  bool selectId(int id);
  int selectedId() const { return selectedId_; }
  // The selected pore, nullptr for none.
  const sparse::Pore* selected() const;
  // The selected pore's visible row, -1 for none.
  int selectedRow() const;

 private:
  void rebuild();
  std::vector<sparse::Pore> pores_;
  std::vector<int> rows_;
  PoreColumn column_ = PoreColumn::Id;
  bool ascending_ = true;
  double minDiameter_ = -1, maxDiameter_ = -1;
  int selectedId_ = 0;
};

}  // namespace ctvdb::panel
