#include "src/studies/impulse_preset.hpp"

#include <cmath>

#include "fe/error.hpp"
#include "src/common/text.hpp"
#include "src/model/finger_models.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {
namespace {

// Round-trip text of a value for the scene (17 significant digits).
std::string exact(double v) { return format_number(v, 17); }

void require(bool ok, const std::string& input, const std::string& reason) {
  if (!ok) throw InvalidStudyInput(input, reason);
}

void check(const ImpulsePresetOptions& o) {
  require(o.length_in > 0.0 && std::isfinite(o.length_in), "length_in", "must be > 0 inches");
  try {
    parse_finger_model(o.model);
  } catch (const fe::InvalidParameter& e) {
    throw_as_input(e, "model");
  }
  require(std::isfinite(o.E) && o.E > 0.0, "E", "Young's modulus must be finite and > 0 Pa");
  require(std::isfinite(o.nu) && o.nu > -1.0 && o.nu < 0.5, "nu", "Poisson's ratio must be in (-1, 0.5)");
  require(std::isfinite(o.rho) && o.rho > 0.0, "rho", "density must be finite and > 0 kg/m^3");
  // In range, E and rho can still give a wave speed sqrt(E / rho) outside double
  // precision (E = 1e308: the run's first step is not finite).
  const double c = std::sqrt(o.E / o.rho);
  require(std::isnormal(c), "E",
          "E = " + format_number(o.E) + " Pa and rho = " + format_number(o.rho) + " kg/m^3 give a wave speed " +
              format_number(c) + " m/s, outside double precision; use values nearer 1 in SI units");
  require(o.impulse >= 0.0 && std::isfinite(o.impulse), "impulse", "must be >= 0 N s");
  require(o.pulse_ms > 0.0 && std::isfinite(o.pulse_ms), "pulse_ms", "must be > 0 ms");
  require(o.duration > 0.0 && o.duration < 100.0, "duration", "must be in (0, 100) s");
  require(o.magnet_mass >= 0.0 && std::isfinite(o.magnet_mass), "magnet_mass", "must be >= 0 kg");
  require(o.sample_every > 0.0 && std::isfinite(o.sample_every), "sample_every", "must be > 0 s");
  require(o.fields_every >= 0.0 && std::isfinite(o.fields_every), "fields_every", "must be >= 0 s");
  require(o.alpha >= 0.0 && std::isfinite(o.alpha), "alpha", "must be >= 0 1/s");
  require(o.beta >= 0.0 && std::isfinite(o.beta), "beta", "must be >= 0 s");
  require(o.hourglass >= 0.0 && std::isfinite(o.hourglass), "hourglass", "must be >= 0");
  require(o.threads >= 1, "threads", "must be >= 1");
}

}  // namespace

std::string impulse_scene_text(const ImpulsePresetOptions& o) {
  check(o);
  const std::string length_m = exact(o.length_in * 0.0254);
  return "# `cosim impulse`: the finger impulse test (scenes/finger_impulse_4p5in.yaml) with\n"
         "# the command's values.\n"
         "description: clamped " +
         format_number(o.length_in) + "-in " + to_string(parse_finger_model(o.model)) +
         " finger with a tip magnet, struck at the tip (-y)\n"
         "simulation:\n"
         "  end_time_s: " +
         exact(o.duration) +
         "\n"
         "  threads: " +
         std::to_string(o.threads) +
         "\n"
         "  gravity: [0, 0, 0]\n"
         "fe_bodies:\n"
         "  - name: finger\n"
         "    mesh:\n"
         "      finger: {model: " +
         std::string(to_string(parse_finger_model(o.model))) + ", length_m: " + length_m +
         "}\n"
         "    material: {model: neo-hookean, E: " +
         exact(o.E) + ", nu: " + exact(o.nu) + ", rho: " + exact(o.rho) +
         "}\n"
         "    damping: {alpha: " +
         exact(o.alpha) + ", beta: " + exact(o.beta) +
         "}\n"
         "    hourglass: {stiffness: " +
         exact(o.hourglass) +
         "}\n"
         "    constraints:\n"
         "      fixed: [root]\n"
         "    point_masses:\n"
         "      - {node_set: tip_center, mass_kg: " +
         exact(o.magnet_mass) +
         "}\n"
         "    loads:\n"
         "      - {node_set: tip_center, impulse_N_s: [0, " +
         exact(-o.impulse) + ", 0], duration_s: " + exact(o.pulse_ms * 1e-3) +
         "}\n"
         "probes:\n"
         "  - {name: tip, kind: finger_tip, body: finger}\n"
         "  - {name: stress, kind: max_stress, body: finger}\n"
         "  - {name: energy, kind: energies}\n"
         "output:\n"
         "  every_s: " +
         exact(o.sample_every) +
         "\n"
         "  fields: {every_s: " +
         exact(o.fields_every) +
         ", format: xdmf}\n"
         "  plots: true\n";
}

SceneSpec impulse_scene(const ImpulsePresetOptions& options) {
  return parse_scene(impulse_scene_text(options), "impulse");
}

}  // namespace cosim::app
