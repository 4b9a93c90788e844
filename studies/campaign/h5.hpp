#pragma once
// A thin RAII layer over the HDF5 C API: just what the result store needs.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace toughness::studies::h5 {

/// Owns an hid_t and closes it with the right H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Gives up ownership: the caller closes the id.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Throws std::runtime_error naming `what` when id < 0.
hid_t check(hid_t id, const std::string& what);
void check_status(herr_t status, const std::string& what);

Handle create_file(const std::string& path);     ///< truncates
Handle open_file_read(const std::string& path);  ///< throws if it is not a readable HDF5 file
/// Opens read-only, or returns an invalid handle (no exception, no HDF5 error print) when unreadable.
Handle try_open_file_read(const std::string& path);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& name);
/// The names of a group's members, in name order.
std::vector<std::string> member_names(hid_t group);

void write_attr(hid_t obj, const std::string& name, const std::string& value);
void write_attr(hid_t obj, const std::string& name, double value);
void write_attr(hid_t obj, const std::string& name, long long value);
std::optional<std::string> read_attr_string(hid_t obj, const std::string& name);
std::optional<double> read_attr_double(hid_t obj, const std::string& name);

/// 1-D double dataset with a "unit" attribute (omitted when unit is empty).
void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& v, const std::string& unit);
std::vector<double> read_doubles(hid_t parent, const std::string& name);
/// 2-D double dataset (rows x cols, row-major data) with a "unit" attribute.
void write_matrix(hid_t parent, const std::string& name, const std::vector<double>& row_major, std::size_t rows,
                  std::size_t cols, const std::string& unit);
/// 2-D 64-bit integer dataset (rows x cols, row-major data): cell connectivity.
void write_index_matrix(hid_t parent, const std::string& name, const std::vector<std::int64_t>& row_major,
                        std::size_t rows, std::size_t cols);
/// Flushes and closes a file, checking both: HDF5 may write a file's data only here, so a full disk can
/// first show at the close. Throws std::runtime_error naming `path`. Close every object in it first.
void close_file(Handle& file, const std::string& path);
/// Opens an existing file read-write.
Handle open_file_write(const std::string& path);

/// Silences HDF5's automatic error printing for the life of the object (errors become return codes).
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace toughness::studies::h5
