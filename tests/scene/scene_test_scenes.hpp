#pragma once
// Scenes and helpers shared by the tests of src/scene (tests/scene/test_*.cpp): a
// grasp-like scene whose line numbers some tests depend on, the smallest valid scene,
// a box body with room for more lines, and the error expectations.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/scene/parser.hpp"

namespace cosim::app::scene_test {

// A grasp-like scene; line numbers matter for some tests below.
inline const char* const kScene = R"(description: test scene
simulation:
  end_time_s: 0.5
  threads: 2
fe_bodies:
  - name: finger_A
    mesh:
      finger: {model: DM, length_m: 0.1143}
    damping: {alpha: 160}
    placement:
      translation_m: [0.083, 0.0762, 0]
      euler_deg: [45, -11.25, 10]
    constraints:
      fixed: [root, "x<=0.001"]
    attach_to: {body: drum, node_set: root}
    point_masses:
      - {node_set: tip_center, mass_kg: 0.00062}
  - name: football
    mesh:
      ellipsoid: {semi_axes_m: [0.122, 0.066, 0.066], divisions: 4}
    material: {rho: 275}
    placement: {translation_m: [0.6855, 0.0508, 0.184]}
    constraints:
      symmetry_planes:
        - {normal: z, at_m: 0}
rigid_bodies:
  - name: drum
    shape: {cylinder: {radius_m: 0.083, half_height_m: 0.05}}
    type: kinematic
    motion:
      rotation:
        axis: [0, 2, 0]
        profile: {kind: step, levels_rpm: [[0.75, 20]]}
  - name: pallet
    shape: {box: {half_extents_m: [0.1, 0.005, 0.025]}}
    type: kinematic
    motion:
      translation:
        direction: [1, 0, 0]
        profile:
          levels: [[0, 0.457], [1.19, 0.254]]
contacts:
  - pair: [finger_A, football]
  - pair: [football, pallet]
    mu_static: 0.5
    mu_dynamic: 0.4
probes:
  - {name: tip, kind: finger_tip, body: finger_A}
  - {name: ball, kind: body_center, body: football}
  - {name: grip, kind: contact_force, pair: [football, finger_A]}
  - {name: energy, kind: energies}
  - {name: near, kind: point, body: football, nearest_to_m: [0.122, 0, 0]}
output:
  every_s: 0.001
  fields: {every_s: 0.01, bodies: [finger_A]}
)";

// The smallest valid scene.
inline const char* const kMinimal = "simulation:\n  end_time_s: 1\n";

// A box body and room for more lines; `tail` is appended (line 5 onwards).
inline std::string box_scene(const std::string& tail) {
  return "simulation: {end_time_s: 1}\n"                                      // 1
         "fe_bodies:\n"                                                       // 2
         "  - name: a\n"                                                      // 3
         "    mesh: {box: {lengths_m: [1, 1, 1], divisions: [1, 1, 1]}}\n" +  // 4
         tail;
}

inline SceneError parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no SceneError for:\n" << text;
  return SceneError("", 0, 0, "", "");
}

#define EXPECT_AT(error, line_, column_, key_)                 \
  do {                                                         \
    EXPECT_EQ((error).file(), "scene.yaml") << (error).what(); \
    EXPECT_EQ((error).line(), line_) << (error).what();        \
    EXPECT_EQ((error).column(), column_) << (error).what();    \
    EXPECT_EQ((error).key_path(), key_) << (error).what();     \
  } while (0)

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace cosim::app::scene_test
