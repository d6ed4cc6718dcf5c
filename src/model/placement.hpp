#pragma once
// Placement of a body's local frame in the world: x_world = R x_local + t.
#include <Eigen/Core>

#include "src/scene/spec.hpp"

namespace cosim::app {

// R of a placement or pose (SceneSpec: R = Rz Ry Rx for Euler angles, R = R_n ... R_1
// for a rotation sequence).
Eigen::Matrix3d rotation_of(const PlacementSpec& placement);
inline Eigen::Vector3d to_vector(const Vec3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace cosim::app
