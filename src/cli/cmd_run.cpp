// `cosim run SCENE [--set key=value ...] [--out DIR] [--json] [--quiet]`: runs a scene
// file (src/scene/parser.hpp) through the co-simulation (src/model/scene_runtime.hpp).
//   * the scene is loaded, validated and built before any file is created, so a bad
//     scene or --set leaves nothing behind (one error line, exit 1);
//   * time history: DIR/<scene stem>.h5 (or output.file, relative to DIR) with /time,
//     /probes/<name> and /energies; root attributes: the scene text and overrides,
//     cosim_version, and at the end dt_s (first step), steps, wall_s, sim_time_s;
//   * field snapshots every output.fields.every_s (> 0): XDMF 3 + HDF5
//     (DIR/<stem>.xdmf, DIR/<stem>_fields.h5) or VTU + PVD (DIR/<stem>_fields/);
//   * a progress bar on stderr (terminals only; --quiet turns it off) and a summary on
//     stdout, JSON with --json:
//       steps, dt_s, wall_s, sim_time_s, samples, energy_error (max |balance error|
//       over the run / the run's largest energy), hourglass_ratio (peak hourglass /
//       peak internal energy), max_penetration_mm, contacts: [{pair,
//       contact_impulse_Ns (time integral of the normal force), peak_normal_force_N}],
//       out, file.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fe/mesh_io.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/scene_run_path.hpp"
#include "src/io/field_output.hpp"
#include "src/io/hdf5_output.hpp"
#include "src/common/json.hpp"
#include "src/io/output_files.hpp"
#include "src/run/progress.hpp"
#include "src/scene/parser.hpp"
#include "src/model/scene_runtime.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

// VTU + PVD snapshots of the selected FE bodies (output.fields.format: vtu).
class VtuSeries {
 public:
  VtuSeries(fs::path dir, std::string stem) : dir_(std::move(dir)), stem_(std::move(stem)) {}
  ~VtuSeries() {
    if (done_) return;
    std::error_code ignored;
    fs::remove_all(dir_ / (stem_ + "_fields"), ignored);
  }
  void write(const SceneRuntime& rt, const std::vector<int>& bodies) {
    const fs::path sub = dir_ / (stem_ + "_fields");
    fs::create_directories(sub);
    for (int b : bodies) {
      const fe::Model& model = rt.fe_model(b);
      const fe::Mesh& m = model.mesh();
      std::vector<double> u(static_cast<std::size_t>(m.num_nodes()) * 3), v(u.size());
      for (fe::Index i = 0; i < m.num_nodes(); ++i) {
        const fe::Vec3 d = model.displacement(i), w = model.velocity(i);
        for (int c = 0; c < 3; ++c) {
          u[3 * static_cast<std::size_t>(i) + c] = d[c];
          v[3 * static_cast<std::size_t>(i) + c] = w[c];
        }
      }
      char name[256];
      std::snprintf(name, sizeof name, "%s_%05zu.vtu", rt.fe_name(b).c_str(), count_);
      const auto& x = model.positions();
      fe::write_vtu((sub / name).string(), m, x[0], x[1], x[2], {{"displacement", u}, {"velocity", v}},
                    {{"von_mises", model.element_von_mises()}});
      series_[b].emplace_back(rt.time(), stem_ + "_fields/" + name);
    }
    ++count_;
  }
  void close(const SceneRuntime& rt) {
    for (auto& [b, s] : series_) fe::write_pvd((dir_ / (stem_ + "_" + rt.fe_name(b) + ".pvd")).string(), s);
    done_ = true;
  }

 private:
  fs::path dir_;
  std::string stem_;
  std::size_t count_ = 0;
  std::map<int, std::vector<std::pair<double, std::string>>> series_;
  bool done_ = false;
};

}  // namespace

void run_scene_spec(const SceneSpec& spec, const RunOptions& o) {
  // 1. Everything that can fail on the input, before any file exists.
  SceneRuntime rt(spec);
  std::vector<int> field_bodies;
  if (spec.output.fields.every_s > 0.0) {
    if (spec.output.fields.bodies.empty()) {
      for (int b = 0; b < rt.num_fe_bodies(); ++b) field_bodies.push_back(b);
    } else {
      for (std::size_t k = 0; k < spec.output.fields.bodies.size(); ++k) {
        int found = -1;
        for (int b = 0; b < rt.num_fe_bodies(); ++b)
          if (rt.fe_name(b) == spec.output.fields.bodies[k]) found = b;
        if (found < 0)
          throw SceneRuntimeError("output.fields.bodies." + std::to_string(k),
                                  "no FE body \"" + spec.output.fields.bodies[k] + "\"");
        field_bodies.push_back(found);
      }
    }
  }

  // 2. Output files. `--out FILE.h5` names the time history itself (its directory
  // takes the fields and plots, its stem names them); any other --out is a directory.
  const fs::path out_arg(o.out);
  const bool out_is_file = out_arg.extension() == ".h5";
  const fs::path dir =
      prepare_out_dir(out_is_file ? (out_arg.has_parent_path() ? out_arg.parent_path().string() : ".") : o.out);
  const std::string stem = out_is_file ? out_arg.stem().string() : fs::path(o.scene).stem().string();
  fs::path file = out_is_file ? out_arg : spec.output.file.empty() ? dir / (stem + ".h5") : fs::path(spec.output.file);
  if (!out_is_file && file.is_relative() && !spec.output.file.empty()) file = dir / file;
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  Attributes attributes = scene_attributes(spec);
  attributes.emplace_back("scene_stem", stem);
  TimeHistoryOptions history_options;
  history_options.keep_partial = spec.output.keep_partial;
  TimeHistoryWriter history(file, attributes, history_options);
  rt.attach_history(history);

  std::unique_ptr<FieldWriter> fields;
  std::unique_ptr<VtuSeries> vtu;
  std::vector<FieldWriter::BodyId> field_ids;
  if (!field_bodies.empty()) {
    if (spec.output.fields.format == FieldFormat::Xdmf) {
      FieldWriterOptions fo;
      fo.keep_partial = spec.output.keep_partial;
      fields = std::make_unique<FieldWriter>(dir, stem, attributes, fo);
      for (int b : field_bodies) field_ids.push_back(fields->add_body(rt.fe_name(b), rt.fe_model(b).mesh()));
    } else {
      vtu = std::make_unique<VtuSeries>(dir, stem);
    }
  }
  double next_fields = 0.0;
  auto write_fields = [&](const SceneRuntime& r) {
    if (fields) {
      fields->begin_snapshot(r.time());
      for (std::size_t k = 0; k < field_bodies.size(); ++k) fields->write_model(field_ids[k], r.fe_model(field_bodies[k]));
      fields->end_snapshot();
    } else if (vtu) {
      vtu->write(r, field_bodies);
    }
  };

  // 3. The run.
  ProgressOptions po;
  po.enabled = !o.quiet;
  po.label = stem;
  ProgressBar progress(spec.simulation.end_time_s, po);
  const double fields_every = spec.output.fields.every_s;
  double last_fields = -1.0;
  const auto wall_start = std::chrono::steady_clock::now();
  rt.run([&](const SceneRuntime& r) {
    progress.update(r.time(), r.simulation().step_count());
    if ((fields || vtu) && r.time() >= next_fields * (1.0 - 1e-9) - 1e-15) {
      write_fields(r);
      last_fields = r.time();
      while (next_fields <= r.time() * (1.0 + 1e-9) + 1e-15) next_fields += fields_every;
    }
  });
  if ((fields || vtu) && last_fields < rt.time()) write_fields(rt);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const RunStatistics& s = rt.statistics();
  history.close({{"dt_s", s.initial_dt_s},
                 {"dt_min_s", s.min_dt_s},
                 {"dt_max_s", s.max_dt_s},
                 {"steps", static_cast<std::int64_t>(s.steps)},
                 {"wall_s", wall},
                 {"sim_time_s", rt.time()},
                 {"energy_error", s.energy_error()},
                 {"hourglass_ratio", s.hourglass_ratio()},
                 {"lift_rest_m", s.lift_rest_m}});
  if (fields) fields->close();
  if (vtu) vtu->close(rt);
  if (spec.output.plots) {
    const std::string note = run_plot_script("plot_run.py", file);
    if (!note.empty()) std::fprintf(stderr, "cosim run: plots skipped: %s\n", note.c_str());
  }

  // 4. Summary.
  Json::Array pairs;
  Json named_impulses = Json::object();
  for (std::size_t c = 0; c < spec.contacts.size(); ++c) {
    Json entry = Json::object();
    if (!spec.contacts[c].name.empty()) {
      entry.set("name", spec.contacts[c].name);
      named_impulses.set(spec.contacts[c].name, s.contact_impulse_Ns[c]);
    }
    entry.set("pair", Json::array_of(std::vector<std::string>{spec.contacts[c].pair[0], spec.contacts[c].pair[1]}))
        .set("contact_impulse_Ns", s.contact_impulse_Ns[c])
        .set("peak_normal_force_N", s.peak_normal_force_N[c])
        .set("in_contact_at_end", static_cast<bool>(s.in_contact_at_end[c]));
    pairs.push_back(std::move(entry));
  }
  Json stresses = Json::object(), hourglass = Json::object();
  for (int b = 0; b < rt.num_fe_bodies(); ++b) {
    const std::size_t k = static_cast<std::size_t>(b);
    stresses.set(rt.fe_name(b), s.peak_von_mises_Pa[k] * 1e-6);
    hourglass.set(rt.fe_name(b), s.body_peak_internal_J[k] > 0.0 ? s.body_peak_hourglass_J[k] / s.body_peak_internal_J[k]
                                                                 : 0.0);
  }
  long elements = 0, nodes = 0;
  for (int b = 0; b < rt.num_fe_bodies(); ++b) {
    elements += rt.fe_model(b).num_elements();
    nodes += rt.fe_model(b).num_nodes();
  }
  Json summary = Json::object();
  summary.set("scene", o.scene)
      .set("elements", elements)
      .set("nodes", nodes)
      .set("steps", static_cast<long>(s.steps))
      .set("dt_s", s.initial_dt_s)
      .set("dt_min_s", s.min_dt_s)
      .set("dt_max_s", s.max_dt_s)
      .set("sim_time_s", rt.time())
      .set("wall_s", wall)
      .set("samples", static_cast<long>(rt.samples()))
      .set("energy_error", s.energy_error())
      .set("hourglass_ratio", s.hourglass_ratio())
      .set("max_penetration_mm", s.max_penetration_m * 1e3)
      .set("contacts", Json(std::move(pairs)))
      .set("contact_impulse_Ns", std::move(named_impulses))
      .set("max_von_mises_MPa", std::move(stresses))
      .set("hourglass_ratio_by_body", std::move(hourglass));
  if (s.has_lift) {
    summary.set("lift_rest_m", s.lift_rest_m)
        .set("lift_max_mm", s.lift_max_m * 1e3)
        .set("lift_duration_s", s.lift_duration_s)
        .set("lift_interval_s", Json::array_of(std::vector<double>{s.lift_start_s, s.lift_end_s}));
  }
  if (!spec.analysis.release_contacts.empty())
    summary.set("release_time_s", s.release_time_s >= 0.0 ? Json(s.release_time_s) : Json());
  summary.set("out", dir.string())
      .set("file", file.string());
  if (o.json) {
    std::printf("%s\n", summary.dump().c_str());
  } else {
    std::printf("%s: %ld steps (dt %.3g s) to t = %.4g s in %.2f s wall; energy error %.2g, hourglass/internal %.3f, "
                "max penetration %.3g mm\n",
                o.scene.c_str(), static_cast<long>(s.steps), s.initial_dt_s, rt.time(), wall, s.energy_error(),
                s.hourglass_ratio(), s.max_penetration_m * 1e3);
    for (std::size_t c = 0; c < spec.contacts.size(); ++c)
      std::printf("  contact %s%s%s-%s: impulse %.4g N s, peak normal force %.4g N\n", spec.contacts[c].name.c_str(),
                  spec.contacts[c].name.empty() ? "" : " ", spec.contacts[c].pair[0].c_str(),
                  spec.contacts[c].pair[1].c_str(), s.contact_impulse_Ns[c], s.peak_normal_force_N[c]);
    if (s.has_lift)
      std::printf("  lift: max %.3g mm, %.3g s above %.3g mm (%.3g to %.3g s)\n", s.lift_max_m * 1e3, s.lift_duration_s,
                  spec.analysis.lift->threshold_m * 1e3, s.lift_start_s, s.lift_end_s);
    if (!spec.analysis.release_contacts.empty()) std::printf("  release: %.4g s\n", s.release_time_s);
    std::printf("wrote %s\n", file.string().c_str());
  }
}

void register_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene file: co-simulation of FE and rigid bodies with contact; "
                                            "time history (HDF5), field snapshots and a summary");
  cmd->add_option("scene", o->scene, "scene file (YAML)")->required();
  cmd->add_option("--set", o->overrides, "override a scene key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--out", o->out,
                  "output directory, or FILE.h5: the time history's path (fields and plots beside it)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the summary as JSON on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([o]() { run_scene_spec(load_scene(o->scene, o->overrides), *o); });
}

}  // namespace cosim::app
