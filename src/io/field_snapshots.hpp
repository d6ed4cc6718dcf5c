#pragma once
// The run's field snapshots (output.fields): every output.fields.every_s, the chosen
// FE bodies' current coordinates, displacement, velocity and von Mises stress, as
//   xdmf  DIR/<stem>_fields.h5 + DIR/<stem>.xdmf (src/io/field_output.hpp), or
//   vtu   DIR/<stem>_fields/<body>_<k>.vtu + DIR/<stem>_<body>.pvd (fe/mesh_io.hpp).
// A run observer (src/run/sampled_observer.hpp): the initial state, the sample times
// and the final state. finish() completes the files; destroyed before, the snapshots
// written so far are removed (unless output.keep_partial keeps the HDF5 .partial).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "src/io/field_output.hpp"
#include "src/run/sampled_observer.hpp"

namespace cosim::app {

// Removes the VTU series directory DIR/<stem>_fields of an earlier run, before a new
// series is written there (old snapshots would otherwise mix with the new ones).
// Returns true when it was stale: no DIR/<stem>_<body>.pvd of `bodies` beside it, as a
// killed run leaves it; the PVD files of `bodies` are removed with it.
bool remove_old_vtu_series(const SceneModel& model, const std::vector<int>& bodies, const std::filesystem::path& dir,
                           const std::string& stem);

// The FE bodies of output.fields.bodies (all when empty), as model indices; throws
// SceneRuntimeError ("output.fields.bodies.K") for a name that is not an FE body.
std::vector<int> field_output_bodies(const SceneModel& model);

class FieldSnapshots : public SampledObserver {
 public:
  FieldSnapshots(const SceneModel& model, std::vector<int> bodies, const std::filesystem::path& dir,
                 const std::string& stem, const Attributes& attributes);
  ~FieldSnapshots() override;
  // Completes the files (PVD / XDMF); call after the run. `final_attributes` (the
  // run's `complete` and `stop_reason`) go on the XDMF's HDF5 file's root.
  void finish(const SceneModel& model, const Attributes& final_attributes = {});

  // Checkpoint state: the sample clock and the times of the snapshots taken.
  void visit_state(state::StateArchive& archive) override;
  // The fields file (xdmf: its HDF5 file; vtu: its directory) of this run: the one a
  // checkpoint names for a restart to take the earlier snapshots from.
  std::filesystem::path source_path() const;
  // After the restore of a restart: puts the snapshots before the checkpoint into this
  // run's output, copied from `source` (the first run's source_path(), or an .h5 that
  // holds them), numbered as the uninterrupted run numbers them. Returns "" or a line
  // saying which snapshots are not there.
  std::string resume_from(const SceneModel& model, const std::filesystem::path& source);

 protected:
  void sample(const SceneModel& model, StopToken& stop) override;

 private:
  class VtuSeries;
  std::vector<int> bodies_;
  std::unique_ptr<FieldWriter> xdmf_;
  std::vector<FieldWriter::BodyId> xdmf_ids_;
  std::unique_ptr<VtuSeries> vtu_;
  std::filesystem::path dir_;
  std::string stem_;
  std::vector<double> times_;  // of the snapshots taken, this run's and the restored ones
};

}  // namespace cosim::app
