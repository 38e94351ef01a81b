#pragma once
// A thin RAII layer over the HDF5 C API: just what densus writes (attributes, 1D/2D datasets)
// and what analysis reads back. Paths are "/"-separated and relative to the root ("" or "/" is
// the root itself). Every failure throws std::runtime_error naming the file and the object;
// HDF5's own error-stack printing is switched off for the duration of each call. Serial HDF5
// is not thread-safe: use these from one thread.
//
// hdf5.h stays out of this header: an HDF5 id is a 64-bit integer (hid_t, checked in h5.cpp).
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace densus {

/// Writes one HDF5 file atomically: everything goes to `<path>.tmp`, and commit() renames it to
/// `path`. A run killed before commit leaves no file that looks complete. (The rename is atomic
/// against a killed process; surviving a power cut would also need an fsync, which we skip.)
class H5Writer {
 public:
  /// Creates (truncates) `<path>.tmp`.
  explicit H5Writer(std::string path);
  /// Without commit(), closes and deletes the temporary file.
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Attribute `name` on `object` (a group, created with its parents if missing, or an existing
  /// dataset). An existing attribute of that name is replaced.
  void attr(const std::string& object, const std::string& name, double value);
  void attr(const std::string& object, const std::string& name, std::int64_t value);
  void attr(const std::string& object, const std::string& name, const std::string& value);
  void attr(const std::string& object, const std::string& name, const std::vector<double>& values);
  /// Any other integer (int, size_t, ...) is stored as int64; without this, `attr(o, n, 3)`
  /// would be ambiguous between double and int64.
  template <std::integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, std::int64_t>)
  void attr(const std::string& object, const std::string& name, T value) {
    if (!std::in_range<std::int64_t>(value)) fail_int64_range(object, name);
    attr(object, name, static_cast<std::int64_t>(value));
  }

  /// 1D dataset of doubles at `path` (parent groups created on demand; must not exist yet).
  void dataset(const std::string& path, const std::vector<double>& values);
  /// 2D dataset rows x cols from row-major data (rowmajor.size() must be rows * cols).
  void dataset(const std::string& path, const std::vector<double>& rowmajor, std::size_t rows,
               std::size_t cols);
  /// 1D dataset of 64-bit integers.
  void dataset(const std::string& path, const std::vector<std::int64_t>& values);

  /// Closes the file and renames `<path>.tmp` to `path` (replacing an older file).
  void commit();

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail_int64_range(const std::string& object, const std::string& name) const;
  std::int64_t file() const;  // the open file id; throws after commit()

  std::string path_;
  std::string tmp_path_;
  std::int64_t file_ = -1;
};

/// A 2D dataset read back: row-major values.
struct H5Matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> values;
  double operator()(std::size_t r, std::size_t c) const { return values[r * cols + c]; }
};

/// Opens an HDF5 file read-only.
class H5Reader {
 public:
  explicit H5Reader(std::string path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  /// True if the group or dataset at `path` exists (all its parents too).
  bool exists(const std::string& path) const;

  /// Scalar attribute as double (an integer attribute converts; a string throws).
  double attr_double(const std::string& object, const std::string& name) const;
  /// Scalar integer attribute (a floating-point one throws rather than truncating).
  std::int64_t attr_int64(const std::string& object, const std::string& name) const;
  /// String attribute, fixed or variable length.
  std::string attr_string(const std::string& object, const std::string& name) const;
  /// 1D attribute of doubles.
  std::vector<double> attr_doubles(const std::string& object, const std::string& name) const;

  /// 1D dataset of doubles.
  std::vector<double> dataset_doubles(const std::string& path) const;
  /// 2D dataset of doubles.
  H5Matrix dataset_matrix(const std::string& path) const;
  /// 1D dataset of integers.
  std::vector<std::int64_t> dataset_int64s(const std::string& path) const;

  /// Names of the attributes of `object`, in name order.
  std::vector<std::string> attr_names(const std::string& object) const;
  /// Names of the direct children (groups and datasets) of `group`, in name order.
  std::vector<std::string> children(const std::string& group) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::int64_t file_ = -1;
};

}  // namespace densus
