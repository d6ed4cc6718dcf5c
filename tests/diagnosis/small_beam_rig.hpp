#pragma once
// A small clamped rubber beam (10 x 2 x 2 hexes, f1 about 6 Hz) and records of it made
// by the solver, shared by the diagnosis tests (test_diagnose.cpp) and the blind check's
// (test_blind.cpp). The records are the tip's vertical displacement (a displacement
// channel), 0.5 s at 200 Hz from 0.1 s before the release, with 5 um seeded noise.
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "src/studies/damping.hpp"

namespace cosim::app::diagnosis::small_beam {

inline constexpr double kNoise_m = 5e-6;

inline const char* kScene =
    "parameters: {load.mass_kg: 0.0, load.mass_factor: 1.0}\n"
    "simulation: {end_time_s: 0.5, gravity: [0, -9.81, 0]}\n"
    "fe_bodies:\n"
    "  - name: beam\n"
    "    mesh: {box: {lengths_m: [0.1, 0.01, 0.01], divisions: [10, 2, 2], origin_m: [0, -0.005, -0.005]}}\n"
    "    material: {model: neo-hookean, E: 3.0e6, nu: 0.45, rho: 1000}\n"
    "    damping: {alpha: 4}\n"
    "    constraints: {fixed: [\"x<=0\"]}\n"
    "    point_masses: [{node_set: \"x>=0.1\", mass_kg: \"${load.mass_kg * load.mass_factor}\"}]\n"
    "probes:\n"
    "  - {name: tip, kind: point, body: beam, nearest_to_m: [0.1, 0, 0.005]}\n"
    "output: {every_s: 1.0e-3, plots: false}\n";

inline const char* kMap =
    "time_column: t_s\n"
    "displacements: {tip: {y: tip_y_m}}\n"
    "channel: {displacement: tip, probe: tip}\n"
    "frame: {fit: identity}\n"
    "release: {detect: time, time_s: 0.1, baseline_s: 0.05}\n";

// The tip's y displacement of the scene (written to dir/scene.yaml) with `overrides`.
inline void write_record(const std::filesystem::path& dir, const std::string& name,
                         const std::vector<std::string>& overrides, unsigned seed) {
  std::ofstream(dir / "scene.yaml") << kScene;
  const SceneSpec truth = load_scene((dir / "scene.yaml").string(), overrides);
  const ProbeHistory h = simulate_probe(truth, 0, 0.52, 5e-4);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise_m);
  std::ostringstream csv;
  csv << "t_s,tip_y_m\n";
  for (int k = 0; k <= 120; ++k) {
    const double t_file = k / 200.0, t = t_file - 0.1;
    double u = 0.0;
    if (t > 0.0) u = displacement_at(h, t)[1];
    csv << t_file << "," << u + noise(rng) << "\n";
  }
  std::ofstream(dir / name) << csv.str();
}

// scene.yaml, map.yaml, records.yaml and gravity.csv / load_a.csv / load_b.csv, the
// loaded records made with the true load `true_factor` times the stated one.
inline void write_rig(const std::filesystem::path& dir, double true_factor) {
  write_record(dir, "gravity.csv", {"load.mass_kg=0"}, 1);
  write_record(dir, "load_a.csv", {"load.mass_kg=0.004", "load.mass_factor=" + std::to_string(true_factor)}, 2);
  write_record(dir, "load_b.csv", {"load.mass_kg=0.006", "load.mass_factor=" + std::to_string(true_factor)}, 3);
  std::ofstream(dir / "map.yaml") << kMap;
  std::ofstream(dir / "records.yaml") << "scene: scene.yaml\nmap: map.yaml\neffects: effects.yaml\n"
                                         "calibrate: [{file: gravity.csv, set: {load.mass_kg: 0}}]\n"
                                         "diagnose: [{file: load_a.csv, set: {load.mass_kg: 0.004}}]\n"
                                         "heldout: [{file: load_b.csv, set: {load.mass_kg: 0.006}}]\n";
}

// The library: E calibrated; load_mass and creep as effects.
inline std::string effects_yaml(const std::string& extra = "") {
  return "calibrate:\n"
         "  - {name: E, set: \"fe_bodies[beam].material.E\", start: 2.6e6, min: 1.0e6, max: 1.0e7, scale: log}\n"
         "effects:\n"
         "  - name: load_mass\n"
         "    doc: the true load differs from the stated one\n"
         "    parameters: [{name: factor, set: load.mass_factor, baseline: 1, min: 0.7, max: 1.5}]\n" +
         extra +
         "  - name: creep\n"
         "    doc: one Prony term\n"
         "    parameters: [{name: g, set: \"fe_bodies[beam].material.prony\", value: \"[{g: {value}, tau_s: "
         "0.05}]\",\n"
         "                  baseline: 0, min: 0, max: 0.4}]\n";
}

}  // namespace cosim::app::diagnosis::small_beam
