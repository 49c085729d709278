#pragma once
// A thin RAII layer over the HDF5 C API for the fixed datasets of
// docs/file-formats.md. Readers name the file and dataset in every error (exit 2); writers go
// through an AtomicFile.
#include <hdf5.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/vec.hpp"
#include "io/atomic_file.hpp"

namespace dembreak {

/// The format version written as the root attribute `format_version`; readers check it when
/// present.
inline constexpr std::int64_t hdf5_format_version = 1;

class H5Reader {
 public:
  /// Opens an existing HDF5 file read-only. Throws InputError if missing or not HDF5.
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  const std::string& path() const { return path_; }
  bool has(const std::string& dataset) const;

  /// Shape of a dataset (throws InputError when missing).
  std::vector<hsize_t> shape(const std::string& dataset) const;
  /// A 1-D f64 dataset of length `expected` (any length when expected < 0).
  std::vector<double> read_f64(const std::string& dataset, std::int64_t expected = -1) const;
  /// An N×3 f64 dataset (N = expected, or any when < 0).
  Vec3Array read_vec3(const std::string& dataset, std::int64_t expected = -1) const;
  /// A 1-D or N×cols dataset of any integer type, flattened row-major.
  std::vector<std::int64_t> read_int(const std::string& dataset, std::int64_t expected_rows = -1,
                                     int cols = 1) const;

  /// Rejects a dembreak file of another kind: when the root attribute `tool` is present it must
  /// be one of `tools`, else InputError "<path>: is a fragments.h5 (written by label-fragments),
  /// not <expected>". Hand-written files (no `tool`) pass.
  void require_kind(const std::string& expected, std::initializer_list<const char*> tools) const;

  std::optional<std::string> attr_string(const std::string& name) const;
  std::optional<double> attr_f64(const std::string& name) const;
  std::optional<std::int64_t> attr_int(const std::string& name) const;

 private:
  hid_t open_dataset(const std::string& dataset) const;
  void check_extent(hid_t d, const std::string& dataset, const std::vector<hsize_t>& dims) const;
  void require_single_value(hid_t attribute, const std::string& name) const;
  std::string path_;
  hid_t file_ = -1;
};

class H5Writer {
 public:
  /// Builds the file in memory; commit() writes it to `<path>.tmp.<pid>` and renames that onto
  /// `path`. A writer destroyed without commit() leaves nothing on disk.
  explicit H5Writer(const std::string& path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void write_f64(const std::string& dataset, const std::vector<double>& data);
  void write_vec3(const std::string& dataset, const Vec3Array& data);
  void write_f64_matrix(const std::string& dataset, const std::vector<double>& row_major, hsize_t rows, hsize_t cols);
  void write_i64(const std::string& dataset, const std::vector<std::int64_t>& data, hsize_t cols = 1);
  void write_u8(const std::string& dataset, const std::vector<std::uint8_t>& data);
  void write_i8(const std::string& dataset, const std::vector<std::int8_t>& data);

  /// Root attributes (or on a group/dataset with `object` = its path).
  void attr(const std::string& name, const std::string& value, const std::string& object = "/");
  void attr(const std::string& name, double value, const std::string& object = "/");
  void attr(const std::string& name, std::int64_t value, const std::string& object = "/");

  /// Writes the file (RunError naming it and the reason on a full disk or another I/O error,
  /// leaving nothing behind) and renames it into place.
  void commit();
  const std::string& path() const { return out_.target(); }

 private:
  void write_raw(const std::string& dataset, hid_t mem_type, hid_t file_type, const void* data,
                 const std::vector<hsize_t>& dims);
  void write_scalar_attr(const std::string& name, const std::string& object, hid_t file_type, hid_t mem_type,
                         const void* value);
  AtomicFile out_;
  hid_t file_ = -1;
};

}  // namespace dembreak
