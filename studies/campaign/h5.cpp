#include "campaign/h5.hpp"

#include <stdexcept>

namespace toughness::studies::h5 {

namespace {
// At exit HDF5 closes every file still open; a file whose close failed (a full disk) is still listed
// and crashes that pass (HDF5 1.10). Every file is closed explicitly before exit, so the exit pass is
// skipped; H5dont_atexit must run before the library's first use, hence a static initialiser.
const bool kNoCloseAtExit = [] { return H5dont_atexit() >= 0; }();
}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    Handle tmp(id_);
    id_ = o.id_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}
void check_status(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

Handle create_file(const std::string& path) {
  return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "creating " + path));
}

Handle try_open_file_read(const std::string& path) {
  QuietErrors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) return Handle();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
}

Handle open_file_read(const std::string& path) {
  Handle f = try_open_file_read(path);
  if (!f.valid()) throw std::runtime_error(path + ": not a readable HDF5 file");
  return f;
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(
      check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "creating group " + name));
}
Handle open_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "opening group " + name));
}
bool exists(hid_t parent, const std::string& name) {
  QuietErrors quiet;
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> member_names(hid_t group) {
  H5G_info_t info;
  check_status(H5Gget_info(group, &info), "group info");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw std::runtime_error("HDF5: cannot read a member name");
    std::string name(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), static_cast<std::size_t>(n) + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

void write_attr(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(check(H5Tcopy(H5T_C_S1), "string type"));
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"));
  Handle attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name));
  const char* p = value.c_str();
  check_status(H5Awrite(attr, type, &p), "writing attribute " + name);
}

void write_attr(hid_t obj, const std::string& name, double value) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"));
  Handle attr(
      check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name));
  check_status(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
}

void write_attr(hid_t obj, const std::string& name, long long value) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar space"));
  Handle attr(
      check(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name));
  check_status(H5Awrite(attr, H5T_NATIVE_LLONG, &value), "writing attribute " + name);
}

std::optional<std::string> read_attr_string(hid_t obj, const std::string& name) {
  QuietErrors quiet;
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) return std::nullopt;
  Handle ftype(H5Aget_type(attr));
  if (H5Tget_class(ftype) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(ftype) > 0) {
    Handle mtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(mtype, H5T_VARIABLE);
    H5Tset_cset(mtype, H5Tget_cset(ftype));
    char* p = nullptr;
    if (H5Aread(attr, mtype, &p) < 0 || !p) return std::nullopt;
    std::string s(p);
    Handle space(H5Aget_space(attr));
    H5Dvlen_reclaim(mtype, space, H5P_DEFAULT, &p);
    return s;
  }
  const std::size_t n = H5Tget_size(ftype);
  std::string s(n, '\0');
  Handle mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype, n);
  if (H5Aread(attr, mtype, s.data()) < 0) return std::nullopt;
  s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
  return s;
}

std::optional<double> read_attr_double(hid_t obj, const std::string& name) {
  QuietErrors quiet;
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  double v = 0.0;
  if (!attr.valid() || H5Aread(attr, H5T_NATIVE_DOUBLE, &v) < 0) return std::nullopt;
  return v;
}

void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& v, const std::string& unit) {
  const hsize_t dims[1] = {v.size()};
  Handle space(check(H5Screate_simple(1, dims, nullptr), "dataspace"));
  Handle dset(check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "dataset " + name));
  if (!v.empty())
    check_status(H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "writing " + name);
  if (!unit.empty()) write_attr(dset, "unit", unit);
}

namespace {

/// A rows x cols dataset of the file type `stored` from row-major data of the memory type `memory`.
Handle write_2d(hid_t parent, const std::string& name, hid_t stored, hid_t memory, const void* data, std::size_t size,
                std::size_t rows, std::size_t cols) {
  if (size != rows * cols) throw std::invalid_argument("HDF5 dataset " + name + " has the wrong size");
  const hsize_t dims[2] = {rows, cols};
  Handle space(check(H5Screate_simple(2, dims, nullptr), "dataspace"));
  Handle dset(
      check(H5Dcreate2(parent, name.c_str(), stored, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "dataset " + name));
  if (size > 0) check_status(H5Dwrite(dset, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  return dset;
}

}  // namespace

void write_matrix(hid_t parent, const std::string& name, const std::vector<double>& row_major, std::size_t rows,
                  std::size_t cols, const std::string& unit) {
  Handle dset =
      write_2d(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, row_major.data(), row_major.size(), rows, cols);
  if (!unit.empty()) write_attr(dset, "unit", unit);
}

void write_index_matrix(hid_t parent, const std::string& name, const std::vector<std::int64_t>& row_major,
                        std::size_t rows, std::size_t cols) {
  write_2d(parent, name, H5T_STD_I64LE, H5T_NATIVE_INT64, row_major.data(), row_major.size(), rows, cols);
}

void close_file(Handle& file, const std::string& path) {
  const herr_t flushed = H5Fflush(file, H5F_SCOPE_GLOBAL);
  const herr_t closed = H5Fclose(file.release());
  if (flushed < 0 || closed < 0) throw std::runtime_error("HDF5: writing " + path + " failed");
}

Handle open_file_write(const std::string& path) {
  return Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "opening " + path + " for writing"));
}

std::vector<double> read_doubles(hid_t parent, const std::string& name) {
  Handle dset(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "opening dataset " + name));
  Handle space(check(H5Dget_space(dset), "dataspace of " + name));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(static_cast<std::size_t>(n > 0 ? n : 0));
  if (!v.empty())
    check_status(H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading " + name);
  return v;
}

}  // namespace toughness::studies::h5
