#pragma once
// Where a run's time histories go: named series of columns, one row per sample. The
// run layer writes through this interface only; src/io/hdf5_output.hpp implements it
// with HDF5 (/time, /<group>/<name> datasets), and tests may use an in-memory sink.
#include <span>
#include <string>
#include <vector>

#include "src/model/probes.hpp"  // Column

namespace cosim::app {

class TimeHistorySink {
 public:
  using SeriesId = int;
  virtual ~TimeHistorySink() = default;
  // Adds the series /<group>/<name> (group "" = the root) with one column per entry;
  // only before the first append.
  virtual SeriesId add_series(const std::string& name, const std::vector<Column>& columns,
                              const std::string& group = "probes") = 0;
  // Staging: the values of series `id` for the next append(time) (kept until changed).
  virtual void set(SeriesId id, std::span<const double> values) = 0;
  // Appends one sample: time and every series' staged row.
  virtual void append(double time) = 0;
  // A series on its own time axis, written whole (a sensor with its own rate, at the end
  // of the run): /<group>/<name> (n x columns, row-major `values`) with the attribute
  // `time` naming its time axis `time_path` (n), which is written too.
  virtual void write_series_with_time(const std::string& name, const std::vector<Column>& columns,
                                      const std::string& group, const std::string& time_path,
                                      std::span<const double> time, std::span<const double> values) = 0;
};

}  // namespace cosim::app
