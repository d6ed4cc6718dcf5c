// `cosim timing`: the cost of the paper's finger models (Table 5) measured through the
// real solver, and sweeps that confirm the stable step's dependence on element size and
// material, dt = a Le_min / c_d (paper Table 1, solid elements at rest: Q = 0).
//
//   cosim timing --scene S [--set k=v ...] [--body NAME] [--models DM,SM-A,SM-B,SM-C]
//                [--sim-time 0.2] [--measure-steps 200] [--repeats 5] [--json] [--out DIR]
//   cosim timing --scene S ... --sweep E=3e6,6.1e6,12.2e6 | rho=... | nu=... |
//                scale=0.5,1,2 | refine=1,2 [--json] [--out DIR]
//
// Models: for each one the scene is loaded with the body's mesh.finger.model replaced
// (`--set fe_bodies.N.mesh.finger.model=SM-B`; the parser resolves that model's mesh
// recipe, element type and tet formulation) and built by SceneRuntime, exactly as
// `cosim run` builds it. Reported per model: element type, mean edge length and mean /
// smallest Table 1 characteristic length Le, nodes, elements, the solver's first
// stable step dt (CoSimulation::next_time_step: Table 1 per element, a = dt_scale,
// times the global-estimate stability factor), the Table 1 step a min Le / c_d
// computed here from the mesh at rest (Q = 0) and in slight compression (Q = C1 c:
// an initial velocity field that compresses the smallest element gives this one), steps to --sim-time (ceil(T / dt)), step ratio to SM-A
// (or to the first model when SM-A is not listed), wall time per step (median of
// --repeats timings of --measure-steps real co-simulation steps, after a warm-up),
// the extrapolated wall time to T and its ratio to SM-A's.
//
// Sweeps: each value is applied through --set overrides and the scene rebuilt; the
// solver's dt is read as above. E, rho, nu set the body's material; scale multiplies
// every length of a generated mesh (finger length, semi-axes, taper and rib sizes; box
// lengths and origin; ellipsoid semi-axes) with its divisions held, so that every
// element is scaled and Le_min by exactly the factor; refine multiplies the divisions.
// Reported: Le_min, c_d, dt, dt / dt(first value), the Table 1 prediction of that ratio
// (Le_min / c_d relative to the first value) and dt c_d / Le_min (constant when dt is
// proportional to Le / c_d).
//
// Files (--out DIR): timing.csv, timing.md, timing.png, or sweep_<key>.csv / .md / .png
// (tools/plot_timing.py; the plot is skipped with a note when matplotlib is missing).
// Wall times are measurements on whatever else the machine runs: medians, and nothing
// in the tests depends on them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fe/error.hpp"
#include "fe/stable_time_step.hpp"
#include "src/cli/commands.hpp"
#include "src/model/finger_models.hpp"
#include "src/common/json.hpp"
#include "src/io/output_files.hpp"
#include "src/model/scene_body.hpp"
#include "src/scene/parser.hpp"
#include "src/model/scene_runtime.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::Index;
using fe::InvalidParameter;

std::string num(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Exact text of a double for a --set value (round-trips).
std::string exact(double v) { return num(v, 17); }

struct Options {
  std::string scene, body, models = "DM,SM-A,SM-B,SM-C", sweep, out;
  std::vector<std::string> overrides;
  double sim_time = 0.2;
  int measure_steps = 200, repeats = 5;
  bool json = false;
  CLI::Option *models_opt = nullptr, *sweep_opt = nullptr, *out_opt = nullptr;
};

// ---------------------------------------------------------------- the paper's Table 5

struct PaperRow {
  const char* model;
  const char* element;
  double avg_length_mm;
  long nodes, elements;
  double dt_us;
  long steps;
  double step_ratio;
};
// Table 5 (4.5-in finger, E = 6.1 MPa, nu = 0.49, rho = 1000 kg/m^3, 0.2 s problem).
constexpr PaperRow kPaperTable5[] = {
    {"DM", "tet", 2.8, 36782, 23147, 0.22, 909091, 18.36},
    {"SM-A", "hex", 4.0, 1080, 725, 4.04, 49505, 1.0},
    {"SM-B", "hex", 2.0, 5900, 4698, 1.43, 139860, 2.83},
    {"SM-C", "tet", 4.0, 7481, 4682, 1.26, 158730, 3.21},
};
const PaperRow* paper_row(const std::string& model) {
  for (const PaperRow& r : kPaperTable5)
    if (model == r.model) return &r;
  return nullptr;
}

// ---------------------------------------------------------------- mesh measures

struct MeshLengths {
  double mean_edge = 0.0;  // mean element edge length (m), each element's edges counted
  double mean_le = 0.0;    // mean Table 1 characteristic length (m)
  double min_le = 0.0;     // smallest Le (m)
  double dt_table1 = 0.0;  // a min_e Le_e / c_d(e) (s), at rest (Q = 0)
  // The same in slight compression (tr D < 0 but ~0): Q = C1 c, so
  // dt = a Le / (c (C1 + sqrt(1 + C1^2))) (Table 1 with the linear bulk viscosity term).
  double dt_table1_compressed = 0.0;
  double wave_speed = 0.0; // c_d of the element with the smallest step (m/s)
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
    const double c = fe::dilatational_wave_speed(m.youngs_modulus, m.density, m.poisson_ratio);
    const bool hex = block.type == fe::ElementType::Hex8;
    for (Index e = 0; e < block.num_elements(); ++e) {
      double p[8][3];
      fe::element_coordinates(mesh, block, e, p);
      const double le = hex ? fe::hex_characteristic_length(p) : fe::tet_characteristic_length(p);
      auto edge = [&](int i, int j) {
        return std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1], p[i][2] - p[j][2]);
      };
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

// The step keys both JSON forms share: Le (m), the solver's dt and Table 1's (s).
void set_step_fields(Json& j, const MeshLengths& lengths, double dt, double stability_factor) {
  j.set("mean_Le_m", lengths.mean_le)
      .set("min_Le_m", lengths.min_le)
      .set("dt_s", dt)
      .set("dt_table1_s", lengths.dt_table1)
      .set("dt_table1_compressed_s", lengths.dt_table1_compressed)
      .set("stability_factor", stability_factor);
}

std::string element_type_of(const fe::Model& model) {
  bool hex = false, tet = false;
  for (const fe::ElementBlock& b : model.mesh().blocks) (b.type == fe::ElementType::Hex8 ? hex : tet) = true;
  if (hex && tet) return "mixed";
  if (hex) return "hex8";
  return std::string("tet4 ") + fe::to_string(model.block_settings().front().tet_formulation);
}

// ---------------------------------------------------------------- scene keys and output

std::string body_key(int index, const std::string& rest) { return "fe_bodies." + std::to_string(index) + "." + rest; }

// The end of both modes: with --out, DIR/<stem>.csv and .md and the plot script; then
// `json` (completed with out and plot_skipped) with --json, else the markdown table and
// `note` on stdout.
void report(const Options& o, const std::string& stem, const std::string& csv, const std::string& md, Json json,
            const std::string& note) {
  std::string plot_note;
  if (o.out_opt->count()) {
    const fs::path dir = prepare_out_dir(o.out);
    write_file_atomically(dir / (stem + ".csv"), csv);
    write_file_atomically(dir / (stem + ".md"), md);
    plot_note = run_plot_script("plot_timing.py", dir);
  }
  if (o.json) {
    json.set("out", o.out_opt->count() ? Json(o.out) : Json())
        .set("plot_skipped", plot_note.empty() ? Json() : Json(plot_note));
    std::printf("%s\n", json.dump().c_str());
    return;
  }
  std::printf("%s%s", md.c_str(), note.c_str());
  if (!plot_note.empty()) std::printf("plot skipped: %s\n", plot_note.c_str());
  const std::string png = plot_note.empty() ? ", " + stem + ".png" : "";
  if (o.out_opt->count()) std::printf("wrote %s/%s.csv, %s.md%s\n", o.out.c_str(), stem.c_str(), stem.c_str(), png.c_str());
}

// ---------------------------------------------------------------- models

struct ModelTiming {
  std::string model, element_type;
  MeshLengths lengths;
  Index nodes = 0, elements = 0;
  double dt = 0.0, stability_factor = 1.0;
  long steps = 0;
  double step_ratio = 0.0;
  std::vector<double> per_step_s;  // one per repeat
  double wall_per_step = 0.0, ns_per_element_step = 0.0, wall = 0.0, wall_ratio = 0.0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> split_models(const std::string& text) {
  std::vector<std::string> out;
  std::string_view rest(text);
  while (true) {
    const auto comma = rest.find(',');
    std::string item(rest.substr(0, comma));
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    try {
      out.emplace_back(to_string(parse_finger_model(item)));
    } catch (const fe::Error&) {
      throw InvalidParameter("--models", "unknown finger model '" + item + "' in '" + text +
                                             "' (expected a comma-separated list of DM, SM-A, SM-B, SM-C)");
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
}

ModelTiming time_model(const Options& o, int body, const std::string& model) {
  std::vector<std::string> overrides = o.overrides;
  overrides.push_back(body_key(body, "mesh.finger.model=" + model));
  const SceneSpec spec = load_scene(o.scene, overrides);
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

Json model_json(const ModelTiming& t) {
  Json j = Json::object();
  j.set("model", t.model)
      .set("element_type", t.element_type)
      .set("mean_edge_m", t.lengths.mean_edge)
      .set("nodes", static_cast<long>(t.nodes))
      .set("elements", static_cast<long>(t.elements));
  set_step_fields(j, t.lengths, t.dt, t.stability_factor);
  j.set("steps", t.steps)
      .set("step_ratio", t.step_ratio)
      .set("wall_per_step_s", t.wall_per_step)
      .set("wall_per_step_samples_s", Json::array_of(t.per_step_s))
      .set("ns_per_element_step", t.ns_per_element_step)
      .set("wall_s", t.wall)
      .set("wall_ratio", t.wall_ratio);
  if (const PaperRow* p = paper_row(t.model)) {
    Json paper = Json::object();
    paper.set("element", p->element)
        .set("avg_length_m", p->avg_length_mm * 1e-3)
        .set("nodes", p->nodes)
        .set("elements", p->elements)
        .set("dt_s", p->dt_us * 1e-6)
        .set("steps", p->steps)
        .set("step_ratio", p->step_ratio);
    j.set("paper_table5", std::move(paper));
  }
  return j;
}

void run_models(const Options& o, const SceneSpec& base, int body) {
  if (base.fe_bodies[static_cast<std::size_t>(body)].mesh.kind != MeshSourceSpec::Kind::Finger)
    throw InvalidParameter("--body", "'" + base.fe_bodies[static_cast<std::size_t>(body)].name +
                                         "' is not a generated finger (mesh.finger); --models needs one");
  const std::vector<std::string> models = split_models(o.models);
  std::vector<ModelTiming> rows;
  for (const std::string& m : models) {
    if (!o.json) std::fprintf(stderr, "timing %s ...\n", m.c_str());
    rows.push_back(time_model(o, body, m));
  }
  std::size_t ref = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].model == "SM-A") ref = k;
  for (ModelTiming& t : rows) {
    t.step_ratio = static_cast<double>(t.steps) / static_cast<double>(rows[ref].steps);
    t.wall_ratio = t.wall / rows[ref].wall;
  }

  std::string csv =
      "model,element_type,mean_edge_mm,mean_Le_mm,min_Le_mm,nodes,elements,dt_us,dt_table1_us,dt_table1_compressed_us,"
      "stability_factor,"
      "steps,step_ratio,wall_per_step_ms,ns_per_element_step,wall_s,wall_ratio,paper_avg_length_mm,paper_nodes,"
      "paper_elements,paper_dt_us,paper_steps,paper_step_ratio\n";
  std::string md =
      "| model | element | mean edge / min Le (mm) | nodes / elements | dt (us) | steps to " + num(o.sim_time) +
      " s | step ratio | wall per step (ms) | ns per element-step | wall to " + num(o.sim_time) +
      " s (s) | wall ratio | paper: length, nodes / elements, dt (us), step ratio |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ModelTiming& t : rows) {
    const PaperRow* p = paper_row(t.model);
    csv += t.model + "," + t.element_type + "," + num(t.lengths.mean_edge * 1e3) + "," + num(t.lengths.mean_le * 1e3) +
           "," + num(t.lengths.min_le * 1e3) + "," + std::to_string(t.nodes) + "," + std::to_string(t.elements) + "," +
           num(t.dt * 1e6) + "," + num(t.lengths.dt_table1 * 1e6) + "," +
           num(t.lengths.dt_table1_compressed * 1e6) + "," + num(t.stability_factor) + "," +
           std::to_string(t.steps) + "," + num(t.step_ratio) + "," + num(t.wall_per_step * 1e3) + "," +
           num(t.ns_per_element_step) + "," + num(t.wall) + "," + num(t.wall_ratio) + "," +
           (p ? num(p->avg_length_mm) + "," + std::to_string(p->nodes) + "," + std::to_string(p->elements) + "," +
                    num(p->dt_us) + "," + std::to_string(p->steps) + "," + num(p->step_ratio)
              : std::string(",,,,,")) +
           "\n";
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

  Json j = Json::object();
  Json::Array list;
  for (const ModelTiming& t : rows) list.push_back(model_json(t));
  j.set("scene", o.scene)
      .set("body", base.fe_bodies[static_cast<std::size_t>(body)].name)
      .set("sim_time_s", o.sim_time)
      .set("measure_steps", o.measure_steps)
      .set("repeats", o.repeats)
      .set("threads", base.simulation.threads)
      .set("reference_model", rows[ref].model)
      .set("models", Json(std::move(list)));
  char note[200];
  std::snprintf(note, sizeof note, "(wall: median of %d x %d co-simulation steps, %d thread(s); ratios relative to %s)\n",
                o.repeats, o.measure_steps, base.simulation.threads, rows[ref].model.c_str());
  report(o, "timing", csv, md, std::move(j), note);
}

// ---------------------------------------------------------------- sweeps

struct Sweep {
  std::string key;  // E, rho, nu, scale, refine
  std::vector<double> values;
};

Sweep parse_sweep(const std::string& text) {
  const char* syntax = "expected KEY=v1,v2,... with KEY one of E, rho, nu, scale, refine and at least two values";
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw InvalidParameter("--sweep", "'" + text + "': " + syntax);
  Sweep s;
  s.key = text.substr(0, eq);
  if (s.key != "E" && s.key != "rho" && s.key != "nu" && s.key != "scale" && s.key != "refine")
    throw InvalidParameter("--sweep", "unknown parameter '" + s.key + "' in '" + text + "' (" + syntax + ")");
  std::string_view rest = std::string_view(text).substr(eq + 1);
  while (true) {
    const auto comma = rest.find(',');
    const std::string item(rest.substr(0, comma));
    double v = 0.0;
    std::size_t used = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw InvalidParameter("--sweep", "'" + item + "' in '" + text + "' is not a number (" + syntax + ")");
    const bool ok = s.key == "nu"       ? v > -1.0 && v < 0.5
                    : s.key == "refine" ? v >= 1.0 && v == std::floor(v) && v <= 16.0
                                        : v > 0.0;
    if (!ok)
      throw InvalidParameter("--sweep", s.key + " = " + item + " is out of range (" +
                                            (s.key == "nu"       ? "-1 < nu < 0.5"
                                             : s.key == "refine" ? "a whole number 1..16"
                                                                 : "> 0") +
                                            ")");
    s.values.push_back(v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (s.values.size() < 2) throw InvalidParameter("--sweep", "'" + text + "' has one value (" + syntax + ")");
  return s;
}

// The --set overrides that apply one sweep value to body `b` (resolved spec `body`).
std::vector<std::string> sweep_overrides(const Sweep& s, double v, int b, const FeBodySpec& body) {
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
  throw InvalidParameter("--sweep", s.key + " sweeps need a generated mesh (finger, box, ellipsoid); '" + body.name +
                                        "' reads a mesh file");
}

struct SweepRow {
  double value = 0.0;
  MeshLengths lengths;
  Index elements = 0;
  double dt = 0.0, stability_factor = 1.0, dt_ratio = 0.0, predicted_ratio = 0.0, dt_c_over_le = 0.0;
};

void run_sweep(const Options& o, const SceneSpec& base, int body) {
  const Sweep s = parse_sweep(o.sweep);
  const FeBodySpec& b = base.fe_bodies[static_cast<std::size_t>(body)];
  std::vector<SweepRow> rows;
  for (double v : s.values) {
    std::vector<std::string> overrides = o.overrides;
    for (std::string& extra : sweep_overrides(s, v, body, b)) overrides.push_back(std::move(extra));
    const SceneSpec spec = load_scene(o.scene, overrides);
    SceneRuntime runtime(spec);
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
  const SweepRow& ref = rows.front();
  for (SweepRow& r : rows) {
    r.dt_ratio = r.dt / ref.dt;
    // Table 1 at rest: dt proportional to Le_min / c_d.
    r.predicted_ratio = (r.lengths.min_le / ref.lengths.min_le) * (ref.lengths.wave_speed / r.lengths.wave_speed);
  }

  std::string csv = s.key + ",elements,min_Le_mm,mean_Le_mm,c_d_m_s,dt_us,stability_factor,dt_ratio,"
                            "predicted_ratio,dt_c_over_Le\n";
  std::string md = "| " + s.key + " | elements | min Le (mm) | c_d (m/s) | dt (us) | stability factor | dt / dt(" +
                   num(ref.value) + ") | Table 1: (Le/c_d) ratio | dt c_d / Le_min |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepRow& r : rows) {
    csv += num(r.value, 10) + "," + std::to_string(r.elements) + "," + num(r.lengths.min_le * 1e3, 10) + "," +
           num(r.lengths.mean_le * 1e3, 10) + "," + num(r.lengths.wave_speed, 10) + "," + num(r.dt * 1e6, 10) + "," +
           num(r.stability_factor, 10) + "," + num(r.dt_ratio, 10) + "," + num(r.predicted_ratio, 10) + "," +
           num(r.dt_c_over_le, 10) + "\n";
    md += "| " + num(r.value) + " | " + std::to_string(r.elements) + " | " + num(r.lengths.min_le * 1e3, 4) + " | " +
          num(r.lengths.wave_speed, 4) + " | " + num(r.dt * 1e6, 4) + " | " + num(r.stability_factor, 4) + " | " +
          num(r.dt_ratio, 6) + " | " + num(r.predicted_ratio, 6) + " | " + num(r.dt_c_over_le, 6) + " |\n";
  }
  Json::Array list;
  for (const SweepRow& r : rows) {
    Json row = Json::object();
    row.set("value", r.value).set("elements", static_cast<long>(r.elements)).set("wave_speed_m_s", r.lengths.wave_speed);
    set_step_fields(row, r.lengths, r.dt, r.stability_factor);
    row.set("dt_ratio", r.dt_ratio)
        .set("predicted_ratio", r.predicted_ratio)
        .set("dt_c_over_Le", r.dt_c_over_le);
    list.push_back(std::move(row));
  }
  Json j = Json::object();
  j.set("scene", o.scene).set("body", b.name).set("sweep", s.key).set("rows", Json(std::move(list)));
  report(o, "sweep_" + s.key, csv, md, std::move(j), "");
}

void run(const Options& o) {
  if (!(o.sim_time > 0.0) || !std::isfinite(o.sim_time))
    throw InvalidParameter("--sim-time", "must be a finite time > 0 s, got " + num(o.sim_time));
  if (o.measure_steps < 1) throw InvalidParameter("--measure-steps", "must be >= 1, got " + std::to_string(o.measure_steps));
  if (o.repeats < 1) throw InvalidParameter("--repeats", "must be >= 1, got " + std::to_string(o.repeats));
  if (o.sweep_opt->count() && o.models_opt->count())
    throw InvalidParameter("--sweep", "give either --models (model comparison) or --sweep, not both");
  const SceneSpec base = load_scene(o.scene, o.overrides);
  const int body = select_fe_body(base, o.body, o.scene);
  if (o.sweep_opt->count()) run_sweep(o, base, body);
  else run_models(o, base, body);
}

}  // namespace

void register_timing_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "timing", "Cost of the finger models (paper Table 5) through the real solver: dt, steps, measured wall time; "
                "or sweeps of E, rho, nu and element size confirming dt proportional to Le / c_d");
  cmd->footer(
      "Examples:\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --models DM,SM-A,SM-B,SM-C --out out/timing\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --sweep E=3.05e6,6.1e6,12.2e6 --json\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --sweep scale=0.5,1,2 --out out/timing\n"
      "Sweep keys: E (Pa), rho (kg/m^3), nu (-) of the body's material; scale (every length of a\n"
      "generated mesh times the factor, divisions held); refine (divisions times a whole number).");
  cmd->add_option("--scene", o->scene, "Scene file (YAML)")->required();
  cmd->add_option("--set", o->overrides, "Override a scene key: dotted.key=value (repeatable)")->allow_extra_args(false);
  cmd->add_option("--body", o->body, "The FE body to time (default: the only one)");
  o->models_opt = cmd->add_option("--models", o->models, "Finger models, comma-separated (default DM,SM-A,SM-B,SM-C)");
  cmd->add_option("--sim-time", o->sim_time, "Simulated time the steps and wall are extrapolated to (s, default 0.2)");
  cmd->add_option("--measure-steps", o->measure_steps, "Steps per timed repeat (default 200)");
  cmd->add_option("--repeats", o->repeats, "Timed repeats; the median is reported (default 5)");
  o->sweep_opt = cmd->add_option("--sweep", o->sweep, "KEY=v1,v2,...: E, rho, nu, scale or refine");
  o->out_opt = cmd->add_option("--out", o->out, "Write CSV, markdown and PNG to this directory");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace cosim::app
