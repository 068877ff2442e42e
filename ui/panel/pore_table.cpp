#include "ui/panel/pore_table.h"

#include <algorithm>
#include <stdexcept>

namespace ctvdb::panel {
namespace {

struct ColumnInfo {
  PoreColumn column;
  const char* name;
  const char* title;
};

const ColumnInfo kColumns[kPoreColumnCount] = {
    {PoreColumn::Id, "id", "Id"},
    {PoreColumn::Voxels, "voxels", "Voxels"},
    {PoreColumn::Volume, "volume", "Volume"},
    {PoreColumn::EquivalentDiameter, "diameter", "Eq. diameter"},
    {PoreColumn::CentroidX, "x", "X"},
    {PoreColumn::CentroidY, "y", "Y"},
    {PoreColumn::CentroidZ, "z", "Z"},
    {PoreColumn::SurfaceArea, "area", "Surface area"},
    {PoreColumn::Sphericity, "sphericity", "Sphericity"},
    {PoreColumn::MeanDensity, "density", "Mean density"},
    {PoreColumn::DistanceToSurface, "depth", "Depth"},
};

}  // namespace

const char* toString(PoreColumn column) { return kColumns[static_cast<int>(column)].name; }
const char* columnTitle(PoreColumn column) { return kColumns[static_cast<int>(column)].title; }

bool parsePoreColumn(const std::string& name, PoreColumn* column) {
  for (const auto& c : kColumns)
    if (name == c.name) {
      *column = c.column;
      return true;
    }
  return false;
}

double columnValue(const sparse::Pore& p, PoreColumn column) {
  switch (column) {
    case PoreColumn::Id: return p.id;
    case PoreColumn::Voxels: return static_cast<double>(p.voxels);
    case PoreColumn::Volume: return p.volume;
    case PoreColumn::EquivalentDiameter: return p.equivalentDiameter;
    case PoreColumn::CentroidX: return p.centroidWorld[0];
    case PoreColumn::CentroidY: return p.centroidWorld[1];
    case PoreColumn::CentroidZ: return p.centroidWorld[2];
    case PoreColumn::SurfaceArea: return p.surfaceArea;
    case PoreColumn::Sphericity: return p.sphericity;
    case PoreColumn::MeanDensity: return p.meanDensity;
    case PoreColumn::DistanceToSurface: return p.distanceToSurface;
  }
  return 0.0;
}

void PoreTable::setPores(std::vector<sparse::Pore> pores) {
  pores_ = std::move(pores);
  rebuild();
}

void PoreTable::sortBy(PoreColumn column, bool ascending) {
  column_ = column;
  ascending_ = ascending;
  rebuild();
}

void PoreTable::clickHeader(PoreColumn column) { sortBy(column, column == column_ ? !ascending_ : true); }

void PoreTable::setDiameterFilter(double minDiameter, double maxDiameter) {
  minDiameter_ = minDiameter;
  maxDiameter_ = maxDiameter;
  rebuild();
}

void PoreTable::rebuild() {
  rows_.clear();
  for (int i = 0; i < static_cast<int>(pores_.size()); ++i) {
    const double d = pores_[static_cast<std::size_t>(i)].equivalentDiameter;
    if (minDiameter_ >= 0 && d < minDiameter_) continue;
    if (maxDiameter_ >= 0 && d > maxDiameter_) continue;
    rows_.push_back(i);
  }
  const PoreColumn column = column_;
  const bool ascending = ascending_;
  std::stable_sort(rows_.begin(), rows_.end(), [&](int a, int b) {
    const sparse::Pore& pa = pores_[static_cast<std::size_t>(a)];
    const sparse::Pore& pb = pores_[static_cast<std::size_t>(b)];
    const double va = columnValue(pa, column), vb = columnValue(pb, column);
    if (va != vb) return ascending ? va < vb : va > vb;
    return pa.id < pb.id;
  });
  if (selectedId_ != 0 && selectedRow() < 0) selectedId_ = 0;
}

const sparse::Pore& PoreTable::selectRow(int visibleRow) {
  if (visibleRow < 0 || visibleRow >= static_cast<int>(rows_.size()))
    throw std::out_of_range("PoreTable::selectRow: no row " + std::to_string(visibleRow));
  const sparse::Pore& p = row(visibleRow);
  selectedId_ = p.id;
  return p;
}

bool PoreTable::selectId(int id) {
  for (int r : rows_)
    if (pores_[static_cast<std::size_t>(r)].id == id) {
      selectedId_ = id;
      return true;
    }
  return false;
}

const sparse::Pore* PoreTable::selected() const {
  const int r = selectedRow();
  return r < 0 ? nullptr : &row(r);
}

int PoreTable::selectedRow() const {
  if (selectedId_ == 0) return -1;
  for (int i = 0; i < static_cast<int>(rows_.size()); ++i)
    if (pores_[static_cast<std::size_t>(rows_[static_cast<std::size_t>(i)])].id == selectedId_) return i;
  return -1;
}

}  // namespace ctvdb::panel
