#pragma once
// VTK XML writers for ParaView (docs/file-formats.md): an UnstructuredGrid .vtu of spheres as points (one
// vertex cell each) and bonds as lines, and a .pvd collection (time → file). Arrays are Float64,
// base64-encoded inline; files are written atomically.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

struct VtkArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // row-major, count × components
};

/// points: N positions; pairs: flattened M×2 indices (lines); point_data sized N·components;
/// cell_data sized M·components (one value per line). The grid holds N vertex cells (one per
/// particle, cells 0..N−1, so that every representation shows the particles) followed by the M
/// lines (cells N..N+M−1); each cell array is NaN on the vertex cells, and the cell array
/// `cell_kind` (0 particle, 1 bond) tells them apart. Show the particles with the Point Gaussian
/// or Glyph representation scaled by a "radius" point array. Throws InputError on sizes that do
/// not match, RunError when the file cannot be written.
void write_vtu(const std::string& path, const Vec3Array& points, std::span<const std::int64_t> pairs,
               const std::vector<VtkArray>& point_data, const std::vector<VtkArray>& cell_data);

/// A ParaView collection: one DataSet per (time, file), file names relative to the .pvd.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps);

/// RFC 4648 base64 of `bytes` (exposed for tests).
std::string base64_encode(std::string_view bytes);

}  // namespace dembreak
