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
//    which are orthogonal to all linear fields. Two stiffness forms (HourglassForm):
//    the assumed-strain stabilisation (default, see assumed_strain_hourglass_gradient;
//    after Belytschko & Bindeman 1993, CMAME 105:225), exact in pure bending for
//    rectangular elements, and the FB isotropic spring (total-Lagrangian variant:
//    Joldes, Wittek & Miller 2009, Commun. Numer. Meth. Eng. 25:827); FB's viscous
//    form with either. Both are objective.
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
#include "fe/viscoelastic.hpp"

namespace cosim::fe {

// Parent coordinates of the C3D8 nodes and the four FB hourglass base vectors
// Gamma = {xi eta, eta zeta, zeta xi, xi eta zeta} evaluated at them.
inline constexpr double kHexParent[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                            {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
inline constexpr double kHourglassBase[4][8] = {{1, -1, 1, -1, 1, -1, 1, -1},
                                                {1, 1, -1, -1, -1, -1, 1, 1},
                                                {1, -1, -1, 1, -1, 1, 1, -1},
                                                {-1, 1, -1, 1, 1, -1, 1, -1}};

// Stiffness form of the hex8 hourglass control.
//   AssumedStrain       the stabilisation energy is the strain energy of the assumed
//                       strain field of the hourglass modes (Belytschko & Bindeman
//                       1993, the "quintessential bending / incompatible" idea):
//                       parasitic shear dropped, the strain components that an
//                       incompatible mode could relax left free, so a rectangular
//                       element in pure bending stores exactly E I kappa^2 / 2 per length
//                       (Wilson-Taylor incompatible modes give the same energy on
//                       parallelepipeds).
//   FlanaganBelytschko  isotropic spring per mode and direction,
//                       k = stiffness E V0 sum_a |b_a|^2 / 72 (Flanagan & Belytschko 1981).
enum class HourglassForm { AssumedStrain, FlanaganBelytschko };
const char* to_string(HourglassForm form);             // "assumed-strain" | "flanagan-belytschko"
HourglassForm parse_hourglass_form(const char* name);  // throws InvalidParameter

// Per-element data computed once from the reference configuration.
struct Hex8Reference {
  // Hot data first: the kernel reads only these (8 cache lines per element).
  double volume;       // V0 (m^3)
  double sum_grad_sq;  // sum_a b_a . b_a (1/m^2), scales the hourglass coefficients
  // grad4[a] = (b_a, 0) and gamma_t[a][m] = gamma^m_a, padded for 4-wide loops.
  alignas(32) double grad4[8][4];
  alignas(32) double gamma_t[8][4];
  // The same data in natural layouts, for assembly, tests and output (not the kernel).
  double grad[8][3];   // b_a (1/m)
  double gamma[4][8];  // FB hourglass vectors (-)
  // Assumed-strain form: the element's local axes (axes[i] = unit axis i, the columns
  // of the rotation of the polar decomposition of J0 = dX/dxi at the centre) and the
  // half-lengths a_i = |J0 e_i|.
  double axes[3][3];
  double half_length[3];  // (m)
};
struct Tet4Reference {
  double grad[4][3];    // grad0 N_a (1/m)
  double grad_t[3][4];  // the same, component-major: the kernel's layout
  double volume;        // V0 (m^3)
};

// b_a and V0 by exact 2x2x2 Gauss integration of dN/dX det J; throws nothing, returns
// volume <= 0 for inverted input (the caller reports it with the element id).
Hex8Reference make_hex8_reference(const double X[8][3]);
Tet4Reference make_tet4_reference(const double X[4][3]);

// Material and control constants of one element (already mass-scaled).
struct SolidElementConstants {
  double shear_modulus;        // mu (Pa)
  double lame_lambda;          // lambda (Pa)
  double bulk_modulus;         // kappa (Pa)
  double wave_speed;           // dilatational c at the element's (scaled) density (m/s)
  double density;              // rho (kg/m^3), after mass scaling
  double beta;                 // Rayleigh stiffness-proportional coefficient (s)
  BulkViscosity bulk;          // C0, C1
  double hourglass_stiffness;  // FB: k (N/m), per mode and direction; 0 for AssumedStrain
  double hourglass_damping;    // d (N s/m), per mode and direction (FB viscous form)
  HourglassForm hourglass_form;
  // AssumedStrain moduli, already times the stiffness coefficient: E, E / (1 - nu^2),
  // nu and 2 mu (Pa, -).
  double hourglass_youngs, hourglass_plane, hourglass_poisson, hourglass_two_mu;
  double mooney_c10, mooney_c01;  // Mooney-Rivlin C10, C01 (Pa); unused by the other laws
};

// Assumed-strain hourglass stabilisation (HourglassForm::AssumedStrain). Q[i][r] is the
// amplitude of the hourglass field u_i = Q[i][r] h_r(xi) along the element's local axis
// i for mode r (the rows of kHourglassBase: h_0 = xi eta, h_1 = eta zeta, h_2 = zeta xi,
// h_3 = xi eta zeta), with half-lengths a. Writes g = dU/dQ of the stored energy
//   U = sum_s (V/3) w_s + (V/9) sum_i (E/2 (Q[i][3] / a_i)^2 + mu/2 sum_{m != i} (Q[i][3] / a_m)^2),
// where for each linear factor xi_s of the bilinear modes (the in-plane axes m, n != s)
//   eps_mm = Q[m][n'] / a_m, eps_nn = Q[n][m'] / a_n, eps_mn = (Q[m][m'] / a_n + Q[n][n'] / a_m) / 2
// (r' the mode missing that axis' coordinate), and
//   w_s = E / (1 - nu^2) (eps_mm^2 + eps_nn^2 + 2 nu eps_mm eps_nn) / 2 + 2 mu eps_mn^2:
// the strains along xi_s (eps_ss, eps_sm) are left free, as an incompatible mode
// (1 - xi_s^2) would relax them, so the parasitic shear of bending carries nothing and
// the transverse stress vanishes (plane stress; for the trilinear mode uniaxial
// normal stress plus its shears). Belytschko & Bindeman 1993, CMAME 105:225, Sec. 4 (assumed strain fields
// with the quintessential bending modes); Belytschko, Liu & Moran 2000, Sec. 8.6.
// Pure bending check (beam along x, bending about y, one element through z): nodal
// u_x = -kappa x z gives Q[x][zeta xi] = -kappa a_x a_z and the anticlastic u_y =
// nu kappa y z gives Q[y][eta zeta] = nu kappa a_y a_z, so eps_xx = -kappa a_z,
// eps_yy = nu kappa a_z and w = E kappa^2 a_z^2 / 2: U = E kappa^2 a_z^2 V / 6, exactly
// int E kappa^2 z^2 / 2 dV. Returns U.
inline double assumed_strain_hourglass_gradient(const double Q[3][4], const double a[3], double volume,
                                                const SolidElementConstants& k, double g[3][4]) {
  // Column of the bilinear mode that lacks coordinate c: xi eta lacks zeta, ...
  constexpr int lacking[3] = {1, 2, 0};
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) g[i][r] = 0.0;
  const double c = volume / 3.0;
  for (int s = 0; s < 3; ++s) {
    const int m = (s + 1) % 3, n = (s + 2) % 3;
    const int rm = lacking[m], rn = lacking[n];  // d/dx_m of the mode lacking n is linear in xi_s
    const double e_mm = Q[m][rn] / a[m], e_nn = Q[n][rm] / a[n];
    const double e_mn = 0.5 * (Q[m][rm] / a[n] + Q[n][rn] / a[m]);
    const double s_mm = k.hourglass_plane * (e_mm + k.hourglass_poisson * e_nn);
    const double s_nn = k.hourglass_plane * (e_nn + k.hourglass_poisson * e_mm);
    const double t = c * k.hourglass_two_mu * e_mn;
    g[m][rn] += c * s_mm / a[m];
    g[n][rm] += c * s_nn / a[n];
    g[m][rm] += t / a[n];
    g[n][rn] += t / a[m];
  }
  // Trilinear mode: d u_i / dx_m = Q[i][3] xi_p xi_r / a_m. Per derivative direction m
  // the normal strain carries E (the lateral normal strains relaxed: no volumetric
  // locking at nu -> 0.5) and the shears eps_im = Q[i][3] / (2 a_m) carry 2 mu (no
  // incompatible mode relaxes a strain varying as xi_p xi_r).
  for (int i = 0; i < 3; ++i) {
    double shear = 0.0;
    for (int m = 0; m < 3; ++m)
      if (m != i) shear += 1.0 / (a[m] * a[m]);
    g[i][3] = volume / 9.0 * Q[i][3] * (k.hourglass_youngs / (a[i] * a[i]) + 0.5 * k.hourglass_two_mu * shear);
  }
  double energy = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) energy += 0.5 * Q[i][r] * g[i][r];
  return energy;
}

// Nodal arrays in the kernels are component-major, x[c][a] for component c of node
// a, which is how structure-of-arrays node data gathers, and lets the small matrix
// products below run on contiguous rows.
struct SolidElementResult {
  double force[3][8];            // internal force f_int[c][a] (N); M a = f_ext - f_int
  double elastic_energy = 0;     // V0 W(F) (J)
  double hourglass_energy = 0;   // 1/2 k sum |q|^2 (J)
  double viscous_power = 0;      // bulk viscosity + Rayleigh beta dissipation (W), >= 0
  double hourglass_power = 0;    // viscous hourglass dissipation (W), >= 0
  double stable_step = 0;        // critical step of Table 1 at the current geometry (s)
  double jacobian = 0;           // J = det F
  double von_mises_squared = 0;  // squared equivalent Cauchy stress (Pa^2)
  double pressure = 0;           // -tr(sigma)/3 (Pa)
};

namespace detail {

inline void load(const double p[][3], int a, Eigen::Vector3d& out) { out = {p[a][0], p[a][1], p[a][2]}; }

// Elastic Kirchhoff stress and energy density for the chosen model.
template <MaterialModel Model>
inline PointStress elastic_stress(const Mat3& F, double J, const SolidElementConstants& k) {
  if constexpr (Model == MaterialModel::LinearElastic) {
    (void)J;
    return linear_elastic_stress(F, k.shear_modulus, k.lame_lambda);
  } else if constexpr (Model == MaterialModel::MooneyRivlin) {
    return mooney_rivlin_stress(F, J, k.mooney_c10, k.mooney_c01, k.bulk_modulus);
  } else {
    return neo_hookean_stress(F, J, k.shear_modulus, k.bulk_modulus);
  }
}

// The deviatoric part alone (nodal-pressure tetrahedra), for the hyperelastic laws.
template <MaterialModel Model>
inline PointStress deviatoric_stress(const Mat3& F, double J, const SolidElementConstants& k) {
  static_assert(Model != MaterialModel::LinearElastic, "nodal-pressure elements need a hyperelastic law");
  if constexpr (Model == MaterialModel::MooneyRivlin)
    return mooney_rivlin_deviatoric_stress(F, J, k.mooney_c10, k.mooney_c01);
  else
    return neo_hookean_deviatoric_stress(F, J, k.shear_modulus);
}

// The Prony series (fe/viscoelastic.hpp) on the full hyperelastic stress: its
// isochoric energy is the energy less the volumetric kappa/2 (J - 1)^2 of both laws.
// Returns the branches' dissipation power density (0 without a series).
template <MaterialModel Model>
[[gnu::always_inline]] inline double add_prony_series(const Mat3& F, const Mat3& Fdot, double J,
                                                      const SolidElementConstants& k, const ViscoelasticPoint* visco,
                                                      PointStress& elastic) {
  if constexpr (Model == MaterialModel::LinearElastic) {
    (void)F, (void)Fdot, (void)J, (void)k, (void)visco, (void)elastic;
    return 0.0;
  } else {
    if (visco == nullptr) return 0.0;
    const double iso = elastic.energy_density - neo_hookean_volumetric_energy(J, k.bulk_modulus);
    return apply_prony_series(F, Fdot, iso, *visco, elastic);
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
[[gnu::always_inline]] inline Mat3 first_piola(const Mat3& F, const Mat3& Fdot, double J,
                                               double Le_of_volume_area_ratio, const SolidElementConstants& k,
                                               SolidElementResult& out, double volume0, const PointStress& elastic) {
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
[[gnu::always_inline]] inline bool hex8_internal_force(const Hex8Reference& ref, const double (*__restrict x)[8],
                                                       const double (*__restrict v)[8], const SolidElementConstants& k,
                                                       SolidElementResult& out,
                                                       const ViscoelasticPoint* visco = nullptr) {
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
  // Hourglass rates only matter with viscous hourglass control, beta damping or a
  // relaxing stabilisation (a Prony series).
  const bool hourglass_rates = k.hourglass_damping != 0.0 || k.beta != 0.0 || visco != nullptr;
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
  PointStress elastic = detail::elastic_stress<Model>(F, J, k);
  const double prony_power = detail::add_prony_series<Model>(F, Fdot, J, k, visco, elastic);
  out.elastic_energy = ref.volume * elastic.energy_density;
  const Mat3 P = ref.volume * detail::first_piola<Model>(F, Fdot, J, Le, k, out, ref.volume, elastic);
  out.viscous_power += ref.volume * prony_power;

  // f_a = V0 P b_a; rows of the component-major output are contiguous over nodes.
  alignas(32) double f[3][8];
  for (int i = 0; i < 3; ++i) {
    const double p0 = P(i, 0), p1 = P(i, 1), p2 = P(i, 2);
    for (int a = 0; a < 8; ++a) f[i][a] = p0 * ref.grad4[a][0] + p1 * ref.grad4[a][1] + p2 * ref.grad4[a][2];
  }

  // Hourglass: q^alpha = sum_a gamma^alpha_a x_a (the reference part vanishes since
  // gamma is orthogonal to X), qdot likewise from v.
  double stored = 0.0, qdot2 = 0.0;
  if (k.hourglass_form == HourglassForm::FlanaganBelytschko) {
    // FB: force gamma_a (k q + d' qdot), d' = d + beta k.
    const double d_total = k.hourglass_damping + k.beta * k.hourglass_stiffness;
    if (visco != nullptr) {
      // The springs relax with the material (apply_prony_to_hourglass).
      double spring[3][4];
      for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 4; ++m) {
          stored += q[i][m] * q[i][m];
          spring[i][m] = k.hourglass_stiffness * q[i][m];
        }
      double energy = 0.5 * k.hourglass_stiffness * stored;
      out.viscous_power += apply_prony_to_hourglass(spring, qd, energy, *visco);
      for (int i = 0; i < 3; ++i) {
        double r[4];
        for (int m = 0; m < 4; ++m) {
          qdot2 += qd[i][m] * qd[i][m];
          r[m] = spring[i][m] + d_total * qd[i][m];
        }
        for (int a = 0; a < 8; ++a)
          f[i][a] +=
              ref.gamma_t[a][0] * r[0] + ref.gamma_t[a][1] * r[1] + ref.gamma_t[a][2] * r[2] + ref.gamma_t[a][3] * r[3];
      }
      out.hourglass_energy = energy;
    } else {
      for (int i = 0; i < 3; ++i) {
        double r[4];
        for (int m = 0; m < 4; ++m) {
          stored += q[i][m] * q[i][m];
          qdot2 += qd[i][m] * qd[i][m];
          r[m] = k.hourglass_stiffness * q[i][m] + d_total * qd[i][m];
        }
        for (int a = 0; a < 8; ++a)
          f[i][a] +=
              ref.gamma_t[a][0] * r[0] + ref.gamma_t[a][1] * r[1] + ref.gamma_t[a][2] * r[2] + ref.gamma_t[a][3] * r[3];
      }
      out.hourglass_energy = 0.5 * k.hourglass_stiffness * stored;
    }
    out.hourglass_power = k.hourglass_damping * qdot2;
    out.viscous_power += k.beta * k.hourglass_stiffness * qdot2;
  } else {
    // Assumed strain: the hourglass vectors pulled back to the reference, p = F^-1 q
    // (objective: (R F)^-1 R q = F^-1 q, and zero for every affine motion), in the
    // element's local axes, Q = A^T p / 8 (u = Q h has nodal values Q Gamma_a, and
    // sum_a Gamma_a^2 = 8). U(Q) is an exact potential: with dp = F^-1 sum_a dx_a
    // (gamma_a - b_a . p) the force is f_a = sum_r h_r (gamma^r_a - b_a . p_r),
    // h_r = F^-T A dU/dQ_r / 8. Beta damping: the same map of dU/dQ at Qdot, times beta
    // (gamma_a part only: a viscous force). FB's viscous form d qdot is added as is.
    const Mat3 Finv = F.inverse();
    double Q[3][4], g[3][4], p[4][3];
    for (int r = 0; r < 4; ++r) {
      const Eigen::Vector3d pr = Finv * Eigen::Vector3d(q[0][r], q[1][r], q[2][r]);
      for (int i = 0; i < 3; ++i) p[r][i] = pr[i];
      for (int i = 0; i < 3; ++i)
        Q[i][r] = 0.125 * (ref.axes[i][0] * pr[0] + ref.axes[i][1] * pr[1] + ref.axes[i][2] * pr[2]);
    }
    out.hourglass_energy = assumed_strain_hourglass_gradient(Q, ref.half_length, ref.volume, k, g);
    // Amplitude rates Qdot = A^T F^-1 qdot / 8 (the pull-back's own rate left out), for
    // beta damping and for a relaxing stabilisation.
    double Qd[3][4];
    if (k.beta != 0.0 || visco != nullptr)
      for (int r = 0; r < 4; ++r) {
        const Eigen::Vector3d pr = Finv * Eigen::Vector3d(qd[0][r], qd[1][r], qd[2][r]);
        for (int i = 0; i < 3; ++i)
          Qd[i][r] = 0.125 * (ref.axes[i][0] * pr[0] + ref.axes[i][1] * pr[1] + ref.axes[i][2] * pr[2]);
      }
    // The stabilisation relaxes with the material (apply_prony_to_hourglass).
    if (visco != nullptr) out.viscous_power += apply_prony_to_hourglass(g, Qd, out.hourglass_energy, *visco);
    double gd[3][4] = {};
    double beta_power = 0.0;
    if (k.beta != 0.0)
      beta_power = 2.0 * k.beta * assumed_strain_hourglass_gradient(Qd, ref.half_length, ref.volume, k, gd);
    for (int r = 0; r < 4; ++r) {
      Eigen::Vector3d dUdp = Eigen::Vector3d::Zero(), dDdp = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d axis(ref.axes[i][0], ref.axes[i][1], ref.axes[i][2]);
        dUdp += 0.125 * g[i][r] * axis;
        dDdp += 0.125 * k.beta * gd[i][r] * axis;
      }
      const Eigen::Vector3d h = Finv.transpose() * dUdp, hd = Finv.transpose() * dDdp;
      for (int a = 0; a < 8; ++a) {
        const double w =
            ref.gamma_t[a][r] - (ref.grad4[a][0] * p[r][0] + ref.grad4[a][1] * p[r][1] + ref.grad4[a][2] * p[r][2]);
        for (int i = 0; i < 3; ++i) f[i][a] += h[i] * w + hd[i] * ref.gamma_t[a][r];
      }
    }
    if (k.hourglass_damping != 0.0)
      for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 4; ++m) {
          qdot2 += qd[i][m] * qd[i][m];
          for (int a = 0; a < 8; ++a) f[i][a] += ref.gamma_t[a][m] * k.hourglass_damping * qd[i][m];
        }
    out.hourglass_power = k.hourglass_damping * qdot2;
    out.viscous_power += beta_power;
  }
  std::memcpy(out.force, f, sizeof f);
  return true;
}

namespace detail {
// F = sum_a x_a (x) grad0 N_a and Fdot likewise, for the constant-strain tet.
inline void tet4_gradients(const Tet4Reference& ref, const double x[3][4], const double v[3][4], Mat3& F, Mat3& Fdot) {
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
      out.force[i][a] = ref.volume * (P(i, 0) * ref.grad[a][0] + P(i, 1) * ref.grad[a][1] + P(i, 2) * ref.grad[a][2]);
}
}  // namespace detail

// Constant-strain tet4. With `nodal_pressure` >= 0 ... see tet4_internal_force_anp.
template <MaterialModel Model>
[[gnu::always_inline]] inline bool tet4_internal_force(const Tet4Reference& ref, const double x[3][4],
                                                       const double v[3][4], const SolidElementConstants& k,
                                                       SolidElementResult& out,
                                                       const ViscoelasticPoint* visco = nullptr) {
  Mat3 F, Fdot;
  detail::tet4_gradients(ref, x, v, F, Fdot);
  const double J = F.determinant();
  out.jacobian = J;
  if (!(J > 0.0)) return false;
  // Table 1: Le = minimum altitude = 3 V / largest face area.
  const double Le = 3.0 * J * ref.volume / tet4_max_face_area(x);
  PointStress elastic = detail::elastic_stress<Model>(F, J, k);
  const double prony_power = detail::add_prony_series<Model>(F, Fdot, J, k, visco, elastic);
  out.elastic_energy = ref.volume * elastic.energy_density;
  const Mat3 P = detail::first_piola<Model>(F, Fdot, J, Le, k, out, ref.volume, elastic);
  out.viscous_power += ref.volume * prony_power;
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
// stress of the hyperelastic law from the element's own F plus the element average of
// the nodal pressures p_n = kappa (J_n - 1), J_n = V_n / V0_n over the nodal patches.
// The volumetric energy is stored per node by the caller, so elastic_energy holds
// the deviatoric part only. The force is the exact gradient of that total energy.
template <MaterialModel Model>
inline bool tet4_nodal_pressure_force(const Tet4Reference& ref, const double x[3][4], const double v[3][4],
                                      double element_pressure, const SolidElementConstants& k, SolidElementResult& out,
                                      const ViscoelasticPoint* visco = nullptr) {
  Mat3 F, Fdot;
  detail::tet4_gradients(ref, x, v, F, Fdot);
  const double J = F.determinant();
  out.jacobian = J;
  if (!(J > 0.0)) return false;
  const double Le = 3.0 * J * ref.volume / tet4_max_face_area(x);
  PointStress elastic = detail::deviatoric_stress<Model>(F, J, k);
  // The series acts on the element's own (isochoric) stress, before the nodal pressure.
  const double prony_power =
      visco == nullptr ? 0.0 : apply_prony_series(F, Fdot, elastic.energy_density, *visco, elastic);
  out.elastic_energy = ref.volume * elastic.energy_density;
  elastic.kirchhoff.diagonal().array() += J * element_pressure;  // tau_vol = J p I
  const Mat3 P = detail::first_piola<Model>(F, Fdot, J, Le, k, out, ref.volume, elastic);
  out.viscous_power += ref.volume * prony_power;
  detail::tet4_nodal_forces(ref, P, out);
  out.hourglass_energy = 0.0;
  out.hourglass_power = 0.0;
  return true;
}

}  // namespace cosim::fe
