#pragma once
// Tangent stiffness and lumped mass of an explicit Model at its reference state, for
// modal analysis and for checks of the explicit solver. The stiffness is exactly the
// derivative of Model::compute_internal_forces() at x = X, v = 0 (viscous terms, i.e.
// bulk viscosity, viscous hourglass control and Rayleigh beta, add no stiffness):
//  - hex8 (Flanagan & Belytschko 1981 uniform strain): K_e = V0 B^T C B with the mean
//    gradients b_a, plus the FB hourglass stiffness k sum_alpha gamma^alpha
//    (gamma^alpha)^T (x) I3;
//  - constant-strain tet4: K_e = V0 B^T C B;
//  - nodal-pressure tet4 (Bonet & Burton 1998): the deviatoric part V0 B^T C_dev B per
//    element plus, per node n, kappa V0_n g_n g_n^T with g_n = dJ_n/dx.
// C is the isotropic small-strain tensor with lambda = lame_lambda and
// mu = shear_modulus: the Neo-Hookean tangent at F = I (tau = 0 there, so there is no
// geometric stiffness) equals Hooke's law with the same mu and kappa.
#include <Eigen/SparseCore>
#include <vector>

#include "fe/model.hpp"

namespace cosim::fe {

// Symmetric 3n x 3n stiffness (N/m), DOF 3 * node + component, over all nodes (the
// constraints of the model are not applied: its null space holds the rigid motions).
Eigen::SparseMatrix<double> assemble_reference_stiffness(const Model& model);

// Lumped (diagonal) mass per DOF (kg), 3n entries, DOF 3 * node + component: the
// Model's nodal masses, i.e. row-sum element masses after mass scaling plus point
// masses. Requires model.initialize() (throws InvalidParameter("model", ...) before).
std::vector<double> lumped_mass_vector(const Model& model);

}  // namespace cosim::fe
