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
#include <string>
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

struct Effect {
  std::string name, doc, where;
  std::vector<EffectParameter> parameters;  // 1 or 2
  std::vector<std::string> with;            // "k=v" while on
  // The overrides at `values` (one per parameter); none when every value is its baseline.
  std::vector<std::string> overrides(const std::vector<double>& values) const;
};

struct EffectLibrary {
  std::string file;
  std::vector<EffectParameter> calibrate;  // baseline = the start of the calibration
  std::vector<Effect> effects;
};

EffectLibrary load_effect_library(const std::string& path);

}  // namespace cosim::app
