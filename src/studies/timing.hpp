#pragma once
// The cost of the paper's finger models (Table 5) measured through the real solver,
// and sweeps that confirm the stable step's dependence on element size and material,
// dt = a Le_min / c_d (paper Table 1, solid elements at rest: Q = 0) (`cosim timing`).
//
// Models: for each one the scene is loaded with the body's mesh.finger.model replaced
// (the override fe_bodies.N.mesh.finger.model=SM-B; the parser resolves that model's
// mesh recipe, element type and tet formulation) and built by SceneRuntime, exactly as
// `cosim run` builds it. Reported per model: element type, mean edge length and mean /
// smallest Table 1 characteristic length Le, nodes, elements, the solver's first
// stable step dt (CoSimulation::next_time_step: Table 1 per element, a = dt_scale,
// times the global-estimate stability factor), the Table 1 step a min Le / c_d
// computed here from the mesh at rest (Q = 0) and in slight compression (Q = C1 c: an
// initial velocity field that compresses the smallest element gives this one), steps
// to sim_time (ceil(T / dt)), step ratio to SM-A (or to the first model when SM-A is
// not listed), wall time per step (median of `repeats` timings of `measure_steps` real
// co-simulation steps, after a warm-up), the extrapolated wall time to T and its ratio
// to SM-A's.
//
// Sweeps: each value is applied through scene overrides and the scene rebuilt; the
// solver's dt is read as above. E, rho, nu set the body's material; scale multiplies
// every length of a generated mesh (finger length, semi-axes, taper and rib sizes; box
// lengths and origin; ellipsoid semi-axes) with its divisions held, so that every
// element is scaled and Le_min by exactly the factor; refine multiplies the divisions.
// Reported: Le_min, c_d, dt, dt / dt(first value), the Table 1 prediction of that ratio
// (Le_min / c_d relative to the first value) and dt c_d / Le_min (constant when dt is
// proportional to Le / c_d).
//
// Wall times are measurements on whatever else the machine runs: medians. Errors are
// InvalidStudyInput naming the options field ("models", "sweep", "measure_steps").
#include <functional>
#include <string>
#include <vector>

#include "fe/mesh.hpp"

namespace cosim::app {

struct TimingOptions {
  std::string scene;                   // scene file
  std::vector<std::string> overrides;  // in --set syntax
  std::string body;                    // the FE body ("" = the only one)
  double sim_time = 0.2;               // simulated time the steps and wall are extrapolated to (s)
  int measure_steps = 200;             // steps per timed repeat
  int repeats = 5;                     // timed repeats (the median is reported)
};

// Table 1 lengths of a mesh at the reference coordinates: hex Le = V / largest face
// area, tet Le = smallest altitude (fe/stable_time_step.hpp).
struct MeshLengths {
  double mean_edge = 0.0;  // mean element edge length (m), each element's edges counted
  double mean_le = 0.0;    // mean Table 1 characteristic length (m)
  double min_le = 0.0;     // smallest Le (m)
  double dt_table1 = 0.0;  // a min_e Le_e / c_d(e) (s), at rest (Q = 0)
  // The same in slight compression (tr D < 0 but ~0): Q = C1 c, so
  // dt = a Le / (c (C1 + sqrt(1 + C1^2))) (Table 1 with the linear bulk viscosity term).
  double dt_table1_compressed = 0.0;
  double wave_speed = 0.0;  // c_d of the element with the smallest step (m/s)
};

// One row of the paper's Table 5 (4.5-in finger, E = 6.1 MPa, nu = 0.49, rho = 1000
// kg/m^3, 0.2 s problem); nullptr for a model the paper does not list.
struct PaperTable5Row {
  const char* model;
  const char* element;
  double avg_length_mm;
  long nodes, elements;
  double dt_us;
  long steps;
  double step_ratio;
};
const PaperTable5Row* paper_table5_row(const std::string& model);

// ---- models --------------------------------------------------------------------------

struct ModelTiming {
  std::string model, element_type;
  MeshLengths lengths;
  fe::Index nodes = 0, elements = 0;
  double dt = 0.0, stability_factor = 1.0;
  long steps = 0;
  double step_ratio = 0.0;
  std::vector<double> per_step_s;  // one per repeat
  double wall_per_step = 0.0, ns_per_element_step = 0.0, wall = 0.0, wall_ratio = 0.0;
};
struct ModelTimingResult {
  std::string body;  // the timed FE body's name
  int threads = 1;   // simulation.threads of the scene
  double sim_time = 0.0;
  int measure_steps = 0, repeats = 0;
  std::vector<ModelTiming> models;
  std::size_t reference = 0;  // index of the model the ratios refer to
};
// `models`: finger model names (DM, SM-A, SM-B, SM-C); `on_model` is called before each
// model is timed.
ModelTimingResult time_finger_models(const TimingOptions& options, const std::vector<std::string>& models,
                                     const std::function<void(const std::string&)>& on_model = {});
// timing.csv and timing.md, and the note under the markdown table.
std::string timing_csv(const ModelTimingResult& result);
std::string timing_markdown(const ModelTimingResult& result);
std::string timing_note(const ModelTimingResult& result);

// ---- sweeps --------------------------------------------------------------------------

struct TimingSweep {
  std::string key;  // E, rho, nu, scale, refine
  std::vector<double> values;
};
struct SweepRow {
  double value = 0.0;
  MeshLengths lengths;
  fe::Index elements = 0;
  double dt = 0.0, stability_factor = 1.0, dt_ratio = 0.0, predicted_ratio = 0.0, dt_c_over_le = 0.0;
};
struct SweepResult {
  std::string body, key;
  std::vector<SweepRow> rows;
};
extern const char* const kTimingSweepSyntax;
SweepResult run_timing_sweep(const TimingOptions& options, const TimingSweep& sweep);
// sweep_<key>.csv and .md.
std::string sweep_csv(const SweepResult& result);
std::string sweep_markdown(const SweepResult& result);

}  // namespace cosim::app
