#pragma once
// The scene the checkpoint tests share: a rubber cube carried by a kinematic pallet
// (friction sticking under gravity tilted by atan 0.1) with a dynamic ball resting on
// it, so that a checkpoint holds FE state, friction springs and a rigid body.
// carried_cube_scene(head, tail): `head` (the simulation line) + the bodies, contacts
// and probes + `tail` (analysis, output).
#include <string>

namespace cosim::test {

inline std::string carried_cube_scene(const std::string& head, const std::string& tail) {
  return head + R"(fe_bodies:
  - name: cube
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [-0.005, 0, -0.005]}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    damping: {alpha: 300}
rigid_bodies:
  - name: pallet
    type: kinematic
    shape: {box: {half_extents_m: [0.02, 0.002, 0.02]}}
    pose: {translation_m: [0, -0.002, 0]}
    motion: {translation: {direction: [1, 0, 0], profile: {kind: step, levels: [[0, 0.002]]}}}
  - name: ball
    type: dynamic
    shape: {ellipsoid: {semi_axes_m: [0.003, 0.003, 0.003]}}
    mass_kg: 0.0002
    pose: {translation_m: [0, 0.0130, 0]}
contacts:
  - {name: floor, pair: [cube, pallet], damping_ratio: 1.0}
  - {name: ball, pair: [cube, ball], damping_ratio: 1.0}
probes:
  - {name: cube_center, kind: body_center, body: cube}
  - {name: ball_center, kind: body_center, body: ball}
  - {name: floor_force, kind: contact_force, pair: [cube, pallet]}
  - {name: energy, kind: energies}
)" + tail;
}

}  // namespace cosim::test
