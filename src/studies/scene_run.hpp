#pragma once
// One scene run with its output files, as `cosim run` does it (and every command that
// runs a scene preset):
//   * the model is built and the field bodies resolved before any file is created, so
//     a bad scene leaves nothing behind;
//   * time history: DIR/<stem>.h5 (or output.file, relative to DIR) with /time,
//     /probes/<name> and /energies (src/run/probe_recorder.hpp); root attributes: the
//     scene text and overrides, scene_stem, cosim_version, and at the end dt_s (first
//     step), dt_min_s, dt_max_s, steps, wall_s, sim_time_s, energy_error,
//     hourglass_ratio, lift_rest_m;
//   * field snapshots every output.fields.every_s (> 0; src/io/field_snapshots.hpp);
//   * the plots of python/cosim_plots/run.py when output.plots is set;
//   * a progress bar on stderr (terminals only).
// `out` is a directory, or FILE.h5: the time history's own path (its directory takes
// the fields and plots, its stem names them).
#include <filesystem>
#include <string>
#include <vector>

#include "src/common/json.hpp"
#include "src/run/statistics.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

struct SceneRunOptions {
  std::string out = "out";          // directory, or FILE.h5
  std::string stem;                 // names the files when `out` is a directory (e.g. the scene file's stem)
  bool progress = true;             // the progress bar (terminals only)
  std::string out_setting = "out";  // what names `out` in errors (the flag, e.g. "--out")
};

struct SceneRunResult {
  RunStatistics statistics;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
  long elements = 0, nodes = 0;        // over all FE bodies
  std::vector<std::string> fe_bodies;  // FE body names, in model order
  std::filesystem::path dir;           // where fields and plots went
  std::filesystem::path file;          // the time history
};

SceneRunResult run_scene(const SceneSpec& spec, const SceneRunOptions& options);

// The run summary (`cosim run --json`): steps, dt_s, dt_min_s, dt_max_s, sim_time_s,
// wall_s, samples, energy_error, hourglass_ratio, max_penetration_mm, contacts:
// [{name, pair, contact_impulse_Ns, peak_normal_force_N, in_contact_at_end}],
// contact_impulse_Ns {name: N s}, max_von_mises_MPa {body: MPa},
// hourglass_ratio_by_body, lift_* and release_time_s when the scene asks for them,
// out, file. `scene` names the scene file.
Json scene_run_summary(const SceneSpec& spec, const SceneRunResult& result, const std::string& scene);

}  // namespace cosim::app
