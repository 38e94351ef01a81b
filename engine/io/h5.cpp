#include "engine/io/h5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace densus {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "h5.hpp stores HDF5 ids as std::int64_t");

/// Switches off HDF5's automatic error printing for one wrapper call and restores the caller's
/// handler afterwards: our exceptions carry the message, and other code's setting is untouched.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// Owns one HDF5 id and closes it with the matching H5?close.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  Id(Id&& other) noexcept : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id& operator=(Id&&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  Closer close_;
};

/// The innermost message on HDF5's error stack (the most specific one, e.g. the OS error).
std::string hdf5_detail() {
  std::string detail;
  auto keep_innermost = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    if (e->desc) *static_cast<std::string*>(out) = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

/// What an error message names: the file and the object (or attribute) being handled.
struct Where {
  const std::string& file;
  std::string object;

  [[noreturn]] void fail(const std::string& what) const {
    std::string msg = "HDF5 file '" + file + "', " + object + ": " + what;
    const std::string detail = hdf5_detail();
    if (!detail.empty()) msg += " (" + detail + ")";
    throw std::runtime_error(msg);
  }
  hid_t ok(hid_t id, const char* what) const {
    if (id < 0) fail(what);
    return id;
  }
  void ok(herr_t status, const char* what) const {
    if (status < 0) fail(what);
  }
};

/// "a/b/", "/a/b" -> "/a/b"; "" -> "/".
std::string absolute(const std::string& path) {
  const auto first = path.find_first_not_of('/');
  if (first == std::string::npos) return "/";
  const auto last = path.find_last_not_of('/');
  std::string out = "/";  // append, not "/" + substr: GCC 12 warns falsely (-Wrestrict)
  out.append(path, first, last - first + 1);
  return out;
}

Where object_at(const std::string& file, const std::string& path) {
  return {file, "object '" + absolute(path) + "'"};
}

Where attribute_at(const std::string& file, const std::string& object, const std::string& name) {
  return {file, "attribute '" + name + "' of '" + absolute(object) + "'"};
}

/// True if every link along `abs` exists. H5Lexists alone fails on a missing parent.
bool link_exists(hid_t file, const std::string& abs) {
  if (abs == "/") return true;
  for (std::size_t pos = 1; pos <= abs.size();) {
    const std::size_t next = std::min(abs.find('/', pos), abs.size());
    if (H5Lexists(file, abs.substr(0, next).c_str(), H5P_DEFAULT) <= 0) return false;
    pos = next + 1;
  }
  return true;
}

/// Link-creation properties that create missing parent groups.
Id with_parents(const Where& w) {
  Id lcpl(w.ok(H5Pcreate(H5P_LINK_CREATE), "cannot create property list"), H5Pclose);
  w.ok(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set property list");
  return lcpl;
}

/// Opens an existing object, or creates it as a group (with its parents).
Id open_or_create(hid_t file, const std::string& file_name, const std::string& object) {
  const std::string abs = absolute(object);
  const Where w = object_at(file_name, abs);
  if (link_exists(file, abs)) {
    return Id(w.ok(H5Oopen(file, abs.c_str(), H5P_DEFAULT), "cannot open"), H5Oclose);
  }
  const Id lcpl = with_parents(w);
  return Id(w.ok(H5Gcreate2(file, abs.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create group"),
            H5Gclose);
}

Id open_existing(hid_t file, const Where& w, const std::string& abs) {
  if (!link_exists(file, abs)) w.fail("not found");
  return Id(w.ok(H5Oopen(file, abs.c_str(), H5P_DEFAULT), "cannot open"), H5Oclose);
}

/// Writes one attribute, replacing an older one of the same name.
void write_attr(hid_t file, const std::string& file_name, const std::string& object,
                const std::string& name, hid_t file_type, hid_t mem_type, hid_t space,
                const void* data) {
  const Id obj = open_or_create(file, file_name, object);
  const Where w = attribute_at(file_name, object, name);
  if (H5Aexists(obj.get(), name.c_str()) > 0) {
    w.ok(H5Adelete(obj.get(), name.c_str()), "cannot replace");
  }
  const Id a(w.ok(H5Acreate2(obj.get(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT),
                  "cannot create"),
             H5Aclose);
  if (data == nullptr) return;  // an empty vector: HDF5 refuses a null buffer even for 0 values
  w.ok(H5Awrite(a.get(), mem_type, data), "cannot write");
}

void write_dataset(hid_t file, const std::string& file_name, const std::string& path,
                   const std::vector<hsize_t>& dims, hid_t file_type, hid_t mem_type,
                   const void* data) {
  const std::string abs = absolute(path);
  const Where w = object_at(file_name, abs);
  if (link_exists(file, abs)) w.fail("already exists");
  const Id space(w.ok(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                      "cannot create dataspace"),
                 H5Sclose);
  const Id lcpl = with_parents(w);
  const Id d(w.ok(H5Dcreate2(file, abs.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT,
                             H5P_DEFAULT),
                  "cannot create dataset"),
             H5Dclose);
  w.ok(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write dataset");
}

/// A variable-length UTF-8 string type (h5dump and h5py show it as plain text).
Id string_type(const Where& w) {
  Id t(w.ok(H5Tcopy(H5T_C_S1), "cannot copy string type"), H5Tclose);
  w.ok(H5Tset_size(t.get(), H5T_VARIABLE), "cannot size string type");
  w.ok(H5Tset_cset(t.get(), H5T_CSET_UTF8), "cannot set string charset");
  return t;
}

/// Appends one name during an H5Aiterate2/H5Literate walk; no exception may cross the C code.
herr_t append_name(void* names, const char* name) noexcept {
  try {
    static_cast<std::vector<std::string>*>(names)->emplace_back(name);
    return 0;
  } catch (...) {
    return -1;
  }
}

/// An opened attribute plus its type class and element count, for the readers below.
struct OpenAttr {
  Id attr, type;
  H5T_class_t type_class;
  hssize_t count;
};

OpenAttr open_attr(hid_t file, const Where& w, const std::string& object, const std::string& name) {
  const std::string abs = absolute(object);
  const Id obj = open_existing(file, object_at(w.file, abs), abs);
  if (H5Aexists(obj.get(), name.c_str()) <= 0) w.fail("not found");
  Id a(w.ok(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), "cannot open"), H5Aclose);
  Id type(w.ok(H5Aget_type(a.get()), "cannot get type"), H5Tclose);
  const Id space(w.ok(H5Aget_space(a.get()), "cannot get dataspace"), H5Sclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  return {std::move(a), std::move(type), cls, count};
}

/// An opened dataset plus its type class and dimensions.
struct OpenDataset {
  Id dataset;
  H5T_class_t type_class;
  std::vector<hsize_t> dims;
};

OpenDataset open_dataset(hid_t file, const Where& w, const std::string& abs, int rank) {
  if (!link_exists(file, abs)) w.fail("not found");
  Id d(H5Dopen2(file, abs.c_str(), H5P_DEFAULT), H5Dclose);
  if (d.get() < 0) w.fail("not a dataset");
  const Id type(w.ok(H5Dget_type(d.get()), "cannot get type"), H5Tclose);
  const Id space(w.ok(H5Dget_space(d.get()), "cannot get dataspace"), H5Sclose);
  const int actual_rank = H5Sget_simple_extent_ndims(space.get());
  if (actual_rank != rank) {
    w.fail("has rank " + std::to_string(actual_rank) + ", expected " + std::to_string(rank));
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {std::move(d), H5Tget_class(type.get()), dims};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// H5Writer

H5Writer::H5Writer(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
  const QuietErrors quiet;
  const Where w{path_, "file (writing '" + tmp_path_ + "')"};
  // 1.8+ object headers: attributes above 64 kB (long parameter echoes) go to dense storage.
  const Id fapl(w.ok(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list"), H5Pclose);
  w.ok(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
       "cannot set format version");
  file_ =
      w.ok(H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create");
}

H5Writer::~H5Writer() {
  if (file_ < 0) return;
  const QuietErrors quiet;
  H5Fclose(file_);
  std::remove(tmp_path_.c_str());
}

std::int64_t H5Writer::file() const {
  if (file_ < 0) Where{path_, "file"}.fail("already committed");
  return file_;
}

void H5Writer::fail_int64_range(const std::string& object, const std::string& name) const {
  attribute_at(path_, object, name).fail("integer does not fit in int64");
}

void H5Writer::attr(const std::string& object, const std::string& name, double value) {
  const QuietErrors quiet;
  const Id space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(file(), path_, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void H5Writer::attr(const std::string& object, const std::string& name, std::int64_t value) {
  const QuietErrors quiet;
  const Id space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(file(), path_, object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &value);
}

void H5Writer::attr(const std::string& object, const std::string& name, const std::string& value) {
  const QuietErrors quiet;
  const Id type = string_type(attribute_at(path_, object, name));
  const Id space(H5Screate(H5S_SCALAR), H5Sclose);
  const char* text = value.c_str();  // variable-length strings are written as char* (ends at NUL)
  write_attr(file(), path_, object, name, type.get(), type.get(), space.get(), &text);
}

void H5Writer::attr(const std::string& object, const std::string& name,
                    const std::vector<double>& values) {
  const QuietErrors quiet;
  const hsize_t n = values.size();
  const Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  write_attr(file(), path_, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(),
             values.data());
}

void H5Writer::dataset(const std::string& path, const std::vector<double>& values) {
  const QuietErrors quiet;
  write_dataset(file(), path_, path, {values.size()}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                values.data());
}

void H5Writer::dataset(const std::string& path, const std::vector<double>& rowmajor,
                       std::size_t rows, std::size_t cols) {
  const QuietErrors quiet;
  if (rowmajor.size() != rows * cols) {
    object_at(path_, path)
        .fail(std::to_string(rowmajor.size()) + " values for a " + std::to_string(rows) + " x " +
              std::to_string(cols) + " dataset");
  }
  write_dataset(file(), path_, path, {rows, cols}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                rowmajor.data());
}

void H5Writer::dataset(const std::string& path, const std::vector<std::int64_t>& values) {
  const QuietErrors quiet;
  write_dataset(file(), path_, path, {values.size()}, H5T_STD_I64LE, H5T_NATIVE_INT64,
                values.data());
}

void H5Writer::commit() {
  const QuietErrors quiet;
  const Where w{path_, "file"};
  const hid_t f = file();
  file_ = -1;
  w.ok(H5Fclose(f), "cannot close");
  // rename() within one directory is atomic: readers see either no file or the complete one.
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    w.fail("cannot rename from '" + tmp_path_ + "' (data left there): " + std::strerror(errno));
  }
}

// ---------------------------------------------------------------------------------------------
// H5Reader

H5Reader::H5Reader(std::string path) : path_(std::move(path)) {
  const QuietErrors quiet;
  file_ = Where{path_, "file"}.ok(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                                  "cannot open for reading");
}

H5Reader::~H5Reader() {
  const QuietErrors quiet;
  H5Fclose(file_);
}

bool H5Reader::exists(const std::string& path) const {
  const QuietErrors quiet;
  return link_exists(file_, absolute(path));
}

double H5Reader::attr_double(const std::string& object, const std::string& name) const {
  const QuietErrors quiet;
  const Where w = attribute_at(path_, object, name);
  const OpenAttr a = open_attr(file_, w, object, name);
  if (a.type_class != H5T_FLOAT && a.type_class != H5T_INTEGER) w.fail("is not a number");
  if (a.count != 1) w.fail("is not a scalar");
  double value = 0.0;
  w.ok(H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, &value), "cannot read");
  return value;
}

std::int64_t H5Reader::attr_int64(const std::string& object, const std::string& name) const {
  const QuietErrors quiet;
  const Where w = attribute_at(path_, object, name);
  const OpenAttr a = open_attr(file_, w, object, name);
  if (a.type_class != H5T_INTEGER) w.fail("is not an integer");
  if (a.count != 1) w.fail("is not a scalar");
  std::int64_t value = 0;
  w.ok(H5Aread(a.attr.get(), H5T_NATIVE_INT64, &value), "cannot read");
  return value;
}

std::string H5Reader::attr_string(const std::string& object, const std::string& name) const {
  const QuietErrors quiet;
  const Where w = attribute_at(path_, object, name);
  const OpenAttr a = open_attr(file_, w, object, name);
  if (a.type_class != H5T_STRING) w.fail("is not a string");
  if (a.count != 1) w.fail("is not a scalar");
  // Read in the file's own character set: HDF5 does not convert between ASCII and UTF-8.
  const Id mem(w.ok(H5Tcopy(H5T_C_S1), "cannot copy string type"), H5Tclose);
  H5Tset_cset(mem.get(), H5Tget_cset(a.type.get()));
  if (H5Tis_variable_str(a.type.get()) > 0) {
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* text = nullptr;
    w.ok(H5Aread(a.attr.get(), mem.get(), &text), "cannot read");
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(a.type.get());
  std::string value(size + 1, '\0');  // room for a terminator even in a NULLPAD string
  H5Tset_size(mem.get(), size + 1);
  w.ok(H5Aread(a.attr.get(), mem.get(), value.data()), "cannot read");
  value.resize(std::strlen(value.c_str()));
  return value;
}

std::vector<double> H5Reader::attr_doubles(const std::string& object,
                                           const std::string& name) const {
  const QuietErrors quiet;
  const Where w = attribute_at(path_, object, name);
  const OpenAttr a = open_attr(file_, w, object, name);
  if (a.type_class != H5T_FLOAT && a.type_class != H5T_INTEGER) w.fail("is not numeric");
  std::vector<double> values(static_cast<std::size_t>(a.count));
  if (!values.empty()) w.ok(H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, values.data()), "cannot read");
  return values;
}

std::vector<double> H5Reader::dataset_doubles(const std::string& path) const {
  const QuietErrors quiet;
  const Where w = object_at(path_, path);
  const OpenDataset d = open_dataset(file_, w, absolute(path), 1);
  if (d.type_class != H5T_FLOAT && d.type_class != H5T_INTEGER) w.fail("is not numeric");
  std::vector<double> values(d.dims[0]);
  if (!values.empty()) {
    w.ok(H5Dread(d.dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
         "cannot read");
  }
  return values;
}

H5Matrix H5Reader::dataset_matrix(const std::string& path) const {
  const QuietErrors quiet;
  const Where w = object_at(path_, path);
  const OpenDataset d = open_dataset(file_, w, absolute(path), 2);
  if (d.type_class != H5T_FLOAT && d.type_class != H5T_INTEGER) w.fail("is not numeric");
  H5Matrix m{d.dims[0], d.dims[1], std::vector<double>(d.dims[0] * d.dims[1])};
  if (!m.values.empty()) {
    w.ok(
        H5Dread(d.dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.values.data()),
        "cannot read");
  }
  return m;
}

std::vector<std::int64_t> H5Reader::dataset_int64s(const std::string& path) const {
  const QuietErrors quiet;
  const Where w = object_at(path_, path);
  const OpenDataset d = open_dataset(file_, w, absolute(path), 1);
  if (d.type_class != H5T_INTEGER) w.fail("is not an integer dataset");
  std::vector<std::int64_t> values(d.dims[0]);
  if (!values.empty()) {
    w.ok(H5Dread(d.dataset.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
         "cannot read");
  }
  return values;
}

std::vector<std::string> H5Reader::attr_names(const std::string& object) const {
  const QuietErrors quiet;
  const std::string abs = absolute(object);
  const Where w = object_at(path_, abs);
  const Id obj = open_existing(file_, w, abs);
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) {
    return append_name(out, name);
  };
  w.ok(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names),
       "cannot list attributes");
  return names;
}

std::vector<std::string> H5Reader::children(const std::string& group) const {
  const QuietErrors quiet;
  const std::string abs = absolute(group);
  const Where w = object_at(path_, abs);
  if (!link_exists(file_, abs)) w.fail("not found");
  const Id g(H5Gopen2(file_, abs.c_str(), H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) w.fail("not a group");
  std::vector<std::string> names;
  // `auto` for the link-info argument: its type is H5L_info_t in 1.10 and H5L_info2_t in 1.12.
  auto collect = [](hid_t, const char* name, const auto*, void* out) {
    return append_name(out, name);
  };
  w.ok(H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names),
       "cannot list children");
  return names;
}

}  // namespace densus
