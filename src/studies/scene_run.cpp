#include "src/studies/scene_run.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

#include "src/io/field_snapshots.hpp"
#include "src/io/hdf5_output.hpp"
#include "src/io/output_files.hpp"
#include "src/run/progress.hpp"
#include "src/run/scene_runtime.hpp"

namespace cosim::app {

namespace fs = std::filesystem;

SceneRunResult run_scene(const SceneSpec& spec, const SceneRunOptions& o) {
  // 1. Everything that can fail on the input, before any file exists.
  SceneRuntime rt(spec);
  std::vector<int> field_bodies;
  if (spec.output.fields.every_s > 0.0) field_bodies = field_output_bodies(rt.model());

  // 2. Output files.
  const fs::path out_arg(o.out);
  const bool out_is_file = out_arg.extension() == ".h5";
  const fs::path dir = prepare_out_dir(
      out_is_file ? (out_arg.has_parent_path() ? out_arg.parent_path().string() : ".") : o.out, o.out_setting);
  const std::string stem = out_is_file ? out_arg.stem().string() : o.stem;
  fs::path file = out_is_file ? out_arg : spec.output.file.empty() ? dir / (stem + ".h5") : fs::path(spec.output.file);
  if (!out_is_file && file.is_relative() && !spec.output.file.empty()) file = dir / file;
  if (!file.parent_path().empty()) prepare_out_dir(file.parent_path().string(), o.out_setting);
  Attributes attributes = scene_attributes(spec);
  attributes.emplace_back("scene_stem", stem);
  TimeHistoryOptions history_options;
  history_options.keep_partial = spec.output.keep_partial;
  TimeHistoryWriter history(file, attributes, history_options);
  rt.attach_history(history);
  std::unique_ptr<FieldSnapshots> fields;
  if (!field_bodies.empty()) fields = std::make_unique<FieldSnapshots>(rt.model(), field_bodies, dir, stem, attributes);

  // 3. The run.
  ProgressOptions po;
  po.enabled = o.progress;
  po.label = stem;
  ProgressBar progress(spec.simulation.end_time_s, po);
  CallbackObserver progress_observer(
      [&progress](const SceneModel& m) { progress.update(m.time(), m.simulation().step_count()); });
  std::vector<RunObserver*> observers{&progress_observer};
  if (fields) observers.push_back(fields.get());
  StopToken stop;
  const auto wall_start = std::chrono::steady_clock::now();
  rt.run(observers, stop);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  SceneRunResult r;
  r.statistics = rt.statistics();
  r.sim_time_s = rt.time();
  r.wall_s = wall;
  const RunStatistics& s = r.statistics;
  history.close({{"dt_s", s.initial_dt_s},
                 {"dt_min_s", s.min_dt_s},
                 {"dt_max_s", s.max_dt_s},
                 {"steps", static_cast<std::int64_t>(s.steps)},
                 {"wall_s", wall},
                 {"sim_time_s", rt.time()},
                 {"energy_error", s.energy_error()},
                 {"hourglass_ratio", s.hourglass_ratio()},
                 {"lift_rest_m", s.lift_rest_m}});
  if (fields) fields->finish(rt.model());
  if (spec.output.plots) {
    const std::string note = run_plots("run", file);
    if (!note.empty()) std::fprintf(stderr, "cosim run: plots skipped: %s\n", note.c_str());
  }
  for (int b = 0; b < rt.num_fe_bodies(); ++b) {
    r.elements += rt.fe_model(b).num_elements();
    r.nodes += rt.fe_model(b).num_nodes();
    r.fe_bodies.push_back(rt.fe_name(b));
  }
  r.dir = dir;
  r.file = file;
  return r;
}

Json scene_run_summary(const SceneSpec& spec, const SceneRunResult& r, const std::string& scene) {
  const RunStatistics& s = r.statistics;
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
  for (std::size_t b = 0; b < r.fe_bodies.size(); ++b) {
    stresses.set(r.fe_bodies[b], s.peak_von_mises_Pa[b] * 1e-6);
    hourglass.set(r.fe_bodies[b],
                  s.body_peak_internal_J[b] > 0.0 ? s.body_peak_hourglass_J[b] / s.body_peak_internal_J[b] : 0.0);
  }
  Json summary = Json::object();
  summary.set("scene", scene)
      .set("elements", r.elements)
      .set("nodes", r.nodes)
      .set("steps", static_cast<long>(s.steps))
      .set("dt_s", s.initial_dt_s)
      .set("dt_min_s", s.min_dt_s)
      .set("dt_max_s", s.max_dt_s)
      .set("sim_time_s", r.sim_time_s)
      .set("wall_s", r.wall_s)
      .set("samples", static_cast<long>(s.samples))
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
  summary.set("out", r.dir.string()).set("file", r.file.string());
  return summary;
}

}  // namespace cosim::app
