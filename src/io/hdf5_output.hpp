#pragma once
// Time histories in HDF5 (C API): one file per run with
//   /time               (N)      float64, unit s
//   /probes/<name>      (N x k)  float64, attributes `columns` and `units` (k strings)
//   /energies, /contact/<pair>, ...  any other group / name the caller chooses
//   /probes/<name> (M x k) with attribute `time` = "/probe_times/<name>" (M): a series on
//                       its own time axis (a sensor's own rate), written whole at the end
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
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "src/common/error.hpp"
#include "src/run/time_history.hpp"

namespace cosim::app {

struct SceneSpec;

// An HDF5 or file-system failure, naming the file and the operation.
// (The message starts with the file; the context carries no second copy of it.)
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error({}, message) {}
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

class TimeHistoryWriter : public TimeHistorySink {
 public:
  using SeriesId = TimeHistorySink::SeriesId;

  // Creates <path>.partial (replacing a stale one) with /time and the root attributes.
  // The directory must exist. Throws OutputError.
  explicit TimeHistoryWriter(std::filesystem::path path, const Attributes& attributes = {},
                             TimeHistoryOptions options = {});
  ~TimeHistoryWriter() override;
  TimeHistoryWriter(const TimeHistoryWriter&) = delete;
  TimeHistoryWriter& operator=(const TimeHistoryWriter&) = delete;

  // Adds the dataset /<group>/<name> (group "" = the root) with one column per entry;
  // only before the first append. Names are non-empty without '/'; group may be nested
  // ("contact/finger_A"). Throws OutputError on duplicates or bad names.
  SeriesId add_series(const std::string& name, const std::vector<Column>& columns,
                      const std::string& group = "probes") override;
  std::size_t num_series() const;
  std::size_t num_columns(SeriesId id) const;
  std::size_t total_columns() const;  // over all series

  // Staging: the values of series `id` for the next append(time) (kept until changed).
  void set(SeriesId id, std::span<const double> values) override;
  double* row(SeriesId id);  // the staging row itself, num_columns(id) values
  // Appends one sample: time and every series' staged row.
  void append(double time) override;
  // A series on its own time axis (TimeHistorySink), written at once; the paths must be
  // new. Throws OutputError.
  void write_series_with_time(const std::string& name, const std::vector<Column>& columns, const std::string& group,
                              const std::string& time_path, std::span<const double> time,
                              std::span<const double> values) override;
  // Appends one sample from a flat row: all series' columns in the order added.
  void append(double time, std::span<const double> row);

  // Writes the buffered samples and flushes the file to disk.
  void flush();

  // Every sample so far, series by series: what a checkpoint stores of the history
  // (src/io/checkpoint.hpp), and what a restarted run appends before it samples on.
  struct Samples {
    std::vector<double> time;
    std::vector<std::string> paths;           // "/probes/tip", in the order added
    std::vector<std::size_t> columns;         // per series
    std::vector<std::vector<double>> values;  // per series: samples x columns, row-major
  };
  // Flushes, then reads the samples back from the file.
  Samples samples_so_far();
  // Appends `samples` (every series of this writer, with its column count, in any
  // order). Throws OutputError naming a series that is missing or of another width.
  void append_samples(const Samples& samples);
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

}  // namespace cosim::app
