#pragma once
// Finite-strain viscoelasticity: a Prony series on the isochoric stress of the
// hyperelastic laws (Simo 1987, CMAME 60:153; Simo & Hughes, Computational
// Inelasticity, 1998, sec. 10.3; Holzapfel, Nonlinear Solid Mechanics, 2000,
// sec. 6.10; LS-DYNA's MAT_077 with viscoelastic constants is the same model).
//
// With S0 the isochoric second Piola-Kirchhoff stress of the instantaneous law (the
// material's E, or C10 and C01), each term i is a Maxwell branch whose non-equilibrium
// stress Q_i follows
//   dQ_i/dt + Q_i / tau_i = g_i dS0/dt,
// and the stress is S = S_vol + (1 - sum g) S0 + sum Q_i. A sudden deformation gives
// Q_i = g_i S0 (the instantaneous law); held, Q_i decays to zero and the isochoric
// stress to (1 - sum g) S0: in small strain the relaxation modulus
//   G(t) / G0 = 1 - sum g_i (1 - exp(-t / tau_i)).
// Update over a step dt (Simo & Hughes eq. 10.3.13; exact for S0 linear in time over
// the step):
//   Q_i^{n+1} = exp(-dt / tau_i) Q_i^n + g_i (1 - exp(-dt / tau_i)) / (dt / tau_i) (S0^{n+1} - S0^n).
// The volumetric response stays elastic, unless a term is `volumetric`: it then
// follows the whole elastic stress S0_iso + S0_vol (the frequency-range damping's
// terms, fe/frequency_range_damping.hpp, so that a compressible solid is damped in its
// volumetric strain too). Energy: the branches store, in the
// small-strain reading of a branch of shear modulus g_i mu, psi_i = Q_i : Q_i / (4 g_i mu),
// (plus tr(Q_i)^2 / (18 g_i kappa) for a term on the whole stress), which is counted in
// the internal energy; what the branches take in beyond that,
// sum Q_i : dE/dt - d(sum psi_i)/dt, is the viscous dissipation (booked with the
// damping energy), so internal plus dissipated energy equal the stress work whatever
// psi's approximation.
//
// Per element the state is S0 of the last step, Q_i and the branches' energy density,
// advanced only by the evaluation that ends a step (`commit`); the step estimate's and
// the stiffness checks' evaluations read it without changing it.
#include <Eigen/LU>
#include <vector>

#include "fe/material.hpp"

namespace cosim::fe {

// Doubles per element: for the stress, S0_iso and S0_vol of the last step (6 each,
// Voigt order xx yy zz xy yz zx), Q_i (6 each) and the branches' energy density psi
// (1); then for the hex's hourglass stabilisation, G0 of the last step (12), H_i (12
// each) and the branches' energy (1).
inline constexpr int viscoelastic_stress_state_size(int terms) { return 6 * (terms + 2) + 1; }
inline constexpr int viscoelastic_state_size(int terms) {
  return viscoelastic_stress_state_size(terms) + 12 * (terms + 1) + 1;
}

// The per-step constants of one block's series.
struct ViscoelasticStep {
  int terms = 0;
  double g[kMaxPronyTerms] = {};       // g_i (-)
  double decay[kMaxPronyTerms] = {};   // exp(-dt / tau_i)
  double weight[kMaxPronyTerms] = {};  // g_i (1 - exp(-dt / tau_i)) / (dt / tau_i); g_i at dt = 0
  // Branch energy psi_i = dev(Q_i) : dev(Q_i) / (4 g_i mu) + tr(Q_i)^2 / (18 g_i kappa)
  // (the small-strain energy of a branch of shear modulus g_i mu and bulk modulus
  // g_i kappa; the second part for volumetric terms only); 0 for g_i = 0.
  double deviatoric_compliance[kMaxPronyTerms] = {};  // 1 / (4 g_i mu) (m^3/J)
  double volumetric_compliance[kMaxPronyTerms] = {};  // 1 / (18 g_i kappa) (m^3/J)
  bool volumetric[kMaxPronyTerms] = {};               // the term acts on the whole stress
  double g_sum_iso = 0.0, g_sum_vol = 0.0;            // sum g_i over all terms / over the volumetric ones
  double inverse_dt = 0.0;                            // 1 / dt; 0 at dt = 0 (no dissipation yet)
  bool commit = false;                                // store the advanced state (a step), or only read it

  // No allocation: the series is at most kMaxPronyTerms long (MaterialParameters::validate).
  void set(const std::vector<PronyTerm>& prony, double shear_modulus, double bulk_modulus, double dt,
           bool commit_state) {
    terms = static_cast<int>(prony.size());
    g_sum_iso = g_sum_vol = 0.0;
    for (int i = 0; i < terms; ++i) {
      const PronyTerm& term = prony[static_cast<std::size_t>(i)];
      const double r = dt / term.tau;
      g[i] = term.g;
      decay[i] = std::exp(-r);
      // (1 - e^-r) / r -> 1 - r/2 for small r (the quotient loses digits below 1e-8).
      weight[i] = g[i] * (r > 1e-8 ? -std::expm1(-r) / r : 1.0 - 0.5 * r);
      // A term with g = 0 is off: its Q stays exactly 0 and stores nothing.
      deviatoric_compliance[i] = g[i] > 0.0 ? 1.0 / (4.0 * g[i] * shear_modulus) : 0.0;
      volumetric[i] = term.volumetric;
      volumetric_compliance[i] = g[i] > 0.0 && term.volumetric ? 1.0 / (18.0 * g[i] * bulk_modulus) : 0.0;
      g_sum_iso += g[i];
      if (term.volumetric) g_sum_vol += g[i];
    }
    inverse_dt = dt > 0.0 ? 1.0 / dt : 0.0;
    commit = commit_state;
  }
};

// A kernel's handle on one element's series: the block's step constants and the
// element's state (viscoelastic_state_size(terms) doubles).
struct ViscoelasticPoint {
  const ViscoelasticStep* step = nullptr;
  double* state = nullptr;
};

namespace detail {
inline void to_voigt(const Mat3& m, double out[6]) {
  out[0] = m(0, 0), out[1] = m(1, 1), out[2] = m(2, 2);
  out[3] = 0.5 * (m(0, 1) + m(1, 0)), out[4] = 0.5 * (m(1, 2) + m(2, 1)), out[5] = 0.5 * (m(2, 0) + m(0, 2));
}
inline Mat3 from_voigt(const double s[6]) {
  Mat3 m;
  m << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
  return m;
}
// a : b of two symmetric tensors in Voigt order.
inline double voigt_contract(const double a[6], const double b[6]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}
}  // namespace detail

// Adds the series to `stress` (Kirchhoff stress and energy density of the
// instantaneous law at F, whose isochoric part of the energy density is
// `iso_energy_density`) and returns the branches' dissipation power density (W/m^3,
// per reference volume) at the rate Fdot. Isochoric terms follow S0_iso = F^-1
// dev(tau) F^-T (the isochoric stress of both laws is the deviator of tau, their
// volumetric part the spherical J p I); volumetric terms follow S0_iso + S0_vol, S0_vol
// = F^-1 (tau - dev(tau)) F^-T. Advances the state when the step commits.
[[gnu::always_inline]] inline double apply_prony_series(const Mat3& F, const Mat3& Fdot, double iso_energy_density,
                                                        const ViscoelasticPoint& point, PointStress& stress) {
  const ViscoelasticStep& s = *point.step;
  double* state = point.state;
  const Mat3 Finv = F.inverse();
  const double p = stress.kirchhoff.trace() / 3.0;
  Mat3 tau_iso = stress.kirchhoff;
  tau_iso.diagonal().array() -= p;
  double s0_iso[6], s0_vol[6];
  detail::to_voigt(Finv * tau_iso * Finv.transpose(), s0_iso);
  detail::to_voigt(p * (Finv * Finv.transpose()), s0_vol);
  const double* s0_iso_old = state;
  const double* s0_vol_old = state + 6;

  double q_sum[6] = {}, q_mid_sum[6] = {}, psi = 0.0;
  for (int i = 0; i < s.terms; ++i) {
    double* q = state + 6 * (i + 2);
    double q_new[6];
    if (s.volumetric[i]) {
      for (int c = 0; c < 6; ++c)
        q_new[c] = s.decay[i] * q[c] + s.weight[i] * (s0_iso[c] + s0_vol[c] - s0_iso_old[c] - s0_vol_old[c]);
    } else {
      for (int c = 0; c < 6; ++c) q_new[c] = s.decay[i] * q[c] + s.weight[i] * (s0_iso[c] - s0_iso_old[c]);
    }
    const double tr = q_new[0] + q_new[1] + q_new[2];
    double dev[6] = {q_new[0] - tr / 3.0, q_new[1] - tr / 3.0, q_new[2] - tr / 3.0, q_new[3], q_new[4], q_new[5]};
    psi += detail::voigt_contract(dev, dev) * s.deviatoric_compliance[i] + tr * tr * s.volumetric_compliance[i];
    for (int c = 0; c < 6; ++c) {
      q_sum[c] += q_new[c];
      q_mid_sum[c] += 0.5 * (q_new[c] + q[c]);
    }
    if (s.commit)
      for (int c = 0; c < 6; ++c) q[c] = q_new[c];
  }
  // S = S_vol + S0_iso - sum g S0_iso - sum_vol g S0_vol + sum Q.
  double s_visc[6];
  for (int c = 0; c < 6; ++c) s_visc[c] = q_sum[c] - s.g_sum_iso * s0_iso[c] - s.g_sum_vol * s0_vol[c];
  stress.kirchhoff += F * detail::from_voigt(s_visc) * F.transpose();
  const double vol_energy_density = stress.energy_density - iso_energy_density;
  stress.energy_density += psi - s.g_sum_iso * iso_energy_density - s.g_sum_vol * vol_energy_density;

  // Branch power over the step just taken, in the form whose sum telescopes: the
  // trapezoidal work (Q^n + Q^{n+1}) / 2 : (E^{n+1} - E^n) / dt, with Fdot dt = F^{n+1} -
  // F^n (the half-step velocities) and E^{n+1} - E^n = sym(F_mid^T Fdot) dt, F_mid the
  // step's mean, less the change of the branches' stored energy. For a branch that
  // does not relax (tau >> the run) the two cancel exactly in the linear range, so the
  // booked dissipation is zero; evaluating Q at the step's end instead books
  // Qdot : Edot dt / 2 every step, which high-frequency content makes large.
  double e_dot[6];
  const Mat3 F_mid = s.inverse_dt > 0.0 ? Mat3(F - 0.5 / s.inverse_dt * Fdot) : F;
  detail::to_voigt(F_mid.transpose() * Fdot, e_dot);
  double* psi_old = state + 6 * (s.terms + 2);
  const double power = detail::voigt_contract(q_mid_sum, e_dot) - (psi - *psi_old) * s.inverse_dt;
  if (s.commit) {
    for (int c = 0; c < 6; ++c) state[c] = s0_iso[c], state[6 + c] = s0_vol[c];
    *psi_old = psi;
  }
  return power;
}

// The series on the one-point hex's hourglass stabilisation. The assumed-strain
// stabilisation is the strain energy of the element's bending field (a coarse mesh
// stores much of its bending there), so it must relax as the stress does, or a member
// a few elements thick would be damped and would creep too little. Its generalised
// stresses G0 = dU/dq (3 directions x 4 modes, `generalized_stress`, replaced by the
// total) relax with every term of the series: H_i^{n+1} = exp(-dt / tau_i) H_i^n +
// weight_i (G0^{n+1} - G0^n), G = (1 - sum g) G0 + sum H_i. `energy` (U0 in, U out):
// (1 - sum g) U0 + sum psi_i, psi_i = |H_i|^2 U0 / (g_i |G0|^2) (exact for H_i along
// G0, as after a sudden deformation: psi_i = g_i U0). Returns the dissipation power
// over the step, sum (H_i^n + H_i^{n+1}) / 2 . qdot - d(sum psi_i)/dt (W).
[[gnu::always_inline]] inline double apply_prony_to_hourglass(double generalized_stress[3][4], const double qdot[3][4],
                                                              double& energy, const ViscoelasticPoint& point) {
  const ViscoelasticStep& s = *point.step;
  double* state = point.state + viscoelastic_stress_state_size(s.terms);
  double* g0_old = state;
  double g0[12], h_sum[12] = {}, h_mid_sum[12] = {}, g0_norm2 = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) {
      g0[4 * i + r] = generalized_stress[i][r];
      g0_norm2 += g0[4 * i + r] * g0[4 * i + r];
    }
  const double energy0 = energy;
  const double psi_per_norm = g0_norm2 > 0.0 ? energy0 / g0_norm2 : 0.0;
  double psi = 0.0;
  for (int t = 0; t < s.terms; ++t) {
    double* h = state + 12 * (t + 1);
    double hh = 0.0;
    for (int c = 0; c < 12; ++c) {
      const double h_new = s.decay[t] * h[c] + s.weight[t] * (g0[c] - g0_old[c]);
      h_sum[c] += h_new;
      h_mid_sum[c] += 0.5 * (h_new + h[c]);
      hh += h_new * h_new;
      if (s.commit) h[c] = h_new;
    }
    if (s.g[t] > 0.0) psi += hh * psi_per_norm / s.g[t];
  }
  double power = 0.0;  // the trapezoidal form, as for the stress (apply_prony_series)
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) {
      const int c = 4 * i + r;
      generalized_stress[i][r] = (1.0 - s.g_sum_iso) * g0[c] + h_sum[c];
      power += h_mid_sum[c] * qdot[i][r];
    }
  energy = (1.0 - s.g_sum_iso) * energy0 + psi;
  double* psi_old = state + 12 * (s.terms + 1);
  power -= (psi - *psi_old) * s.inverse_dt;
  if (s.commit) {
    for (int c = 0; c < 12; ++c) g0_old[c] = g0[c];
    *psi_old = psi;
  }
  return power;
}

}  // namespace cosim::fe
