#include "io/hdf5.hpp"

#include <cstring>
#include <filesystem>

#include "core/errors.hpp"
#include "core/format.hpp"

namespace dembreak {
namespace {

/// HDF5 prints its own error stack by default; dembreak reports errors itself.
void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

std::string dims_text(const std::vector<hsize_t>& d) {
  std::string s;
  for (auto x : d) s += (s.empty() ? "" : "x") + std::to_string(x);
  return s.empty() ? "scalar" : s;
}

/// zlib's largest compression ratio (RFC 1950/1951: a run is coded in at least ~1 bit per 258
/// bytes, 1032:1); a filtered dataset cannot hold more data than this times the file's size.
constexpr double kMaxCompression = 1032;

}  // namespace

void H5Reader::check_extent(hid_t d, const std::string& dataset, const std::vector<hsize_t>& dims) const {
  // A corrupt header can claim any extent; the data must fit in the file (stored as it is, or at
  // best compressed), else the read would ask for memory the file cannot fill.
  hsize_t file_bytes = 0;
  H5Fget_filesize(file_, &file_bytes);
  Handle type{H5Dget_type(d), H5Tclose};
  double bytes = static_cast<double>(H5Tget_size(type.id));
  for (auto n : dims) bytes *= static_cast<double>(n);
  Handle plist{H5Dget_create_plist(d), H5Pclose};
  const bool filtered = plist.id >= 0 && H5Pget_layout(plist.id) == H5D_CHUNKED && H5Pget_nfilters(plist.id) > 0;
  const double limit = static_cast<double>(file_bytes) * (filtered ? kMaxCompression : 1.0);
  if (bytes > limit)
    throw InputError(path_ + ": dataset " + dataset + ": shape " + dims_text(dims) + " needs " +
                     sig(bytes) + " bytes, more than the file of " +
                     std::to_string(file_bytes) + " bytes holds (corrupt file)");
}

H5Reader::H5Reader(const std::string& path) : path_(path) {
  silence_hdf5();
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path + ": cannot open HDF5 file");
  try {  // the destructor does not run when the constructor throws: close the file here
    if (auto v = attr_int("format_version"); v && *v > hdf5_format_version)
      throw InputError(path + ": format_version " + std::to_string(*v) + " is newer than this dembreak reads (" +
                       std::to_string(hdf5_format_version) + ")");
  } catch (...) {
    H5Fclose(file_);
    file_ = -1;
    throw;
  }
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::has(const std::string& dataset) const {
  // Walk the path so that a missing intermediate group is not an error.
  std::string partial;
  std::size_t pos = 1;
  while (pos <= dataset.size()) {
    const auto next = dataset.find('/', pos);
    partial = dataset.substr(0, next);
    if (H5Lexists(file_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return H5Oexists_by_name(file_, dataset.c_str(), H5P_DEFAULT) > 0;
}

hid_t H5Reader::open_dataset(const std::string& dataset) const {
  if (!has(dataset)) throw InputError(path_ + ": dataset " + dataset + ": missing");
  const hid_t d = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
  if (d < 0) throw InputError(path_ + ": " + dataset + ": not a dataset");
  return d;
}

std::vector<hsize_t> H5Reader::shape(const std::string& dataset) const {
  Handle d{open_dataset(dataset), H5Dclose};
  Handle space{H5Dget_space(d.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  return dims;
}

std::vector<double> H5Reader::read_f64(const std::string& dataset, std::int64_t expected) const {
  Handle d{open_dataset(dataset), H5Dclose};
  Handle type{H5Dget_type(d.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_FLOAT && H5Tget_class(type.id) != H5T_INTEGER)
    throw InputError(path_ + ": dataset " + dataset + ": must be numeric");
  const auto dims = shape(dataset);
  if (dims.size() != 1)
    throw InputError(path_ + ": dataset " + dataset + ": must be 1-D, has shape " + dims_text(dims));
  if (expected >= 0 && dims[0] != static_cast<hsize_t>(expected))
    throw InputError(path_ + ": dataset " + dataset + ": must have " + std::to_string(expected) +
                     " entries, has " + std::to_string(dims[0]));
  check_extent(d.id, dataset, dims);
  std::vector<double> out(dims[0]);
  if (!out.empty() && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(path_ + ": dataset " + dataset + ": read failed");
  return out;
}

Vec3Array H5Reader::read_vec3(const std::string& dataset, std::int64_t expected) const {
  Handle d{open_dataset(dataset), H5Dclose};
  Handle type{H5Dget_type(d.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_FLOAT && H5Tget_class(type.id) != H5T_INTEGER)
    throw InputError(path_ + ": dataset " + dataset + ": must be numeric");
  const auto dims = shape(dataset);
  if (dims.size() != 2 || dims[1] != 3)
    throw InputError(path_ + ": dataset " + dataset + ": must be N×3, has shape " + dims_text(dims));
  if (expected >= 0 && dims[0] != static_cast<hsize_t>(expected))
    throw InputError(path_ + ": dataset " + dataset + ": must have " + std::to_string(expected) + " rows, has " +
                     std::to_string(dims[0]));
  check_extent(d.id, dataset, dims);
  std::vector<double> flat(dims[0] * 3);
  if (!flat.empty() && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()) < 0)
    throw InputError(path_ + ": dataset " + dataset + ": read failed");
  Vec3Array out(dims[0]);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

std::vector<std::int64_t> H5Reader::read_int(const std::string& dataset, std::int64_t expected_rows, int cols) const {
  Handle d{open_dataset(dataset), H5Dclose};
  Handle type{H5Dget_type(d.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_INTEGER)
    throw InputError(path_ + ": dataset " + dataset + ": must be of an integer type");
  const auto dims = shape(dataset);
  const bool ok = cols == 1 ? dims.size() == 1 : (dims.size() == 2 && dims[1] == static_cast<hsize_t>(cols));
  if (!ok)
    throw InputError(path_ + ": dataset " + dataset + ": must be " + (cols == 1 ? std::string("1-D") : "N×" + std::to_string(cols)) +
                     ", has shape " + dims_text(dims));
  if (expected_rows >= 0 && dims[0] != static_cast<hsize_t>(expected_rows))
    throw InputError(path_ + ": dataset " + dataset + ": must have " + std::to_string(expected_rows) + " rows, has " +
                     std::to_string(dims[0]));
  check_extent(d.id, dataset, dims);
  std::vector<std::int64_t> out(dims[0] * static_cast<hsize_t>(cols));
  if (!out.empty() && H5Dread(d.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(path_ + ": dataset " + dataset + ": read failed");
  return out;
}

void H5Reader::require_kind(const std::string& expected, std::initializer_list<const char*> tools) const {
  std::optional<std::string> tool;
  try {
    tool = attr_string("tool");
  } catch (const InputError&) {
    throw InputError(path_ + ": attribute tool: must be a string naming the dembreak tool that wrote it");
  }
  if (!tool) return;
  for (const char* t : tools)
    if (*tool == t) return;
  static const std::pair<const char*, const char*> kinds[] = {{"pack", "a packing.h5"},
                                                              {"bond", "an assembly.h5"},
                                                              {"simulate", "an impact.h5"},
                                                              {"label-fragments", "a fragments.h5"},
                                                              {"fit-ellipsoid", "a sizes.h5"}};
  std::string kind = "a file";
  for (const auto& [t, k] : kinds)
    if (*tool == t) kind = k;
  throw InputError(path_ + ": is " + kind + " (written by " + *tool + "), not " + expected);
}

std::optional<std::string> H5Reader::attr_string(const std::string& name) const {
  if (H5Aexists(file_, name.c_str()) <= 0) return std::nullopt;
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) throw InputError(path_ + ": attribute " + name + ": must be a string");
  require_single_value(a.id, name);
  if (H5Tis_variable_str(type.id) > 0) {
    Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5T_CSET_UTF8);
    char* buf = nullptr;
    if (H5Aread(a.id, mem.id, &buf) < 0) throw InputError(path_ + ": attribute " + name + ": read failed");
    std::string s = buf ? buf : "";
    H5free_memory(buf);
    return s;
  }
  const std::size_t n = H5Tget_size(type.id);
  hsize_t file_bytes = 0;
  H5Fget_filesize(file_, &file_bytes);
  if (n > file_bytes)
    throw InputError(path_ + ": attribute " + name + ": a string of " + std::to_string(n) + " bytes in a file of " +
                     std::to_string(file_bytes) + " (corrupt file)");
  std::string s(n, '\0');
  if (H5Aread(a.id, type.id, s.data()) < 0) throw InputError(path_ + ": attribute " + name + ": read failed");
  s.resize(std::strlen(s.c_str()));
  return s;
}

void H5Reader::require_single_value(hid_t attribute, const std::string& name) const {
  // H5Aread writes every element of the attribute: one number needs a dataspace of one point.
  Handle space{H5Aget_space(attribute), H5Sclose};
  const hssize_t n = space.id >= 0 ? H5Sget_simple_extent_npoints(space.id) : -1;
  if (n != 1)
    throw InputError(path_ + ": attribute " + name + ": must be a single value, has " +
                     (n < 0 ? std::string("an unreadable shape") : std::to_string(n) + " elements"));
}

std::optional<double> H5Reader::attr_f64(const std::string& name) const {
  if (H5Aexists(file_, name.c_str()) <= 0) return std::nullopt;
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  require_single_value(a.id, name);
  double x = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &x) < 0) throw InputError(path_ + ": attribute " + name + ": must be a number");
  return x;
}

std::optional<std::int64_t> H5Reader::attr_int(const std::string& name) const {
  if (H5Aexists(file_, name.c_str()) <= 0) return std::nullopt;
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  require_single_value(a.id, name);
  std::int64_t x = 0;
  if (H5Aread(a.id, H5T_NATIVE_INT64, &x) < 0) throw InputError(path_ + ": attribute " + name + ": must be an integer");
  return x;
}

H5Writer::H5Writer(const std::string& path) : out_(path) {
  silence_hdf5();
  // The file is built in memory (the core driver, no backing store) and written to disk in one
  // checked write at commit(): a full disk or any other I/O error then surfaces as a failed
  // write() naming the file, and never inside HDF5, whose close of a file that failed to flush
  // leaves a half-closed file behind that crashes the library at exit.
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (fapl.id < 0 || H5Pset_fapl_core(fapl.id, 1 << 20, 0) < 0)
    throw RunError(path + ": cannot set up the HDF5 file in memory");
  file_ = H5Fcreate(out_.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
  if (file_ < 0) throw RunError(path + ": cannot create " + out_.temp_path());
  attr("format_version", hdf5_format_version);
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);  // in memory only: nothing reaches the disk
}

void H5Writer::write_raw(const std::string& dataset, hid_t mem_type, hid_t file_type, const void* data,
                         const std::vector<hsize_t>& dims) {
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  Handle d{H5Dcreate2(file_, dataset.c_str(), file_type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (d.id < 0) throw RunError(out_.target() + ": cannot create dataset " + dataset);
  bool empty = false;
  for (auto x : dims) empty = empty || x == 0;
  if (!empty && H5Dwrite(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(out_.target() + ": cannot write dataset " + dataset);
}

void H5Writer::write_f64(const std::string& dataset, const std::vector<double>& data) {
  write_raw(dataset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data.data(), {data.size()});
}

void H5Writer::write_f64_matrix(const std::string& dataset, const std::vector<double>& row_major, hsize_t rows,
                                hsize_t cols) {
  write_raw(dataset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, row_major.data(), {rows, cols});
}

void H5Writer::write_vec3(const std::string& dataset, const Vec3Array& data) {
  std::vector<double> flat(data.size() * 3);
  for (std::size_t i = 0; i < data.size(); ++i)
    for (int k = 0; k < 3; ++k) flat[3 * i + static_cast<std::size_t>(k)] = data[i][k];
  write_f64_matrix(dataset, flat, data.size(), 3);
}

void H5Writer::write_i64(const std::string& dataset, const std::vector<std::int64_t>& data, hsize_t cols) {
  if (cols == 1)
    write_raw(dataset, H5T_NATIVE_INT64, H5T_STD_I64LE, data.data(), {data.size()});
  else
    write_raw(dataset, H5T_NATIVE_INT64, H5T_STD_I64LE, data.data(), {data.size() / cols, cols});
}

void H5Writer::write_u8(const std::string& dataset, const std::vector<std::uint8_t>& data) {
  write_raw(dataset, H5T_NATIVE_UINT8, H5T_STD_U8LE, data.data(), {data.size()});
}

void H5Writer::write_i8(const std::string& dataset, const std::vector<std::int8_t>& data) {
  write_raw(dataset, H5T_NATIVE_INT8, H5T_STD_I8LE, data.data(), {data.size()});
}

void H5Writer::attr(const std::string& name, const std::string& value, const std::string& object) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{H5Acreate_by_name(file_, object.c_str(), name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT),
           H5Aclose};
  const char* p = value.c_str();
  if (a.id < 0 || H5Awrite(a.id, type.id, &p) < 0) throw RunError(out_.target() + ": cannot write attribute " + name);
}

void H5Writer::attr(const std::string& name, double value, const std::string& object) {
  write_scalar_attr(name, object, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5Writer::attr(const std::string& name, std::int64_t value, const std::string& object) {
  write_scalar_attr(name, object, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void H5Writer::write_scalar_attr(const std::string& name, const std::string& object, hid_t file_type, hid_t mem_type,
                                 const void* value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{H5Acreate_by_name(file_, object.c_str(), name.c_str(), file_type, space.id, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, mem_type, value) < 0) throw RunError(out_.target() + ": cannot write attribute " + name);
}

void H5Writer::commit() {
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) throw RunError(out_.target() + ": flushing the HDF5 file failed");
  const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
  if (size < 0) throw RunError(out_.target() + ": cannot take the HDF5 file image");
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file_, image.data(), image.size()) != size)
    throw RunError(out_.target() + ": cannot take the HDF5 file image");
  const hid_t f = file_;
  file_ = -1;
  if (H5Fclose(f) < 0) throw RunError(out_.target() + ": closing the HDF5 file failed");
  out_.write(image);
  out_.commit();
}

}  // namespace dembreak
