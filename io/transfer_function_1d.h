// The 1D transfer function: density -> RGBA control points, and its lookup table. Pure C++ (no
// GL, no ImGui): the raycasters, the CPU reference, the 2D model's "Convert 1D TF" and the viewer
// share it.
//
// The .tf1d text format (one control point a line; '#' starts a comment):
//   ctvdb-tf1d 1
//   space normalized        # x in [0,1] of the scan's value range; or: space values (x as read)
//   point X R G B A         # R G B A in [0,1]; A is the opacity of one voxel-length sample
//   ...
// Points are sorted by X; between points colour and opacity are linear; outside the first and
// last point they are constant.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace ctvdb::io {

struct ControlPoint {
  double x = 0;                     // normalized [0,1] or a value as read, per `space`
  std::array<double, 4> rgba{0, 0, 0, 0};
};

struct TransferFunction1D {
  enum class Space { Normalized, Values } space = Space::Normalized;
  std::vector<ControlPoint> points;  // sorted by x

  // RGBA at a normalized density t in [0,1], given the scan's value range (for Space::Values).
  std::array<double, 4> evaluate(double t, double vmin, double vmax) const;
  // `size` entries (default 256), entry i at t = i / (size - 1).
  std::vector<std::array<float, 4>> lookupTable(double vmin, double vmax, int size = 256) const;
};

// Throws InputError(path, "line N: ...") on a broken file.
TransferFunction1D readTransferFunction1D(const std::string& path);
TransferFunction1D parseTransferFunction1D(const std::string& text, const std::string& nameForErrors);
std::string formatTransferFunction1D(const TransferFunction1D& tf);
void writeTransferFunction1D(const std::string& path, const TransferFunction1D& tf);  // atomic

// Built-in presets: "part" (air clear, material grey and opaque), "part-translucent",
// "dense" (only the densest material), "pores" (air-like values red). Throws std::invalid_argument.
TransferFunction1D transferFunctionPreset(const std::string& name);
std::vector<std::string> transferFunctionPresetNames();

}  // namespace ctvdb::io
