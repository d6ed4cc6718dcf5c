#pragma once
// Element kernels for solids: free functions on fixed-size arrays that know nothing
// about meshes (gather -> kernel -> scatter, as in LULESH's IntegrateStressForElems).
//
// Formulation: total Lagrangian, one integration point.
//  - hex8: Flanagan & Belytschko (1981, IJNME 17:679) uniform-strain hexahedron. The
//    mean gradient b_a = (1/V0) int dN_a/dX dV is taken in the reference
//    configuration, so F = sum_a x_a (x) b_a is exact for every affine motion (patch
//    test) and the nodal force is f_a = V0 P b_a. Hourglass modes are controlled by
//    the FB hourglass vectors gamma^alpha_a = Gamma^alpha_a - (Gamma^alpha . X) b_a,
//    which are orthogonal to all linear fields, with a stiffness form and a viscous
//    form (total-Lagrangian variant: Joldes, Wittek & Miller 2009, Commun. Numer.
//    Meth. Eng. 25:827). Both forms are objective: a rigid motion is linear in X.
//  - tet4: constant-strain tetrahedron, f_a = V0 P grad0 N_a; optionally with the
//    pressure averaged over the nodes (Bonet & Burton 1998, Commun. Numer. Meth. Eng.
//    14:437) so that nu -> 0.5 does not lock.
//  Viscous stresses (bulk viscosity, stiffness-proportional Rayleigh damping) use the
//  rate of deformation D = sym(Fdot F^-1).
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstring>

#include "fe/geometry.hpp"
#include "fe/material.hpp"
#include "fe/stable_time_step.hpp"

namespace cosim::fe {

// Parent coordinates of the C3D8 nodes and the four FB hourglass base vectors
// Gamma = {xi eta, eta zeta, zeta xi, xi eta zeta} evaluated at them.
inline constexpr double kHexParent[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                            {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
inline constexpr double kHourglassBase[4][8] = {{1, -1, 1, -1, 1, -1, 1, -1},
                                                {1, 1, -1, -1, -1, -1, 1, 1},
                                                {1, -1, -1, 1, -1, 1, 1, -1},
                                                {-1, 1, -1, 1, 1, -1, 1, -1}};

// Per-element data computed once from the reference configuration.
struct Hex8Reference {
  // Hot data first: the kernel reads only these (8 cache lines per element).
  double volume;          // V0 (m^3)
  double sum_grad_sq;     // sum_a b_a . b_a (1/m^2), scales the hourglass coefficients
  // grad4[a] = (b_a, 0) and gamma_t[a][m] = gamma^m_a, padded for 4-wide loops.
  alignas(32) double grad4[8][4];
  alignas(32) double gamma_t[8][4];
  // The same data in natural layouts, for assembly, tests and output (not the kernel).
  double grad[8][3];      // b_a (1/m)
  double gamma[4][8];     // FB hourglass vectors (-)
};
struct Tet4Reference {
  double grad[4][3];    // grad0 N_a (1/m)
  double grad_t[3][4];  // the same, component-major: the kernel's layout
  double volume;      // V0 (m^3)
};

// b_a and V0 by exact 2x2x2 Gauss integration of dN/dX det J; throws nothing, returns
// volume <= 0 for inverted input (the caller reports it with the element id).
Hex8Reference make_hex8_reference(const double X[8][3]);
Tet4Reference make_tet4_reference(const double X[4][3]);

// Material and control constants of one element (already mass-scaled).
struct SolidElementConstants {
  double shear_modulus;     // mu (Pa)
  double lame_lambda;       // lambda (Pa)
  double bulk_modulus;      // kappa (Pa)
  double wave_speed;        // dilatational c at the element's (scaled) density (m/s)
  double density;           // rho (kg/m^3), after mass scaling
  double beta;              // Rayleigh stiffness-proportional coefficient (s)
  BulkViscosity bulk;       // C0, C1
  double hourglass_stiffness;  // k (N/m), per mode and direction
  double hourglass_damping;    // d (N s/m), per mode and direction
};

// Nodal arrays in the kernels are component-major, x[c][a] for component c of node
// a, which is how structure-of-arrays node data gathers, and lets the small matrix
// products below run on contiguous rows.
struct SolidElementResult {
  double force[3][8];        // internal force f_int[c][a] (N); M a = f_ext - f_int
  double elastic_energy = 0;    // V0 W(F) (J)
  double hourglass_energy = 0;  // 1/2 k sum |q|^2 (J)
  double viscous_power = 0;     // bulk viscosity + Rayleigh beta dissipation (W), >= 0
  double hourglass_power = 0;   // viscous hourglass dissipation (W), >= 0
  double stable_step = 0;       // critical step of Table 1 at the current geometry (s)
  double jacobian = 0;          // J = det F
  double von_mises_squared = 0; // squared equivalent Cauchy stress (Pa^2)
  double pressure = 0;          // -tr(sigma)/3 (Pa)
};

namespace detail {

inline void load(const double p[][3], int a, Eigen::Vector3d& out) { out = {p[a][0], p[a][1], p[a][2]}; }

// Elastic Kirchhoff stress and energy density for the chosen model.
template <MaterialModel Model>
inline PointStress elastic_stress(const Mat3& F, double J, const SolidElementConstants& k) {
  if constexpr (Model == MaterialModel::LinearElastic) {
    (void)J;
    return linear_elastic_stress(F, k.shear_modulus, k.lame_lambda);
  } else {
    return neo_hookean_stress(F, J, k.shear_modulus, k.bulk_modulus);
  }
}

// Viscous Cauchy stress: bulk viscosity pressure q (LS-DYNA Theory Manual, sec. 18:
// q = rho Le (C0 Le tr(D)^2 - C1 c tr(D)) for tr(D) < 0) and the Rayleigh beta term
// beta C:D, which makes the damping matrix exactly beta K in the linear range.
inline Mat3 viscous_cauchy_stress(const Mat3& D, double Le, const SolidElementConstants& k) {
  const double trD = D.trace();
  Mat3 sigma = k.beta * (k.lame_lambda * trD * Mat3::Identity() + 2.0 * k.shear_modulus * D);
  if (trD < 0.0) {
    const double q = k.density * Le * (k.bulk.quadratic * Le * trD * trD - k.bulk.linear * k.wave_speed * trD);
    sigma.diagonal().array() -= q;
  }
  return sigma;
}

// Stable step of a solid with bulk viscosity (Table 1) reduced for stiffness
// damping: dt = dt_c (sqrt(1 + xi^2) - xi), xi = beta / dt_c (Belytschko, Liu & Moran,
// Nonlinear Finite Elements, 2000, eq. 6.2.29 with omega_max = 2 / dt_c).
inline double damped_solid_step(double Le, double trD, const SolidElementConstants& k) {
  const double q = bulk_viscosity_speed(Le, k.wave_speed, trD, k.bulk);
  // Q = 0 (no compression) is the common case: dt = Le / c without the square root.
  const double dt = q == 0.0 ? Le / k.wave_speed : solid_critical_time_step(Le, k.wave_speed, q);
  if (k.beta == 0.0) return dt;
  const double xi = k.beta / dt;
  return dt * (std::sqrt(1.0 + xi * xi) - xi);
}

// Stores the squared von Mises stress (the square root is taken only when read).
[[gnu::always_inline]] inline void finish_stress_measures(const Mat3& tau, double J, SolidElementResult& out) {
  const Mat3 sigma = tau / J;
  const double p = sigma.trace() / 3.0;
  const Mat3 s = sigma - p * Mat3::Identity();
  out.von_mises_squared = 1.5 * s.cwiseProduct(s).sum();
  out.pressure = -p;
}

// Common part of both element types: from F and Fdot, the first Piola stress P
// (elastic + viscous) and the stress measures. Returns P.
template <MaterialModel Model>
[[gnu::always_inline]] inline Mat3 first_piola(const Mat3& F, const Mat3& Fdot, double J, double Le_of_volume_area_ratio,
                        const SolidElementConstants& k, SolidElementResult& out, double volume0,
                        const PointStress& elastic) {
  Mat3 P;
  if constexpr (Model == MaterialModel::LinearElastic) {
    // Small strain: P = sigma, D = sym(Fdot).
    const Mat3 D = 0.5 * (Fdot + Fdot.transpose());
    const Mat3 sigma_v = viscous_cauchy_stress(D, Le_of_volume_area_ratio, k);
    P = elastic.kirchhoff + sigma_v;
    out.viscous_power = volume0 * sigma_v.cwiseProduct(D).sum();
    out.stable_step = damped_solid_step(Le_of_volume_area_ratio, D.trace(), k);
    finish_stress_measures(elastic.kirchhoff, 1.0, out);
  } else {
    const Mat3 Finv = F.inverse();
    if (k.beta != 0.0) {
      const Mat3 L = Fdot * Finv;
      const Mat3 D = 0.5 * (L + L.transpose());
      const Mat3 tau_v = J * viscous_cauchy_stress(D, Le_of_volume_area_ratio, k);
      P = (elastic.kirchhoff + tau_v) * Finv.transpose();
      out.viscous_power = volume0 * tau_v.cwiseProduct(D).sum();
      out.stable_step = damped_solid_step(Le_of_volume_area_ratio, D.trace(), k);
    } else {
      // Without beta only the bulk viscosity pressure can act, and it needs only
      // tr D = tr(Fdot F^-1) = Fdot : F^-T: the same stress as the general branch
      // at a fraction of the cost (this is the common case).
      const double trD = Fdot.cwiseProduct(Finv.transpose()).sum();
      Mat3 tau = elastic.kirchhoff;
      out.viscous_power = 0.0;
      if (trD < 0.0) {
        const double Le = Le_of_volume_area_ratio;
        const double q = k.density * Le * (k.bulk.quadratic * Le * trD * trD - k.bulk.linear * k.wave_speed * trD);
        tau.diagonal().array() -= J * q;
        out.viscous_power = -volume0 * J * q * trD;  // tau_v : D with tau_v = -J q I
      }
      P = tau * Finv.transpose();
      out.stable_step = damped_solid_step(Le_of_volume_area_ratio, trD, k);
    }
    finish_stress_measures(elastic.kirchhoff, J, out);
  }
  return P;
}

}  // namespace detail

// One-point hex8 with FB hourglass control. x, v: current nodal positions and
// velocities (v at t - dt/2), component-major. Returns false (out.jacobian <= 0) for
// an inverted element without computing forces.
template <MaterialModel Model>
inline bool hex8_internal_force(const Hex8Reference& ref, const double (*__restrict x)[8],
                                const double (*__restrict v)[8], const SolidElementConstants& k,
                                SolidElementResult& out) {
  // F = sum_a x_a (x) b_a and Fdot likewise, with the node loop outermost: nine
  // independent accumulators the compiler keeps in registers. The force is built in
  // a local array (no aliasing with the inputs) and copied out once.
  // Rows of F (and Fdot, and the hourglass amplitudes) accumulate 4-wide over the
  // padded reference arrays: vector multiply-adds without reductions.
  alignas(32) double Fr[3][4] = {}, Fdr[3][4] = {}, q[3][4] = {}, qd[3][4] = {};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) {
      const double xa = x[i][a], va = v[i][a];
      for (int j = 0; j < 4; ++j) {
        Fr[i][j] += xa * ref.grad4[a][j];
        Fdr[i][j] += va * ref.grad4[a][j];
        q[i][j] += xa * ref.gamma_t[a][j];
      }
    }
  // Hourglass rates only matter with viscous hourglass control or beta damping.
  const bool hourglass_rates = k.hourglass_damping != 0.0 || k.beta != 0.0;
  if (hourglass_rates)
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) qd[i][j] += v[i][a] * ref.gamma_t[a][j];
  Mat3 F, Fdot;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      F(i, j) = Fr[i][j];
      Fdot(i, j) = Fdr[i][j];
    }
  const double J = F.determinant();
  out.jacobian = J;
  if (!(J > 0.0)) return false;

  // Table 1: Le = V / A_max at the current geometry, V = J V0.
  const double Le = J * ref.volume / hex8_max_face_area(x);
  const PointStress elastic = detail::elastic_stress<Model>(F, J, k);
  out.elastic_energy = ref.volume * elastic.energy_density;
  const Mat3 P = ref.volume * detail::first_piola<Model>(F, Fdot, J, Le, k, out, ref.volume, elastic);

  // f_a = V0 P b_a; rows of the component-major output are contiguous over nodes.
  alignas(32) double f[3][8];
  for (int i = 0; i < 3; ++i) {
    const double p0 = P(i, 0), p1 = P(i, 1), p2 = P(i, 2);
    for (int a = 0; a < 8; ++a) f[i][a] = p0 * ref.grad4[a][0] + p1 * ref.grad4[a][1] + p2 * ref.grad4[a][2];
  }

  // Hourglass: q^alpha = sum_a gamma^alpha_a x_a (the reference part vanishes since
  // gamma is orthogonal to X), qdot likewise from v. Force gamma_a (k q + d' qdot).
  const double d_total = k.hourglass_damping + k.beta * k.hourglass_stiffness;
  double stored = 0.0, qdot2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    double r[4];
    for (int m = 0; m < 4; ++m) {
      stored += q[i][m] * q[i][m];
      qdot2 += qd[i][m] * qd[i][m];
      r[m] = k.hourglass_stiffness * q[i][m] + d_total * qd[i][m];
    }
    for (int a = 0; a < 8; ++a)
      f[i][a] += ref.gamma_t[a][0] * r[0] + ref.gamma_t[a][1] * r[1] + ref.gamma_t[a][2] * r[2] + ref.gamma_t[a][3] * r[3];
  }
  std::memcpy(out.force, f, sizeof f);
  out.hourglass_energy = 0.5 * k.hourglass_stiffness * stored;
  out.hourglass_power = k.hourglass_damping * qdot2;
  out.viscous_power += k.beta * k.hourglass_stiffness * qdot2;
  return true;
}

namespace detail {
// F = sum_a x_a (x) grad0 N_a and Fdot likewise, for the constant-strain tet.
inline void tet4_gradients(const Tet4Reference& ref, const double x[3][4], const double v[3][4], Mat3& F,
                           Mat3& Fdot) {
  F.setZero();
  Fdot.setZero();
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        F(i, j) += x[i][a] * ref.grad[a][j];
        Fdot(i, j) += v[i][a] * ref.grad[a][j];
      }
}
// f_a = V0 P grad0 N_a.
inline void tet4_nodal_forces(const Tet4Reference& ref, const Mat3& P, SolidElementResult& out) {
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i)
      out.force[i][a] = ref.volume * (P(i, 0) * ref.grad[a][0] + P(i, 1) * ref.grad[a][1] +
                                      P(i, 2) * ref.grad[a][2]);
}
}  // namespace detail

// Constant-strain tet4. With `nodal_pressure` >= 0 ... see tet4_internal_force_anp.
template <MaterialModel Model>
inline bool tet4_internal_force(const Tet4Reference& ref, const double x[3][4], const double v[3][4],
                                const SolidElementConstants& k, SolidElementResult& out) {
  Mat3 F, Fdot;
  detail::tet4_gradients(ref, x, v, F, Fdot);
  const double J = F.determinant();
  out.jacobian = J;
  if (!(J > 0.0)) return false;
  // Table 1: Le = minimum altitude = 3 V / largest face area.
  const double Le = 3.0 * J * ref.volume / tet4_max_face_area(x);
  const PointStress elastic = detail::elastic_stress<Model>(F, J, k);
  out.elastic_energy = ref.volume * elastic.energy_density;
  const Mat3 P = detail::first_piola<Model>(F, Fdot, J, Le, k, out, ref.volume, elastic);
  detail::tet4_nodal_forces(ref, P, out);
  out.hourglass_energy = 0.0;
  out.hourglass_power = 0.0;
  return true;
}

// Volume ratio J of a tet4 at the current positions (first pass of the nodal
// pressure tet).
inline double tet4_jacobian(const Tet4Reference& ref, const double x[3][4]) {
  Mat3 F = Mat3::Zero();
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += x[i][a] * ref.grad[a][j];
  return F.determinant();
}

// Nodal-averaged pressure tet4 (Bonet & Burton 1998), second pass: the deviatoric
// Neo-Hookean stress from the element's own F plus the element average of the
// nodal pressures p_n = kappa (J_n - 1), J_n = V_n / V0_n over the nodal patches.
// The volumetric energy is stored per node by the caller, so elastic_energy holds
// the deviatoric part only. The force is the exact gradient of that total energy.
inline bool tet4_nodal_pressure_force(const Tet4Reference& ref, const double x[3][4],
                                      const double v[3][4], double element_pressure,
                                      const SolidElementConstants& k, SolidElementResult& out) {
  Mat3 F, Fdot;
  detail::tet4_gradients(ref, x, v, F, Fdot);
  const double J = F.determinant();
  out.jacobian = J;
  if (!(J > 0.0)) return false;
  const double Le = 3.0 * J * ref.volume / tet4_max_face_area(x);
  PointStress elastic = neo_hookean_deviatoric_stress(F, J, k.shear_modulus);
  out.elastic_energy = ref.volume * elastic.energy_density;
  elastic.kirchhoff.diagonal().array() += J * element_pressure;  // tau_vol = J p I
  const Mat3 P = detail::first_piola<MaterialModel::NeoHookean>(F, Fdot, J, Le, k, out, ref.volume, elastic);
  detail::tet4_nodal_forces(ref, P, out);
  out.hourglass_energy = 0.0;
  out.hourglass_power = 0.0;
  return true;
}

}  // namespace cosim::fe
