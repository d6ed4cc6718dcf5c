#pragma once
// The paper's finger impulse test (Sec. III, Fig. 8) as a preset scene (`cosim
// impulse`): a finger clamped at its root, the sensor magnet as a point mass on the tip
// centre node, struck by a half-sine force pulse along -y on that tip centre node.
// This is scenes/finger_impulse_4p5in.yaml with its values taken from the options: for
// the default options the spec equals load_scene of that file (with output.plots on),
// and it runs through the same path as `cosim run` of it. One load convention: the
// scenes' (the impulse on the tip centre node; the former whole-tip-face load split by
// nodal mass is gone).
#include <string>

#include "src/scene/spec.hpp"

namespace cosim::app {

struct ImpulsePresetOptions {
  double length_in = 4.5;                     // finger length (inches; the paper: 3, 4.5, 6, 8)
  std::string model = "SM-A";                 // finger model: SM-A, SM-B, SM-C or DM
  double E = 6.1e6, nu = 0.49, rho = 1000.0;  // neo-Hookean rubber (Pa, -, kg/m^3)
  double alpha = 180.0;                       // mass-proportional Rayleigh damping (1/s)
  double beta = 0.0;                          // stiffness-proportional Rayleigh damping (s)
  double impulse = 0.005;                     // tip impulse along -y (N s)
  double pulse_ms = 1.0;                      // half-sine pulse duration (ms)
  double duration = 0.3;                      // simulated time (s)
  // 4 mm radius x 1.65 mm NdFeB magnet (rho ~ 7500 kg/m^3): 0.622 g, as in the scene.
  double magnet_mass = 6.22e-4;  // kg
  double hourglass = 1.0;        // hex hourglass stiffness coefficient (-)
  double sample_every = 1e-4;    // time-history sampling (s)
  double fields_every = 0.01;    // field snapshots (s), 0 = none
  int threads = 1;               // element-loop threads
};

// The scene text of the preset (YAML, the layout of scenes/finger_impulse_4p5in.yaml)
// and its spec, parsed from that text so that it is resolved and checked exactly as a
// scene file (its text goes into the time history's attributes). Options outside
// their range are InvalidStudyInput naming the field.
std::string impulse_scene_text(const ImpulsePresetOptions& options);
SceneSpec impulse_scene(const ImpulsePresetOptions& options);

}  // namespace cosim::app
