#pragma once
// An effect library of a rig (YAML, shipped under scenes/effects/): the baseline's free
// parameters that a diagnosis calibrates, and the effects the baseline model leaves
// out, each a name, a doc line, one or two parameters with ranges, and the scene
// overrides that switch it on. Read here because YAML is the scene layer's format.
//
//   calibrate:
//     - {name: E, set: "fe_bodies[beam].material.E", min: 1.0e5, max: 8.0e5, scale: log}
//   effects:
//     - name: creep
//       doc: viscoelastic relaxation of the silicone
//       parameters:
//         - {name: g, set: "fe_bodies[beam].material.prony", value: "[{g: {value}, tau_s: 0.5}]",
//            baseline: 0, min: 0, max: 0.4}
//       with: {...}               # optional: more overrides while the effect is on
//
// A parameter's override is `set=value`, its text the `value` template with {value}
// replaced by the number (default "{value}"). At its baseline an effect sets nothing:
// the run is the baseline's exactly. `scale` (log or linear, default linear) is the
// search scale; log needs min > 0. Errors are app::Error at FILE:LINE:COLUMN with the key.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cosim::app {

struct EffectParameter {
  std::string name, set, value_template = "{value}";
  double baseline = 0.0, min = 0.0, max = 0.0;
  bool log_scale = false;
  std::string where;
  // "set=<template with value>".
  std::string override_for(double value) const;
};

// How `cosim blind make` (src/diagnosis/blind.hpp) puts an effect into synthetic
// records: in a form other than the one the diagnosis fits (no inverse crime), either
// scene overrides (`set`/`value`/`with`, as a parameter's) or a transform of the
// written record (`post`), with the value drawn from [min, max] (`scale` as a
// parameter's). The drawn value is the truth the score compares the fitted one with.
//   truth: {doc: ..., set: simulation.gravity_history, value: "{shape: ramp, ...}",
//           min: 0.04, max: 0.12}
//   truth: {doc: ..., post: lowpass2, min: 0.01, max: 0.03}
// Record transforms (`post`), on every written channel from the release on:
//   lowpass2   two first-order low-passes in cascade, each of time constant value / 2
//   resonance  + value exp(-zeta w (t - onset_s)) sin(w_d (t - onset_s)) for t >= onset_s,
//              w = 2 pi f_hz (a second resonance the model does not have)
//   drift      + value (t / T) (a sensor or mount creeping: value in m at the record's end T)
struct EffectTruth {
  std::string doc, where;
  std::string post;       // "" = scene overrides
  EffectParameter value;  // set/value template (scene form) and the drawn range
  std::vector<std::string> with;
  double f_hz = 0.0, zeta = 0.0, onset_s = 0.0;  // resonance
  // The overrides with the drawn value (none for a record transform).
  std::vector<std::string> overrides(double drawn) const;
};

struct Effect {
  std::string name, doc, where;
  std::vector<EffectParameter> parameters;  // 1 or 2
  std::vector<std::string> with;            // "k=v" while on
  std::optional<EffectTruth> truth;         // the blind generator's form of it
  // The overrides at `values` (one per parameter); none when every value is its baseline.
  std::vector<std::string> overrides(const std::vector<double>& values) const;
};

// The library's `blind:` section: how `cosim blind make` builds its truth model and
// what else it may draw.
//   blind:
//     set: {"fe_bodies[beam].mesh.box.divisions": "[14, 4, 4]"}   # the generator's model
//     calibrate_spread: 0.1     # the true calibrated parameters: start x exp(+-spread)
//     noise_m: 0                # 0 = each column's own noise in the template record
//     shares: {none: 0.15, out_of_library: 0.15}   # the rest: in-library effects
//     out_of_library:           # effects the library lacks (each with a truth form)
//       - {name: second_resonance, doc: ..., post: resonance, f_hz: 22, zeta: 0.01,
//          onset_s: 0.3, min: 2.0e-4, max: 6.0e-4}
struct BlindSpec {
  std::vector<std::string> set;
  double calibrate_spread = 0.1;
  double noise_m = 0.0;
  double none_share = 0.15, out_of_library_share = 0.15;
  std::vector<std::pair<std::string, EffectTruth>> out_of_library;  // name, form
  std::string where;
};

struct EffectLibrary {
  std::string file;
  std::vector<EffectParameter> calibrate;  // baseline = the start of the calibration
  std::vector<Effect> effects;
  std::optional<BlindSpec> blind;
};

EffectLibrary load_effect_library(const std::string& path);

}  // namespace cosim::app
