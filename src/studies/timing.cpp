#include "src/studies/timing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "fe/error.hpp"
#include "fe/stable_time_step.hpp"
#include "src/common/text.hpp"
#include "src/model/finger_models.hpp"
#include "src/model/scene_body.hpp"
#include "src/run/scene_runtime.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {

const char* const kTimingSweepSyntax =
    "expected KEY=v1,v2,... with KEY one of E, rho, nu, scale, refine and at least two values";

namespace {

using fe::Index;
using fe::InvalidParameter;

std::string num(double v, int digits = 6) { return format_number(v, digits); }

// Exact text of a double for a scene override value (round-trips).
std::string exact(double v) { return format_number(v, 17); }

// Table 5 (4.5-in finger, E = 6.1 MPa, nu = 0.49, rho = 1000 kg/m^3, 0.2 s problem).
constexpr PaperTable5Row kPaperTable5[] = {
    {"DM", "tet", 2.8, 36782, 23147, 0.22, 909091, 18.36},
    {"SM-A", "hex", 4.0, 1080, 725, 4.04, 49505, 1.0},
    {"SM-B", "hex", 2.0, 5900, 4698, 1.43, 139860, 2.83},
    {"SM-C", "tet", 4.0, 7481, 4682, 1.26, 158730, 3.21},
};

// Table 1 lengths of every element at the reference coordinates: hex Le = V / largest
// face area, tet Le = smallest altitude (fe/stable_time_step.hpp).
MeshLengths mesh_lengths(const fe::Model& model, double dt_scale, const fe::BulkViscosity& bulk) {
  constexpr int kHexEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  constexpr int kTetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const fe::Mesh& mesh = model.mesh();
  MeshLengths out;
  double edge_sum = 0.0, le_sum = 0.0, best_step = 0.0;
  long edges = 0, elements = 0;
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    const fe::ElementBlock& block = mesh.blocks[b];
    const fe::MaterialParameters& m = model.block_settings()[b].material;
    const double c =
        fe::dilatational_wave_speed(m.small_strain_youngs_modulus(), m.density, m.small_strain_poisson_ratio());
    const bool hex = block.type == fe::ElementType::Hex8;
    for (Index e = 0; e < block.num_elements(); ++e) {
      double p[8][3];
      fe::element_coordinates(mesh, block, e, p);
      const double le = hex ? fe::hex_characteristic_length(p) : fe::tet_characteristic_length(p);
      auto edge = [&](int i, int j) { return std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1], p[i][2] - p[j][2]); };
      if (hex)
        for (const auto& ed : kHexEdges) edge_sum += edge(ed[0], ed[1]), ++edges;
      else
        for (const auto& ed : kTetEdges) edge_sum += edge(ed[0], ed[1]), ++edges;
      le_sum += le;
      const double step = le / c;  // Table 1 at rest: Le / (Q + sqrt(Q^2 + c^2)), Q = 0
      if (elements == 0 || step < best_step) {
        best_step = step;
        out.wave_speed = c;
      }
      out.min_le = elements == 0 ? le : std::min(out.min_le, le);
      ++elements;
    }
  }
  out.mean_edge = edge_sum / static_cast<double>(edges);
  out.mean_le = le_sum / static_cast<double>(elements);
  out.dt_table1 = dt_scale * best_step;
  out.dt_table1_compressed = out.dt_table1 / (bulk.linear + std::sqrt(1.0 + bulk.linear * bulk.linear));
  return out;
}

std::string element_type_of(const fe::Model& model) {
  bool hex = false, tet = false;
  for (const fe::ElementBlock& b : model.mesh().blocks) (b.type == fe::ElementType::Hex8 ? hex : tet) = true;
  if (hex && tet) return "mixed";
  if (hex) return "hex8";
  return std::string("tet4 ") + fe::to_string(model.block_settings().front().tet_formulation);
}

std::string body_key(int index, const std::string& rest) { return "fe_bodies." + std::to_string(index) + "." + rest; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The scene with the options' overrides and `extra`, and the index of the body timed.
SceneSpec load_with(const TimingOptions& o, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = o.overrides;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scene(o.scene, overrides);
}

void check_options(const TimingOptions& o) {
  if (!(o.sim_time > 0.0) || !std::isfinite(o.sim_time))
    throw InvalidStudyInput("sim_time", "must be a finite time > 0 s, got " + num(o.sim_time));
  if (o.measure_steps < 1)
    throw InvalidStudyInput("measure_steps", "must be >= 1, got " + std::to_string(o.measure_steps));
  if (o.repeats < 1) throw InvalidStudyInput("repeats", "must be >= 1, got " + std::to_string(o.repeats));
}

int select_body(const SceneSpec& spec, const TimingOptions& o) {
  try {
    return select_fe_body(spec, o.body, o.scene, "body");
  } catch (const InvalidParameter& e) {
    throw_as_input(e, "body");
  }
}

ModelTiming time_model(const TimingOptions& o, int body, const std::string& model) {
  const SceneSpec spec = load_with(o, {body_key(body, "mesh.finger.model=" + model)});
  SceneRuntime runtime(spec);
  coupling::CoSimulation& sim = runtime.simulation();
  const fe::Model& fe_model = runtime.fe_model(body);

  ModelTiming t;
  t.model = model;
  t.element_type = element_type_of(fe_model);
  t.lengths = mesh_lengths(fe_model, spec.simulation.dt_scale, spec.simulation.bulk_viscosity);
  t.nodes = fe_model.num_nodes();
  t.elements = fe_model.num_elements();
  t.dt = sim.next_time_step();
  t.stability_factor = fe_model.stability_factor();
  t.steps = static_cast<long>(std::ceil(o.sim_time / t.dt * (1.0 - 1e-12)));

  // Warm-up (caches, first-step set-up), then the timed repeats.
  const int warm_up = std::max(5, o.measure_steps / 10);
  for (int k = 0; k < warm_up; ++k) sim.step();
  for (int r = 0; r < o.repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < o.measure_steps; ++k) sim.step();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    t.per_step_s.push_back(s / o.measure_steps);
  }
  t.wall_per_step = median(t.per_step_s);
  t.ns_per_element_step = 1e9 * t.wall_per_step / static_cast<double>(t.elements);
  t.wall = t.wall_per_step * static_cast<double>(t.steps);
  return t;
}

void check_sweep(const TimingSweep& s) {
  if (s.key != "E" && s.key != "rho" && s.key != "nu" && s.key != "scale" && s.key != "refine")
    throw InvalidStudyInput("sweep", "unknown parameter '" + s.key + "' (" + kTimingSweepSyntax + ")");
  for (double v : s.values) {
    const bool ok = s.key == "nu"       ? v > -1.0 && v < 0.5
                    : s.key == "refine" ? v >= 1.0 && v == std::floor(v) && v <= 16.0
                                        : v > 0.0;
    if (!ok)
      throw InvalidStudyInput("sweep", s.key + " = " + format_number(v) + " is out of range (" +
                                           (s.key == "nu"       ? "-1 < nu < 0.5"
                                            : s.key == "refine" ? "a whole number 1..16"
                                                                : "> 0") +
                                           ")");
  }
  if (s.values.size() < 2)
    throw InvalidStudyInput("sweep", "one value given (" + std::string(kTimingSweepSyntax) + ")");
}

// The scene overrides that apply one sweep value to body `b` (resolved spec `body`).
std::vector<std::string> sweep_overrides(const TimingSweep& s, double v, int b, const FeBodySpec& body) {
  if (s.key == "E") return {body_key(b, "material.E=" + exact(v))};
  if (s.key == "rho") return {body_key(b, "material.rho=" + exact(v))};
  if (s.key == "nu") return {body_key(b, "material.nu=" + exact(v))};
  const bool scale = s.key == "scale";
  const int k = static_cast<int>(v);
  std::vector<std::string> out;
  switch (body.mesh.kind) {
    case MeshSourceSpec::Kind::Finger: {
      const FingerRecipe f = effective_finger(body.mesh.finger);
      const std::string p = "mesh.finger.";
      if (scale) {
        for (const auto& [key, value] :
             {std::pair{"length_m", f.length_m}, std::pair{"semi_axis_y_m", f.semi_axis_y_m},
              std::pair{"semi_axis_z_m", f.semi_axis_z_m}, std::pair{"root_taper_length_m", f.root_taper_length_m},
              std::pair{"rib_height_m", f.rib_height_m}, std::pair{"rib_width_m", f.rib_width_m}})
          out.push_back(body_key(b, p + key + "=" + exact(value * v)));
        out.push_back(body_key(b, p + "divisions_section=" + std::to_string(f.divisions_section)));
        out.push_back(body_key(b, p + "divisions_length=" + std::to_string(f.divisions_length)));
      } else {
        out.push_back(body_key(b, p + "divisions_section=" + std::to_string(f.divisions_section * k)));
        out.push_back(body_key(b, p + "divisions_length=" + std::to_string(f.divisions_length * k)));
        if (f.rib_width_m > 0.0) out.push_back(body_key(b, p + "rib_width_m=" + exact(f.rib_width_m)));
      }
      return out;
    }
    case MeshSourceSpec::Kind::Box:
      for (int c = 0; c < 3; ++c) {
        const std::string i = std::to_string(c);
        if (scale) {
          out.push_back(body_key(b, "mesh.box.lengths_m." + i + "=" + exact(body.mesh.box.lengths_m[c] * v)));
          out.push_back(body_key(b, "mesh.box.origin_m." + i + "=" + exact(body.mesh.box.origin_m[c] * v)));
        } else {
          out.push_back(body_key(b, "mesh.box.divisions." + i + "=" + std::to_string(body.mesh.box.divisions[c] * k)));
        }
      }
      return out;
    case MeshSourceSpec::Kind::Ellipsoid:
      if (!scale) return {body_key(b, "mesh.ellipsoid.divisions=" + std::to_string(body.mesh.ellipsoid.divisions * k))};
      for (int c = 0; c < 3; ++c)
        out.push_back(body_key(b, "mesh.ellipsoid.semi_axes_m." + std::to_string(c) + "=" +
                                      exact(body.mesh.ellipsoid.semi_axes_m[c] * v)));
      return out;
    case MeshSourceSpec::Kind::File: break;
  }
  throw InvalidStudyInput(
      "sweep", s.key + " sweeps need a generated mesh (finger, box, ellipsoid); '" + body.name + "' reads a mesh file");
}

}  // namespace

const PaperTable5Row* paper_table5_row(const std::string& model) {
  for (const PaperTable5Row& r : kPaperTable5)
    if (model == r.model) return &r;
  return nullptr;
}

ModelTimingResult time_finger_models(const TimingOptions& o, const std::vector<std::string>& names,
                                     const std::function<void(const std::string&)>& on_model) {
  check_options(o);
  std::vector<std::string> models;
  for (const std::string& name : names) {
    try {
      models.emplace_back(to_string(parse_finger_model(trim(name))));
    } catch (const fe::Error&) {
      throw InvalidStudyInput("models", "unknown finger model '" + trim(name) + "' in '" + join(names, ",") +
                                            "' (expected a comma-separated list of DM, SM-A, SM-B, SM-C)");
    }
  }
  const SceneSpec base = load_scene(o.scene, o.overrides);
  const int body = select_body(base, o);
  const FeBodySpec& b = base.fe_bodies[static_cast<std::size_t>(body)];
  if (b.mesh.kind != MeshSourceSpec::Kind::Finger)
    throw InvalidStudyInput("body",
                            "'" + b.name + "' is not a generated finger (mesh.finger); timing models needs one");
  ModelTimingResult result;
  result.body = b.name;
  result.threads = base.simulation.threads;
  result.sim_time = o.sim_time;
  result.measure_steps = o.measure_steps;
  result.repeats = o.repeats;
  for (const std::string& m : models) {
    if (on_model) on_model(m);
    result.models.push_back(time_model(o, body, m));
  }
  std::vector<ModelTiming>& rows = result.models;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].model == "SM-A") result.reference = k;
  const ModelTiming& ref = rows[result.reference];
  const long ref_steps = ref.steps;
  const double ref_wall = ref.wall;
  for (ModelTiming& t : rows) {
    t.step_ratio = static_cast<double>(t.steps) / static_cast<double>(ref_steps);
    t.wall_ratio = t.wall / ref_wall;
  }
  return result;
}

std::string timing_csv(const ModelTimingResult& result) {
  std::string csv =
      "model,element_type,mean_edge_mm,mean_Le_mm,min_Le_mm,nodes,elements,dt_us,dt_table1_us,dt_table1_compressed_us,"
      "stability_factor,"
      "steps,step_ratio,wall_per_step_ms,ns_per_element_step,wall_s,wall_ratio,paper_avg_length_mm,paper_nodes,"
      "paper_elements,paper_dt_us,paper_steps,paper_step_ratio\n";
  for (const ModelTiming& t : result.models) {
    const PaperTable5Row* p = paper_table5_row(t.model);
    csv += t.model + "," + t.element_type + "," + num(t.lengths.mean_edge * 1e3) + "," + num(t.lengths.mean_le * 1e3) +
           "," + num(t.lengths.min_le * 1e3) + "," + std::to_string(t.nodes) + "," + std::to_string(t.elements) + "," +
           num(t.dt * 1e6) + "," + num(t.lengths.dt_table1 * 1e6) + "," + num(t.lengths.dt_table1_compressed * 1e6) +
           "," + num(t.stability_factor) + "," + std::to_string(t.steps) + "," + num(t.step_ratio) + "," +
           num(t.wall_per_step * 1e3) + "," + num(t.ns_per_element_step) + "," + num(t.wall) + "," + num(t.wall_ratio) +
           "," +
           (p ? num(p->avg_length_mm) + "," + std::to_string(p->nodes) + "," + std::to_string(p->elements) + "," +
                    num(p->dt_us) + "," + std::to_string(p->steps) + "," + num(p->step_ratio)
              : std::string(",,,,,")) +
           "\n";
  }
  return csv;
}

std::string timing_markdown(const ModelTimingResult& result) {
  std::string md = "| model | element | mean edge / min Le (mm) | nodes / elements | dt (us) | steps to " +
                   num(result.sim_time) + " s | step ratio | wall per step (ms) | ns per element-step | wall to " +
                   num(result.sim_time) +
                   " s (s) | wall ratio | paper: length, nodes / elements, dt (us), step ratio |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ModelTiming& t : result.models) {
    const PaperTable5Row* p = paper_table5_row(t.model);
    md += "| " + t.model + " | " + t.element_type + " | " + num(t.lengths.mean_edge * 1e3, 3) + " / " +
          num(t.lengths.min_le * 1e3, 3) + " | " + std::to_string(t.nodes) + " / " + std::to_string(t.elements) +
          " | " + num(t.dt * 1e6, 3) + " | " + std::to_string(t.steps) + " | " + num(t.step_ratio, 3) + " | " +
          num(t.wall_per_step * 1e3, 3) + " | " + num(t.ns_per_element_step, 3) + " | " + num(t.wall, 3) + " | " +
          num(t.wall_ratio, 3) + " | " +
          (p ? num(p->avg_length_mm, 2) + " mm, " + std::to_string(p->nodes) + " / " + std::to_string(p->elements) +
                   ", " + num(p->dt_us, 3) + ", " + num(p->step_ratio, 4)
             : std::string("-")) +
          " |\n";
  }
  return md;
}

std::string timing_note(const ModelTimingResult& result) {
  char note[200];
  std::snprintf(note, sizeof note,
                "(wall: median of %d x %d co-simulation steps, %d thread(s); ratios relative to %s)\n", result.repeats,
                result.measure_steps, result.threads, result.models[result.reference].model.c_str());
  return note;
}

SweepResult run_timing_sweep(const TimingOptions& o, const TimingSweep& s) {
  check_options(o);
  check_sweep(s);
  const SceneSpec base = load_scene(o.scene, o.overrides);
  const int body = select_body(base, o);
  const FeBodySpec& b = base.fe_bodies[static_cast<std::size_t>(body)];
  SweepResult result;
  result.body = b.name;
  result.key = s.key;
  std::vector<SweepRow>& rows = result.rows;
  for (double v : s.values) {
    // A value in range can still make a body that does not build (scale = 1e-300:
    // elements of zero volume): an error of the sweep value, named as such.
    std::unique_ptr<SceneRuntime> built;
    SceneSpec spec;
    try {
      spec = load_with(o, sweep_overrides(s, v, body, b));
      built = std::make_unique<SceneRuntime>(spec);
    } catch (const Error& e) {
      throw InvalidStudyInput("sweep", s.key + " = " + format_number(v) + ": " + e.what());
    }
    SceneRuntime& runtime = *built;
    const fe::Model& model = runtime.fe_model(body);
    SweepRow r;
    r.value = v;
    r.lengths = mesh_lengths(model, spec.simulation.dt_scale, spec.simulation.bulk_viscosity);
    r.elements = model.num_elements();
    r.dt = runtime.simulation().next_time_step();
    r.stability_factor = model.stability_factor();
    r.dt_c_over_le = r.dt * r.lengths.wave_speed / r.lengths.min_le;
    rows.push_back(r);
  }
  const SweepRow ref = rows.front();
  for (SweepRow& r : rows) {
    r.dt_ratio = r.dt / ref.dt;
    // Table 1 at rest: dt proportional to Le_min / c_d.
    r.predicted_ratio = (r.lengths.min_le / ref.lengths.min_le) * (ref.lengths.wave_speed / r.lengths.wave_speed);
  }
  return result;
}

std::string sweep_csv(const SweepResult& result) {
  std::string csv = result.key +
                    ",elements,min_Le_mm,mean_Le_mm,c_d_m_s,dt_us,stability_factor,dt_ratio,"
                    "predicted_ratio,dt_c_over_Le\n";
  for (const SweepRow& r : result.rows)
    csv += num(r.value, 10) + "," + std::to_string(r.elements) + "," + num(r.lengths.min_le * 1e3, 10) + "," +
           num(r.lengths.mean_le * 1e3, 10) + "," + num(r.lengths.wave_speed, 10) + "," + num(r.dt * 1e6, 10) + "," +
           num(r.stability_factor, 10) + "," + num(r.dt_ratio, 10) + "," + num(r.predicted_ratio, 10) + "," +
           num(r.dt_c_over_le, 10) + "\n";
  return csv;
}

std::string sweep_markdown(const SweepResult& result) {
  std::string md = "| " + result.key + " | elements | min Le (mm) | c_d (m/s) | dt (us) | stability factor | dt / dt(" +
                   num(result.rows.front().value) +
                   ") | Table 1: (Le/c_d) ratio | dt c_d / Le_min |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepRow& r : result.rows)
    md += "| " + num(r.value) + " | " + std::to_string(r.elements) + " | " + num(r.lengths.min_le * 1e3, 4) + " | " +
          num(r.lengths.wave_speed, 4) + " | " + num(r.dt * 1e6, 4) + " | " + num(r.stability_factor, 4) + " | " +
          num(r.dt_ratio, 6) + " | " + num(r.predicted_ratio, 6) + " | " + num(r.dt_c_over_le, 6) + " |\n";
  return md;
}

}  // namespace cosim::app
