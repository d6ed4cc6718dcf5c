#pragma once
// Field snapshots for ParaView: one HDF5 file `<stem>_fields.h5` holding, per body,
// the connectivity (once) and per snapshot the current node coordinates, point
// fields (displacement, velocity) and cell fields (von Mises), plus an XDMF 3 file
// `<stem>.xdmf` describing them as a temporal collection of spatial collections (one
// uniform grid per body per time step). ParaView (and VisIt) open the .xdmf as an
// animation ("Xdmf3ReaderS"). The VTU/PVD writer of fe/mesh_io.hpp stays the
// alternative (output.fields.format: vtu).
//
// HDF5 layout:
//   /bodies/<name>/connectivity            (E x n) int64 for one element type (n = 8
//                                           hex, 4 tet), or the XDMF "Mixed" stream
//                                           (type code, nodes..., ...) for hex + tet
//   /bodies/<name>/reference_coordinates   (N x 3) float64
//   /snapshots/<k>/<name>/coordinates      (N x 3) float64, current positions (m)
//   /snapshots/<k>/<name>/<point field>    (N) or (N x c) float64
//   /snapshots/<k>/<name>/<cell field>     (E) or (E x c) float64
//   /times                                  (T) float64 (s), written by close()
// Snapshot groups carry a `time` attribute; the root carries the given attributes.
//
// Files are written under temporary names (.partial) and renamed by close(); the
// XDMF is written by close() (atomically), after the HDF5 file is complete. A writer
// destroyed without close() removes its temporary file unless keep_partial is set.
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "src/io/hdf5_output.hpp"

namespace cosim::fe {
class Model;
}

namespace cosim::app {

struct FieldWriterOptions {
  bool keep_partial = false;  // keep <stem>_fields.h5.partial when destroyed without close()
};

class FieldWriter {
 public:
  using BodyId = int;

  // `dir` must exist; files are dir/<stem>_fields.h5 and dir/<stem>.xdmf.
  FieldWriter(const std::filesystem::path& dir, const std::string& stem, const Attributes& attributes = {},
              FieldWriterOptions options = {});
  ~FieldWriter();
  FieldWriter(const FieldWriter&) = delete;
  FieldWriter& operator=(const FieldWriter&) = delete;

  // Registers a body and writes its connectivity and reference coordinates; before the
  // first snapshot. Names are non-empty without '/'.
  BodyId add_body(const std::string& name, const fe::Mesh& mesh);

  // A snapshot: begin, write each body (any subset, at most once), end.
  void begin_snapshot(double time);
  // Current coordinates (one value per node each) and fields: point fields of 1, 3, 6
  // or 9 values per node, cell fields of 1, 3, 6 or 9 values per element (global
  // element order), component-interleaved as in fe::write_vtu.
  void write_body(BodyId body, std::span<const double> x, std::span<const double> y, std::span<const double> z,
                  const std::map<std::string, std::vector<double>>& point_fields = {},
                  const std::map<std::string, std::vector<double>>& cell_fields = {});
  // The usual set from a model: current coordinates, displacement, velocity (point)
  // and von_mises (cell).
  void write_model(BodyId body, const fe::Model& model);
  void end_snapshot();

  // A restarted run's first snapshots: copies /snapshots/<k> for k < times.size() from
  // `source` (a field file whose snapshots write_model wrote for every body added
  // here) as they are, bit for bit, stopping at the first one that is missing or whose
  // time differs from times[k]. The next snapshot is number times.size() either way,
  // as in the run that was not interrupted. Before the first snapshot; returns the
  // number copied.
  std::size_t copy_snapshots(const std::filesystem::path& source, std::span<const double> times);

  // Writes /times and `final_attributes` on the root (a run's `complete` and
  // `stop_reason`, as the time history's), closes and renames the HDF5 file, and
  // writes the XDMF file.
  void close(const Attributes& final_attributes = {});

  std::size_t snapshots() const;
  const std::filesystem::path& hdf5_path() const;
  const std::filesystem::path& xdmf_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cosim::app
