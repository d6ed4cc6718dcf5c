#pragma once
// The mean rigid motion of an FE body (fe::mean_rigid_velocity, fe/model.hpp) with the
// quantities it is made of, for whoever puts loads on that rigid motion.
#include <Eigen/Core>

#include "fe/model.hpp"

namespace cosim::fe {

// fe::mean_rigid_velocity's rigid motion with what it is made of: the total nodal mass,
// centre of mass x_cm, inertia tensor I_cm about it (kg m^2), and the velocity field
// (velocity.angular = I_cm^-1 L_cm, zero for a singular I_cm). A torque M is
// put on the body's rigid motion as the nodal forces f_i = m_i (I_cm^-1 M) x r_i,
// r_i = x_i - x_cm: they sum to zero, their moment about x_cm is I_cm I_cm^-1 M = M,
// and their power is M . w exactly (coupling/rolling_resistance.cpp).
struct NodalRigidBody {
  double mass = 0.0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  bool invertible = false;  // I_cm regular (not all nodes on a line)
  RigidVelocity velocity;   // centre = x_cm
};
NodalRigidBody nodal_rigid_body(const Model& model);

}  // namespace cosim::fe
