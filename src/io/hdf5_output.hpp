#pragma once
// Time histories in HDF5 (C API): one file per run with
//   /time               (N)      float64, unit s
//   /probes/<name>      (N x k)  float64, attributes `columns` and `units` (k strings)
//   /energies, /contact/<pair>, ...  any other group / name the caller chooses
// all chunked and extendible along the first axis, so the file grows sample by
// sample. Root attributes: whatever the caller gives (scene text, overrides: see
// scene_attributes()), `cosim_version` and `created` (UTC); close() adds `samples`
// and any final attributes (steps, dt, wall time...).
//
// Crash safety: the file is written under `<path>.partial` and renamed to `path` by
// close(). Buffered samples are written a chunk at a time and the file is flushed
// (H5Fflush) every `flush_interval_s` of wall time, so a run that dies still leaves
// readable data in the .partial file. A writer destroyed without close() (a run that
// threw) removes its .partial file unless `keep_partial` is set. Construct the writer
// only after the scene is validated: a run that fails validation creates no file.
//
// append() copies one row into the chunk buffer: no allocation, no HDF5 call except
// when a chunk is full or a flush is due.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace cosim::app {

struct SceneSpec;

// An HDF5 or file-system failure, naming the file and the operation.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Column {
  std::string name;  // "ux"
  std::string unit;  // "m"
};

using AttributeValue = std::variant<std::string, double, std::int64_t, std::vector<std::string>, std::vector<double>>;
using Attributes = std::vector<std::pair<std::string, AttributeValue>>;

// Root attributes describing a run's scene: scene_file, scene_text (the file as
// read), overrides (the --set arguments), scene_description.
Attributes scene_attributes(const SceneSpec& spec);

struct TimeHistoryOptions {
  std::size_t chunk_rows = 1024;  // samples per chunk and per write, >= 1
  double flush_interval_s = 2.0;  // wall-clock seconds between flushes; 0 = flush at every chunk
  bool keep_partial = false;      // keep <path>.partial when destroyed without close()
};

class TimeHistoryWriter {
 public:
  using SeriesId = int;

  // Creates <path>.partial (replacing a stale one) with /time and the root attributes.
  // The directory must exist. Throws OutputError.
  explicit TimeHistoryWriter(std::filesystem::path path, const Attributes& attributes = {},
                             TimeHistoryOptions options = {});
  ~TimeHistoryWriter();
  TimeHistoryWriter(const TimeHistoryWriter&) = delete;
  TimeHistoryWriter& operator=(const TimeHistoryWriter&) = delete;

  // Adds the dataset /<group>/<name> (group "" = the root) with one column per entry;
  // only before the first append. Names are non-empty without '/'; group may be nested
  // ("contact/finger_A"). Throws OutputError on duplicates or bad names.
  SeriesId add_series(const std::string& name, const std::vector<Column>& columns, const std::string& group = "probes");
  std::size_t num_series() const;
  std::size_t num_columns(SeriesId id) const;
  std::size_t total_columns() const;  // over all series

  // Staging: the values of series `id` for the next append(time) (kept until changed).
  void set(SeriesId id, std::span<const double> values);
  double* row(SeriesId id);  // the staging row itself, num_columns(id) values
  // Appends one sample: time and every series' staged row.
  void append(double time);
  // Appends one sample from a flat row: all series' columns in the order added.
  void append(double time, std::span<const double> row);

  // Writes the buffered samples and flushes the file to disk.
  void flush();
  // Writes what is buffered, `samples` and `final_attributes` on the root, closes the
  // file and renames it to path(). The writer is closed afterwards (further calls throw).
  void close(const Attributes& final_attributes = {});

  std::size_t samples() const;  // appended so far
  bool is_open() const;
  const std::filesystem::path& path() const;
  const std::filesystem::path& partial_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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
Handle open_file_read(const std::filesystem::path& path);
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
// Reading back (tests, tools): a string / string-list / number attribute.
std::string read_string_attribute(hid_t object, const std::string& name);
std::vector<std::string> read_string_list_attribute(hid_t object, const std::string& name);
double read_number_attribute(hid_t object, const std::string& name);
// Shape and float64 contents of a dataset.
std::vector<hsize_t> dataset_shape(hid_t file, const std::string& path);
std::vector<double> read_doubles(hid_t file, const std::string& path);

}  // namespace h5

}  // namespace cosim::app
