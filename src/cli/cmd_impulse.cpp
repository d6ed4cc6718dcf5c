// `cosim impulse`: the paper's finger impulse test (Sec. III, Fig. 8) as a runnable
// demo. A finger clamped at its root, with the sensor magnet as a point mass at the
// tip, is struck at the tip by a half-sine force pulse in -y; its tip response,
// stresses and energies are written as CSV, ParaView fields (VTU + PVD) and plots.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "fe/mesh_io.hpp"
#include "fe/model.hpp"
#include "src/cli/commands.hpp"
#include "src/model/finger_models.hpp"
#include "src/common/json.hpp"
#include "src/io/output_files.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::InvalidParameter;

struct ImpulseOptions {
  double length_in = 4.5;
  std::string model = "SM-A";
  double E = 6.1e6, nu = 0.49, rho = 1000.0;
  double alpha = 180.0, beta = 0.0;
  double impulse = 0.005;   // N s
  double pulse_ms = 1.0;    // half-sine duration
  double duration = 0.3;    // s
  // 4 mm radius x 1.65 mm NdFeB magnet (rho ~ 7500): 0.62 g.
  double magnet_mass = std::numbers::pi * 0.004 * 0.004 * 0.00165 * 7500.0;
  double sample_every = 1e-4;  // s
  double fields_every = 0.01;  // s; 0 = no fields
  double hourglass = 1.0;
  int threads = 1;
  std::string out = "out/impulse";
  bool json = false;
};

void require(bool ok, const std::string& flag, const std::string& reason) {
  if (!ok) throw InvalidParameter(flag, reason);
}

// Removes the files a failed run wrote, so nothing half-finished is left behind.
struct WrittenFiles {
  std::vector<fs::path> paths;
  bool keep = false;
  ~WrittenFiles() {
    if (keep) return;
    std::error_code ignored;
    for (const auto& p : paths) fs::remove(p, ignored);
  }
};

void run_impulse(const ImpulseOptions& o) {
  require(o.length_in > 0.0 && std::isfinite(o.length_in), "--length-in", "must be > 0 inches");
  require(o.impulse >= 0.0 && std::isfinite(o.impulse), "--impulse", "must be >= 0 N s");
  require(o.pulse_ms > 0.0, "--pulse-ms", "must be > 0 ms");
  require(o.duration > 0.0 && o.duration < 100.0, "--duration", "must be in (0, 100) s");
  require(o.magnet_mass >= 0.0, "--magnet-mass", "must be >= 0 kg");
  require(o.sample_every > 0.0, "--sample-every", "must be > 0 s");
  require(o.fields_every >= 0.0, "--fields-every", "must be >= 0 s");
  require(o.alpha >= 0.0, "--alpha", "must be >= 0 1/s");
  require(o.beta >= 0.0, "--beta", "must be >= 0 s");
  require(o.threads >= 1, "--threads", "must be >= 1");
  fe::MaterialParameters material;
  material.youngs_modulus = o.E;
  material.poisson_ratio = o.nu;
  material.density = o.rho;
  try {
    material.validate("material");
  } catch (const InvalidParameter& e) {
    const std::string p = e.parameter();
    throw InvalidParameter("--" + p.substr(p.rfind('.') + 1), e.what() + p.size() + 2);
  }

  const FingerModel model_kind = parse_finger_model(o.model);
  FingerGeometry geometry;
  geometry.length = o.length_in * 0.0254;
  fe::Mesh mesh = make_finger(model_kind, geometry);
  const std::vector<fe::Index> root = mesh.node_sets.at("root");
  const std::vector<fe::Index> tip = mesh.node_sets.at("tip");
  const fe::Index tip_center = mesh.node_sets.at("tip_center").front();

  fe::ModelOptions options;
  options.rayleigh = {o.alpha, o.beta};
  options.threads = o.threads;
  fe::BlockSettings block = finger_block_settings(model_kind, material);
  block.hourglass.stiffness = o.hourglass;
  fe::Model model(std::move(mesh), {block}, options);
  model.fix_nodes(root);
  model.add_point_mass(tip_center, o.magnet_mass);
  model.initialize();

  const fs::path dir = prepare_out_dir(o.out, "--out");
  WrittenFiles written;

  // Tip pulse F(t) = F0 sin(pi t / T) for t < T, impulse = 2 F0 T / pi, spread over
  // the tip nodes in proportion to their mass (a uniform tip acceleration).
  const double T = o.pulse_ms * 1e-3;
  const double peak_force = o.impulse * std::numbers::pi / (2.0 * T);
  double tip_mass = 0.0;
  for (fe::Index i : tip) tip_mass += model.nodal_mass()[i];

  std::ostringstream csv;
  csv << "t_s,tip_ux_m,tip_uy_m,tip_uz_m,max_von_mises_Pa,kinetic_J,internal_J,hourglass_J,damping_J,"
         "external_work_J,balance_error_J\n";
  std::vector<std::pair<double, std::string>> series;
  const fs::path fields_dir = dir / "fields";
  auto write_fields = [&]() {
    if (o.fields_every <= 0.0) return;
    fs::create_directories(fields_dir);
    char name[64];
    std::snprintf(name, sizeof name, "finger_%05zu.vtu", series.size());
    const fe::Mesh& m = model.mesh();
    std::vector<double> displacement(static_cast<std::size_t>(m.num_nodes()) * 3), velocity(displacement.size());
    for (fe::Index i = 0; i < m.num_nodes(); ++i) {
      const fe::Vec3 u = model.displacement(i), v = model.velocity(i);
      for (int c = 0; c < 3; ++c) {
        displacement[3 * i + c] = u[c];
        velocity[3 * i + c] = v[c];
      }
    }
    const auto& x = model.positions();
    written.paths.push_back(fields_dir / name);
    fe::write_vtu((fields_dir / name).string(), m, x[0], x[1], x[2],
                  {{"displacement", displacement}, {"velocity", velocity}},
                  {{"von_mises", model.element_von_mises()}});
    series.emplace_back(model.time(), std::string("fields/") + name);
  };

  double peak_deflection = 0.0, time_of_peak = 0.0, worst_energy_error = 0.0;
  double peak_hourglass = 0.0, peak_internal = 0.0, max_stress = 0.0;
  int zero_crossings_after_peak = 0;
  double previous_uy = 0.0;
  double next_sample = 0.0, next_fields = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  auto sample = [&]() {
    const fe::Vec3 u = model.displacement(tip_center);
    const fe::EnergyReport& E = model.energies();
    char line[512];
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", model.time(), u[0],
                  u[1], u[2], model.max_von_mises(), E.kinetic, E.internal, E.hourglass, E.damping,
                  E.external_work, E.balance_error());
    csv << line;
  };
  while (model.time() < o.duration * (1 - 1e-12)) {
    if (model.time() >= next_sample) {
      sample();
      next_sample += o.sample_every;
    }
    if (o.fields_every > 0.0 && model.time() >= next_fields) {
      write_fields();
      next_fields += o.fields_every;
    }
    const double t = model.time();
    const double force = t < T ? peak_force * std::sin(std::numbers::pi * t / T) : 0.0;
    for (fe::Index i : tip) model.applied_forces()[1][i] = -force * model.nodal_mass()[i] / tip_mass;
    model.step(std::min(model.stable_time_step(), o.duration - t));

    const double uy = model.displacement(tip_center)[1];
    if (-uy > peak_deflection) {
      peak_deflection = -uy;
      time_of_peak = model.time();
      zero_crossings_after_peak = 0;
    } else if (peak_deflection > 0.0 && previous_uy < 0.0 && uy >= 0.0) {
      ++zero_crossings_after_peak;
    }
    previous_uy = uy;
    const fe::EnergyReport& E = model.energies();
    worst_energy_error = std::max(worst_energy_error, std::abs(E.balance_error()));
    peak_hourglass = std::max(peak_hourglass, E.hourglass);
    peak_internal = std::max(peak_internal, E.internal);
    max_stress = std::max(max_stress, model.max_von_mises());
  }
  sample();
  write_fields();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  written.paths.push_back(dir / "tip.csv");
  write_file_atomically(dir / "tip.csv", csv.str());
  if (!series.empty()) {
    written.paths.push_back(dir / "finger.pvd");
    fe::write_pvd((dir / "finger.pvd").string(), series);
  }
  const std::string plot_note = run_plots("impulse", dir);
  if (!plot_note.empty()) std::fprintf(stderr, "cosim impulse: plots skipped: %s\n", plot_note.c_str());
  written.keep = true;

  const double steps = static_cast<double>(model.step_count());
  // Largest balance error over the run, relative to the largest energy of the run
  // (early in the run every energy is ~0 and a ratio there means nothing).
  const double peak_energy = model.energies().peak;
  worst_energy_error = peak_energy > 0.0 ? worst_energy_error / peak_energy : 0.0;
  Json summary = Json::object();
  summary.set("model", to_string(model_kind))
      .set("length_m", geometry.length)
      .set("element_type", fe::to_string(model.mesh().blocks[0].type))
      .set("nodes", model.num_nodes())
      .set("elements", model.num_elements())
      .set("alpha", o.alpha)
      .set("beta", o.beta)
      .set("dt_s", model.stable_time_step())
      .set("stability_factor", model.stability_factor())
      .set("added_mass_fraction", model.added_mass_fraction())
      .set("steps", static_cast<long>(model.step_count()))
      .set("wall_s", wall)
      .set("ns_per_element_step", wall / (steps * model.num_elements()) * 1e9)
      .set("peak_tip_deflection_m", peak_deflection)
      .set("time_of_peak_s", time_of_peak)
      .set("response", zero_crossings_after_peak > 0 ? "underdamped" : "overdamped")
      .set("zero_crossings_after_peak", zero_crossings_after_peak)
      .set("max_von_mises_Pa", max_stress)
      .set("energy_error", worst_energy_error)
      .set("hourglass_ratio", peak_internal > 0 ? peak_hourglass / peak_internal : 0.0)
      .set("out", dir.string());
  if (o.json) {
    std::printf("%s\n", summary.dump().c_str());
  } else {
    std::printf("%s %.2f-in finger (%d nodes, %d %s), alpha %g 1/s: %ld steps of %.3g us in %.2f s\n",
                to_string(model_kind), o.length_in, model.num_nodes(), model.num_elements(),
                fe::to_string(model.mesh().blocks[0].type), o.alpha, static_cast<long>(model.step_count()),
                model.stable_time_step() * 1e6, wall);
    std::printf("peak tip deflection %.2f mm at %.1f ms, %s response, energy error %.2g, hourglass/internal %.3f\n",
                peak_deflection * 1e3, time_of_peak * 1e3,
                zero_crossings_after_peak > 0 ? "underdamped" : "overdamped", worst_energy_error,
                peak_internal > 0 ? peak_hourglass / peak_internal : 0.0);
    std::printf("wrote %s/tip.csv%s\n", dir.string().c_str(), series.empty() ? "" : ", finger.pvd and fields/");
  }
}

}  // namespace

void register_impulse_command(CLI::App& app) {
  auto o = std::make_shared<ImpulseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "impulse", "Finger impulse test: clamped finger, tip magnet, half-sine tip pulse; tip response, "
                 "stresses and energies to CSV, VTU and PNG");
  cmd->add_option("--length-in", o->length_in, "finger length (inches; paper: 3, 4.5, 6, 8)")->capture_default_str();
  cmd->add_option("--model", o->model, "finger model: SM-A, SM-B, SM-C or DM")->capture_default_str();
  cmd->add_option("--E", o->E, "Young's modulus (Pa)")->capture_default_str();
  cmd->add_option("--nu", o->nu, "Poisson's ratio (-)")->capture_default_str();
  cmd->add_option("--rho", o->rho, "density (kg/m^3)")->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "mass-proportional Rayleigh damping (1/s)")->capture_default_str();
  cmd->add_option("--beta", o->beta, "stiffness-proportional Rayleigh damping (s)")->capture_default_str();
  cmd->add_option("--impulse", o->impulse, "tip impulse (N s), along -y")->capture_default_str();
  cmd->add_option("--pulse-ms", o->pulse_ms, "half-sine pulse duration (ms)")->capture_default_str();
  cmd->add_option("--duration", o->duration, "simulated time (s)")->capture_default_str();
  cmd->add_option("--magnet-mass", o->magnet_mass, "tip point mass (kg)")->capture_default_str();
  cmd->add_option("--hourglass", o->hourglass, "hex hourglass stiffness coefficient (-)")->capture_default_str();
  cmd->add_option("--sample-every", o->sample_every, "CSV sampling interval (s)")->capture_default_str();
  cmd->add_option("--fields-every", o->fields_every, "VTU snapshot interval (s), 0 = none")->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads for the element loops")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_flag("--json", o->json, "print a JSON summary on stdout");
  cmd->callback([o]() { run_impulse(*o); });
}

}  // namespace cosim::app
