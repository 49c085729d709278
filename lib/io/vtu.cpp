#include "io/vtu.hpp"

#include <cstring>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/atomic_file.hpp"

namespace dembreak {
namespace {

/// VTK's inline binary layout: base64 of (UInt64 byte count, then the raw little-endian values).
template <class T>
std::string encode_block(const std::vector<T>& values) {
  const std::uint64_t bytes = values.size() * sizeof(T);
  std::string raw(sizeof bytes + bytes, '\0');
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes) std::memcpy(raw.data() + sizeof bytes, values.data(), bytes);
  return base64_encode(raw);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

template <class T>
void data_array(std::ostream& o, const std::string& type, const std::string& name, int components,
                const std::vector<T>& values) {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << xml_escape(name) << "\" NumberOfComponents=\""
    << components << "\" format=\"binary\">\n          " << encode_block(values) << "\n        </DataArray>\n";
}

void check_size(const std::string& path, const VtkArray& a, std::size_t count, const std::string& what) {
  if (a.components < 1 || a.values.size() != count * static_cast<std::size_t>(a.components))
    throw InputError(path + ": " + what + " array " + a.name + ": must hold " + std::to_string(count) + " × " +
                     std::to_string(a.components) + " values, got " + std::to_string(a.values.size()));
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto v = (std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16) |
                   (std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8) |
                   std::uint32_t{static_cast<unsigned char>(bytes[i + 2])};
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  if (const auto rest = bytes.size() - i; rest > 0) {
    std::uint32_t v = std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16;
    if (rest == 2) v |= std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += rest == 2 ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void write_vtu(const std::string& path, const Vec3Array& points, std::span<const std::int64_t> pairs,
               const std::vector<VtkArray>& point_data, const std::vector<VtkArray>& cell_data) {
  const std::size_t n = points.size(), m = pairs.size() / 2;
  if (pairs.size() % 2) throw InputError(path + ": bond pairs: odd number of indices, got " + std::to_string(pairs.size()));
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k] < 0 || static_cast<std::size_t>(pairs[k]) >= n)
      throw InputError(path + ": bond " + std::to_string(k / 2) + ": point index out of range [0, " + std::to_string(n) +
                       "), got " + std::to_string(pairs[k]));
  for (const auto& a : point_data) check_size(path, a, n, "point-data");
  for (const auto& a : cell_data) check_size(path, a, m, "cell-data");

  std::vector<double> xyz(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * i + static_cast<std::size_t>(k)] = points[i][k];
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  connectivity.reserve(n + 2 * m);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity.push_back(static_cast<std::int64_t>(i));
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(1);  // VTK_VERTEX
  }
  for (std::size_t k = 0; k < m; ++k) {
    connectivity.push_back(pairs[2 * k]);
    connectivity.push_back(pairs[2 * k + 1]);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(3);  // VTK_LINE
  }

  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <UnstructuredGrid>\n"
    << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n + m << "\">\n"
    << "      <Points>\n";
  data_array(o, "Float64", "position", 3, xyz);
  o << "      </Points>\n      <Cells>\n";
  data_array(o, "Int64", "connectivity", 1, connectivity);
  data_array(o, "Int64", "offsets", 1, offsets);
  data_array(o, "UInt8", "types", 1, types);
  o << "      </Cells>\n      <PointData>\n";
  for (const auto& a : point_data) data_array(o, "Float64", a.name, a.components, a.values);
  o << "      </PointData>\n      <CellData>\n";
  std::vector<double> kind(n, 0.0);
  kind.resize(n + m, 1.0);
  data_array(o, "Float64", "cell_kind", 1, kind);
  for (const auto& a : cell_data) {
    std::vector<double> padded(n * static_cast<std::size_t>(a.components), std::numeric_limits<double>::quiet_NaN());
    padded.insert(padded.end(), a.values.begin(), a.values.end());
    data_array(o, "Float64", a.name, a.components, padded);
  }
  o << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  write_text_atomic(path, o.str());
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const auto& [t, file] : steps)
    o << "    <DataSet timestep=\"" << num(t) << "\" group=\"\" part=\"0\" file=\"" << xml_escape(file) << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  write_text_atomic(path, o.str());
}

}  // namespace dembreak
