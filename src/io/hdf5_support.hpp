#pragma once
// Small HDF5 (C API) helpers shared by the io writers and their tests: owned handles,
// error messages, datasets and attributes. The only header besides the io sources
// that includes <hdf5.h>.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "src/io/hdf5_output.hpp"

namespace cosim::app {

// ---- small HDF5 helpers shared by the writers -------------------------------------
namespace h5 {

// An owned hid_t closed with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  // Closes now; returns false if the close failed.
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && closer_) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Turns off HDF5's printing of its error stack (we report errors ourselves).
void silence_errors();
// The innermost message of HDF5's current error stack ("" if none); clears it.
std::string error_message();
// Throws OutputError("<file>: <what> failed: <HDF5 message>") when id < 0.
hid_t check(hid_t id, const std::string& file, const std::string& what);

Handle create_file(const std::filesystem::path& path);  // truncates
// Closes `file` (written under `partial`) and renames it to `path`; on a failed
// close or rename the .partial is removed unless `keep_partial` and HDF5 can still
// open it (a close that failed on a full disk leaves a file whose superblock does not
// cover its objects). Throws OutputError naming `name` and what became of the .partial.
void close_and_publish(Handle& file, const std::filesystem::path& partial, const std::filesystem::path& path,
                       bool keep_partial, const std::string& name);
Handle open_file_read(const std::filesystem::path& path);
// Whether HDF5 can open `file` (read-only). The open runs in a child process: HDF5's
// failure path for a damaged file leaks (and has crashed), and a file that may be
// damaged is exactly what this is asked about.
bool can_open(const std::filesystem::path& file);
// Removes `partial` unless HDF5 can open it; true when it was kept. For the writers'
// keep_partial paths: a kept .partial is readable up to its last flush, or gone.
bool keep_if_readable(const std::filesystem::path& partial);
// Creates the group path ("a/b") below `parent` with intermediate groups; an existing
// group is opened.
Handle require_group(hid_t parent, const std::string& path, const std::string& file);
// A contiguous float64 / int64 dataset of the given shape (1-D or 2-D), written at once.
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data,
                   const std::string& file);
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const std::int64_t* data,
                   const std::string& file);
// Writes (replacing) an attribute: strings as variable-length UTF-8, string lists as
// 1-D arrays of them, numbers as float64 / int64 scalars or 1-D arrays.
void write_attribute(hid_t object, const std::string& name, const AttributeValue& value, const std::string& file);
void write_attributes(hid_t object, const Attributes& attributes, const std::string& file);
// The root attributes every cosim HDF5 file carries: `attributes` and cosim_version.
void write_root_attributes(hid_t file, const Attributes& attributes, const std::string& name);
// Reading back (tests, tools): a string / string-list / number attribute.
std::string read_string_attribute(hid_t object, const std::string& name);
std::vector<std::string> read_string_list_attribute(hid_t object, const std::string& name);
double read_number_attribute(hid_t object, const std::string& name);
// Shape and float64 contents of a dataset.
std::vector<hsize_t> dataset_shape(hid_t file, const std::string& path);
std::vector<double> read_doubles(hid_t file, const std::string& path);
// The time now in ISO 8601 UTC ("2026-12-18T02:19:43Z"): a file's `created` attribute.
std::string utc_now();

}  // namespace h5

}  // namespace cosim::app
