// The batched hex8 kernel's source, written once over a 4-lane vector of doubles
// (GCC/Clang vector extensions) and included by one translation unit per instruction
// set (fe/hex8_batch_portable.cpp, fe/hex8_batch_avx2.cpp), each built with its own
// target flags. Everything here has internal linkage (an anonymous namespace) and uses
// no inline function from elsewhere, so the variants never share machine code.
//
// Each step mirrors hex8_internal_force (fe/solid_elements.hpp) and its helpers,
// lane-wise; branches of the scalar code on per-element values (compression, the
// J^(-2/3) series range) become per-lane selects, branches on block-wide settings
// (beta, hourglass viscosity) stay branches. See fe/hex8_batch.hpp for the formulation
// and its sources.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "fe/hex8_batch.hpp"

// The lane type crosses no function boundary outside this translation unit: the ABI
// note GCC gives for 32-byte vectors in the portable build does not apply (this
// header is included only by the variant translation units, so the pragma is theirs).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace cosim::fe {
namespace {

typedef double Lane __attribute__((vector_size(32)));
typedef long long LaneMask __attribute__((vector_size(32)));

#define COSIM_LANE_INLINE [[gnu::always_inline]] inline

COSIM_LANE_INLINE Lane load(const double* p) {
  Lane v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
COSIM_LANE_INLINE void store(double* p, Lane v) { std::memcpy(p, &v, sizeof v); }
COSIM_LANE_INLINE Lane broadcast(double s) { return Lane{s, s, s, s}; }
COSIM_LANE_INLINE Lane select(LaneMask m, Lane a, Lane b) { return m ? a : b; }
COSIM_LANE_INLINE Lane lane_sqrt(Lane a) {
#if defined(__AVX__)
  return _mm256_sqrt_pd(a);
#else
  Lane r;
  for (int l = 0; l < 4; ++l) r[l] = __builtin_sqrt(a[l]);
  return r;
#endif
}

// J^(-2/3) per lane, as inverse_two_thirds_power (fe/material.hpp): the Taylor start
// and two Halley steps for |J - 1| < 0.2, std::cbrt(1 / J^2) elsewhere (rare: a
// scalar call for those lanes only).
COSIM_LANE_INLINE Lane lane_inverse_two_thirds_power(Lane J) {
  const Lane e = J - 1.0;
  const Lane J2 = J * J;
  Lane y = 1.0 - e * (2.0 / 3.0) + e * e * (5.0 / 9.0);
  for (int it = 0; it < 2; ++it) {
    // Halley's step (y^3 + 2 c) / (2 y^3 + c), c = 1 / J^2, with both terms times J^2.
    const Lane y3J2 = y * y * y * J2;
    y *= (y3J2 + 2.0) / (2.0 * y3J2 + 1.0);
  }
  for (int l = 0; l < 4; ++l)
    if (!(std::fabs(e[l]) < 0.2)) y[l] = std::cbrt(1.0 / (J[l] * J[l]));
  return y;
}

// Stable step of damped_solid_step (fe/solid_elements.hpp) with the bulk viscosity
// speed of bulk_viscosity_speed (fe/stable_time_step.cpp), Table 1.
COSIM_LANE_INLINE Lane lane_stable_step(const Hex8Batch& b, Lane Le, Lane trD) {
  const Lane c = load(b.wave_speed);
  const Lane q_raw = load(b.bulk_linear) * c + load(b.bulk_quadratic) * Le * select(trD < 0.0, -trD, trD);
  const Lane q = select(trD >= 0.0, broadcast(0.0), q_raw);
  // Q = 0: Le / c exactly, as the scalar code (one division for both cases).
  const Lane dt = Le / select(q == 0.0, c, q + lane_sqrt(q * q + c * c));
  if (b.has_beta == 0.0) return dt;
  const Lane xi = load(b.beta) / dt;
  return dt * (lane_sqrt(1.0 + xi * xi) - xi);
}

// Bulk viscosity pressure q = rho Le (C0 Le trD^2 - C1 c trD) in compression, else 0.
COSIM_LANE_INLINE Lane lane_bulk_viscosity_pressure(const Hex8Batch& b, Lane Le, Lane trD) {
  const Lane q =
      load(b.density) * Le * (load(b.bulk_quadratic) * Le * trD * trD - load(b.bulk_linear) * load(b.wave_speed) * trD);
  return select(trD < 0.0, q, broadcast(0.0));
}

// viscous_cauchy_stress (fe/solid_elements.hpp) lane-wise, sigma_v = beta (lambda trD I
// + 2 mu D) - q I, times `scale` (1: the small-strain stress; J: its Kirchhoff
// measure): out = tau + scale sigma_v. Returns the power density scale sigma_v : D.
COSIM_LANE_INLINE Lane lane_add_viscous_stress(const Hex8Batch& b, const Lane D[3][3], Lane trD, Lane Le, Lane mu,
                                               Lane scale, const Lane tau[3][3], Lane out[3][3]) {
  const Lane beta = load(b.beta), lambda = load(b.lame_lambda);
  const Lane qv = lane_bulk_viscosity_pressure(b, Le, trD);
  Lane power = broadcast(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Lane sv = beta * (2.0 * mu * D[i][j] + (i == j ? lambda * trD : broadcast(0.0)));
      if (i == j) sv -= qv;
      const Lane tv = scale * sv;
      power += tv * D[i][j];
      out[i][j] = tau[i][j] + tv;
    }
  return power;
}

// assumed_strain_hourglass_gradient (fe/solid_elements.hpp) lane-wise, with the
// reciprocal half-lengths and the trilinear coefficients packed in the batch.
COSIM_LANE_INLINE Lane lane_assumed_strain_gradient(const Hex8Batch& b, const Lane Q[3][4], Lane g[3][4]) {
  constexpr int lacking[3] = {1, 2, 0};
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) g[i][r] = broadcast(0.0);
  const Lane volume = load(b.volume);
  const Lane c = volume * (1.0 / 3.0);
  const Lane plane = load(b.hourglass_plane), poisson = load(b.hourglass_poisson);
  const Lane c_two_mu = c * load(b.hourglass_two_mu);
  const Lane inv_a[3] = {load(b.inverse_half_length[0]), load(b.inverse_half_length[1]),
                         load(b.inverse_half_length[2])};
  for (int s = 0; s < 3; ++s) {
    const int m = (s + 1) % 3, n = (s + 2) % 3;
    const int rm = lacking[m], rn = lacking[n];
    const Lane e_mm = Q[m][rn] * inv_a[m], e_nn = Q[n][rm] * inv_a[n];
    const Lane e_mn = 0.5 * (Q[m][rm] * inv_a[n] + Q[n][rn] * inv_a[m]);
    const Lane s_mm = plane * (e_mm + poisson * e_nn);
    const Lane s_nn = plane * (e_nn + poisson * e_mm);
    const Lane t = c_two_mu * e_mn;
    g[m][rn] += c * s_mm * inv_a[m];
    g[n][rm] += c * s_nn * inv_a[n];
    g[m][rm] += t * inv_a[n];
    g[n][rn] += t * inv_a[m];
  }
  for (int i = 0; i < 3; ++i) g[i][3] = load(b.trilinear_coefficient[i]) * Q[i][3];
  Lane energy = broadcast(0.0);
  for (int i = 0; i < 3; ++i)
    for (int r = 0; r < 4; ++r) energy += 0.5 * Q[i][r] * g[i][r];
  return energy;
}

// The batch kernel. LinearElastic: the small-strain law (else Neo-Hookean);
// AssumedStrain: that hourglass form (else Flanagan-Belytschko).
template <bool LinearElastic, bool AssumedStrain>
void hex8_batch_force(const Hex8Batch& b, const Hex8BatchNodes& nodes, Hex8BatchResult& __restrict out) {
  const bool has_beta = b.has_beta != 0.0;
  const bool hourglass_rates = has_beta || b.has_hourglass_damping != 0.0;
  // Gather: x[c][a] holds component c of node a of the four elements.
  Lane x[3][8], v[3][8];
  for (int a = 0; a < 8; ++a) {
    const std::int32_t n0 = b.node[a][0], n1 = b.node[a][1], n2 = b.node[a][2], n3 = b.node[a][3];
    for (int c = 0; c < 3; ++c) {
      const double* xc = nodes.x[c];
      const double* vc = nodes.v[c];
      x[c][a] = Lane{xc[n0], xc[n1], xc[n2], xc[n3]};
      v[c][a] = Lane{vc[n0], vc[n1], vc[n2], vc[n3]};
    }
  }
  // F = sum_a x_a (x) b_a, Fdot likewise, hourglass amplitudes q = sum_a x_a gamma_a:
  // one component row at a time keeps the accumulators in registers.
  Lane F[3][3], Fd[3][3], q[3][4], qd[3][4];
  for (int i = 0; i < 3; ++i) {
    Lane f0 = {}, f1 = {}, f2 = {}, d0 = {}, d1 = {}, d2 = {}, q0 = {}, q1 = {}, q2 = {}, q3 = {};
    for (int a = 0; a < 8; ++a) {
      const Lane xa = x[i][a], va = v[i][a];
      const Lane g0 = load(b.grad[a][0]), g1 = load(b.grad[a][1]), g2 = load(b.grad[a][2]);
      f0 += xa * g0;
      f1 += xa * g1;
      f2 += xa * g2;
      d0 += va * g0;
      d1 += va * g1;
      d2 += va * g2;
      q0 += xa * load(b.gamma[a][0]);
      q1 += xa * load(b.gamma[a][1]);
      q2 += xa * load(b.gamma[a][2]);
      q3 += xa * load(b.gamma[a][3]);
    }
    F[i][0] = f0, F[i][1] = f1, F[i][2] = f2;
    Fd[i][0] = d0, Fd[i][1] = d1, Fd[i][2] = d2;
    q[i][0] = q0, q[i][1] = q1, q[i][2] = q2, q[i][3] = q3;
    Lane r0 = {}, r1 = {}, r2 = {}, r3 = {};
    if (hourglass_rates)
      for (int a = 0; a < 8; ++a) {
        const Lane va = v[i][a];
        r0 += va * load(b.gamma[a][0]);
        r1 += va * load(b.gamma[a][1]);
        r2 += va * load(b.gamma[a][2]);
        r3 += va * load(b.gamma[a][3]);
      }
    qd[i][0] = r0, qd[i][1] = r1, qd[i][2] = r2, qd[i][3] = r3;
  }

  // det F by cofactors and F^-1 = adj(F) / J.
  const Lane c00 = F[1][1] * F[2][2] - F[1][2] * F[2][1];
  const Lane c01 = F[1][2] * F[2][0] - F[1][0] * F[2][2];
  const Lane c02 = F[1][0] * F[2][1] - F[1][1] * F[2][0];
  const Lane J = F[0][0] * c00 + F[0][1] * c01 + F[0][2] * c02;
  store(out.jacobian, J);
  const Lane inv_J = 1.0 / J;
  Lane Finv[3][3];
  Finv[0][0] = c00 * inv_J;
  Finv[1][0] = c01 * inv_J;
  Finv[2][0] = c02 * inv_J;
  Finv[0][1] = (F[0][2] * F[2][1] - F[0][1] * F[2][2]) * inv_J;
  Finv[1][1] = (F[0][0] * F[2][2] - F[0][2] * F[2][0]) * inv_J;
  Finv[2][1] = (F[0][1] * F[2][0] - F[0][0] * F[2][1]) * inv_J;
  Finv[0][2] = (F[0][1] * F[1][2] - F[0][2] * F[1][1]) * inv_J;
  Finv[1][2] = (F[0][2] * F[1][0] - F[0][0] * F[1][2]) * inv_J;
  Finv[2][2] = (F[0][0] * F[1][1] - F[0][1] * F[1][0]) * inv_J;

  // Table 1: Le = V / A_max at the current geometry (hex8_max_face_area).
  constexpr int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  Lane largest = broadcast(0.0);
  for (const auto& f : faces) {
    Lane d1[3], d2[3];
    for (int c = 0; c < 3; ++c) {
      d1[c] = x[c][f[2]] - x[c][f[0]];
      d2[c] = x[c][f[3]] - x[c][f[1]];
    }
    const Lane n0 = d1[1] * d2[2] - d1[2] * d2[1];
    const Lane n1 = d1[2] * d2[0] - d1[0] * d2[2];
    const Lane n2 = d1[0] * d2[1] - d1[1] * d2[0];
    const Lane a2 = n0 * n0 + n1 * n1 + n2 * n2;
    largest = select(a2 > largest, a2, largest);
  }
  const Lane volume = load(b.volume);
  const Lane Le = J * volume / (0.5 * lane_sqrt(largest));

  // Elastic Kirchhoff stress tau (symmetric) and energy density W.
  const Lane mu = load(b.shear_modulus);
  Lane tau[3][3], W;
  if constexpr (LinearElastic) {
    // linear_elastic_stress: eps = sym(F) - I, tau = lambda tr(eps) I + 2 mu eps.
    const Lane lambda = load(b.lame_lambda);
    Lane eps[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) eps[i][j] = 0.5 * (F[i][j] + F[j][i]) - (i == j ? 1.0 : 0.0);
    const Lane tr = eps[0][0] + eps[1][1] + eps[2][2];
    W = broadcast(0.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        tau[i][j] = 2.0 * mu * eps[i][j];
        if (i == j) tau[i][j] += lambda * tr;
        W += tau[i][j] * eps[i][j];
      }
    W *= 0.5;
  } else {
    // neo_hookean_stress: tau = mu J^(-2/3) dev(F F^T) + kappa J (J - 1) I.
    const Lane kappa = load(b.bulk_modulus);
    Lane B[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) B[i][j] = F[i][0] * F[j][0] + F[i][1] * F[j][1] + F[i][2] * F[j][2];
    const Lane j23 = lane_inverse_two_thirds_power(J);
    const Lane i1_bar = j23 * (B[0][0] + B[1][1] + B[2][2]);
    const Lane mu_j23 = mu * j23;
    const Lane diagonal = mu * i1_bar * (-1.0 / 3.0) + kappa * J * (J - 1.0);
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        tau[i][j] = mu_j23 * B[i][j];
        if (i == j) tau[i][j] += diagonal;
        tau[j][i] = tau[i][j];
      }
    W = 0.5 * mu * (i1_bar - 3.0) + 0.5 * kappa * (J - 1.0) * (J - 1.0);
  }
  store(out.elastic_energy, volume * W);

  // Stress measures of the elastic stress (finish_stress_measures).
  {
    const Lane inv_J_measure = LinearElastic ? broadcast(1.0) : inv_J;
    const Lane p = (tau[0][0] + tau[1][1] + tau[2][2]) * inv_J_measure * (1.0 / 3.0);
    Lane s2 = broadcast(0.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const Lane s = tau[i][j] * inv_J_measure - (i == j ? p : broadcast(0.0));
        s2 += s * s;
      }
    store(out.von_mises_squared, 1.5 * s2);
    store(out.pressure, -p);
  }

  // First Piola stress (first_piola), times V0.
  Lane P[3][3], viscous_power, trD;
  if constexpr (LinearElastic) {
    // Small strain: P = tau + sigma_v, D = sym(Fdot).
    Lane D[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) D[i][j] = 0.5 * (Fd[i][j] + Fd[j][i]);
    trD = D[0][0] + D[1][1] + D[2][2];
    viscous_power = volume * lane_add_viscous_stress(b, D, trD, Le, mu, broadcast(1.0), tau, P);
  } else {
    Lane T[3][3];
    if (has_beta) {
      // L = Fdot F^-1, D = sym(L), tau_v = J (beta (lambda trD I + 2 mu D) - q I).
      Lane L[3][3], D[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) L[i][j] = Fd[i][0] * Finv[0][j] + Fd[i][1] * Finv[1][j] + Fd[i][2] * Finv[2][j];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) D[i][j] = 0.5 * (L[i][j] + L[j][i]);
      trD = D[0][0] + D[1][1] + D[2][2];
      viscous_power = volume * lane_add_viscous_stress(b, D, trD, Le, mu, J, tau, T);
    } else {
      // Only the bulk viscosity pressure can act: trD = Fdot : F^-T.
      trD = broadcast(0.0);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) trD += Fd[i][j] * Finv[j][i];
      const Lane qv = lane_bulk_viscosity_pressure(b, Le, trD);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T[i][j] = tau[i][j];
      const Lane Jq = J * qv;
      for (int i = 0; i < 3; ++i) T[i][i] -= Jq;
      viscous_power = select(trD < 0.0, -volume * Jq * trD, broadcast(0.0));
    }
    // P = T F^-T.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P[i][j] = T[i][0] * Finv[j][0] + T[i][1] * Finv[j][1] + T[i][2] * Finv[j][2];
  }
  store(out.stable_step, lane_stable_step(b, Le, trD));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P[i][j] *= volume;

  // Both hourglass forms give forces of the form f_a = -M b_a + H gamma_a (3x3 M,
  // 3x4 H), so the whole nodal force is one pass f_a = (V0 P - M) b_a + H gamma_a.
  Lane H[3][4], hourglass_energy, hourglass_power, qdot2 = broadcast(0.0);
  const Lane damping = load(b.hourglass_damping), beta = load(b.beta);
  if constexpr (!AssumedStrain) {
    // FB: force gamma_a (k q + d' qdot), d' = d + beta k.
    const Lane k_hg = load(b.hourglass_stiffness);
    const Lane d_total = damping + beta * k_hg;
    Lane stored = broadcast(0.0);
    for (int i = 0; i < 3; ++i)
      for (int m = 0; m < 4; ++m) {
        stored += q[i][m] * q[i][m];
        qdot2 += qd[i][m] * qd[i][m];
        H[i][m] = k_hg * q[i][m] + d_total * qd[i][m];
      }
    hourglass_energy = 0.5 * k_hg * stored;
    hourglass_power = damping * qdot2;
    viscous_power += beta * k_hg * qdot2;
  } else {
    // Assumed strain: p_r = F^-1 q_r, Q = A^T p / 8, U(Q); f_a = sum_r h_r (gamma^r_a -
    // b_a . p_r) with h_r = F^-T A dU/dQ_r / 8 = K dU/dQ_r: H = [h_r], M = sum_r h_r p_r^T.
    // beta: K of dU/dQ at Qdot, times beta, on gamma_a only; FB's viscous d qdot as is.
    Lane axis[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) axis[i][j] = load(b.axes[i][j]);
    Lane Q[3][4], g[3][4], p[4][3];
    for (int r = 0; r < 4; ++r) {
      for (int i = 0; i < 3; ++i) p[r][i] = Finv[i][0] * q[0][r] + Finv[i][1] * q[1][r] + Finv[i][2] * q[2][r];
      for (int i = 0; i < 3; ++i)
        Q[i][r] = 0.125 * (axis[i][0] * p[r][0] + axis[i][1] * p[r][1] + axis[i][2] * p[r][2]);
    }
    hourglass_energy = lane_assumed_strain_gradient(b, Q, g);
    Lane K[3][3];  // K = F^-T A / 8
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        K[i][k] = 0.125 * (Finv[0][i] * axis[k][0] + Finv[1][i] * axis[k][1] + Finv[2][i] * axis[k][2]);
    for (int i = 0; i < 3; ++i)
      for (int r = 0; r < 4; ++r) H[i][r] = K[i][0] * g[0][r] + K[i][1] * g[1][r] + K[i][2] * g[2][r];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        P[i][j] -= H[i][0] * p[0][j] + H[i][1] * p[1][j] + H[i][2] * p[2][j] + H[i][3] * p[3][j];
    Lane beta_power = broadcast(0.0);
    if (has_beta) {
      Lane Qd[3][4], gd[3][4];
      for (int r = 0; r < 4; ++r) {
        Lane pr[3];
        for (int i = 0; i < 3; ++i) pr[i] = Finv[i][0] * qd[0][r] + Finv[i][1] * qd[1][r] + Finv[i][2] * qd[2][r];
        for (int i = 0; i < 3; ++i) Qd[i][r] = 0.125 * (axis[i][0] * pr[0] + axis[i][1] * pr[1] + axis[i][2] * pr[2]);
      }
      beta_power = 2.0 * beta * lane_assumed_strain_gradient(b, Qd, gd);
      for (int i = 0; i < 3; ++i)
        for (int r = 0; r < 4; ++r) H[i][r] += beta * (K[i][0] * gd[0][r] + K[i][1] * gd[1][r] + K[i][2] * gd[2][r]);
    }
    if (b.has_hourglass_damping != 0.0)
      for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 4; ++m) {
          qdot2 += qd[i][m] * qd[i][m];
          H[i][m] += damping * qd[i][m];
        }
    hourglass_power = damping * qdot2;
    viscous_power += beta_power;
  }
  store(out.hourglass_energy, hourglass_energy);
  store(out.hourglass_power, hourglass_power);
  store(out.viscous_power, viscous_power);

  // f_a = (V0 P - M) b_a + H gamma_a.
  for (int a = 0; a < 8; ++a) {
    const Lane g0 = load(b.grad[a][0]), g1 = load(b.grad[a][1]), g2 = load(b.grad[a][2]);
    const Lane h0 = load(b.gamma[a][0]), h1 = load(b.gamma[a][1]), h2 = load(b.gamma[a][2]), h3 = load(b.gamma[a][3]);
    for (int i = 0; i < 3; ++i)
      store(out.force[i][a],  // two independent chains, then their sum: shorter latency
            (P[i][0] * g0 + P[i][1] * g1 + P[i][2] * g2) + (H[i][0] * h0 + H[i][1] * h1 + H[i][2] * h2 + H[i][3] * h3));
  }
}

#undef COSIM_LANE_INLINE

// The table of this variant's kernels, [law][form] as detail::Hex8BatchKernelTable.
inline detail::Hex8BatchKernelTable make_hex8_batch_kernel_table() {
  detail::Hex8BatchKernelTable table;
  table.kernel[0][0] = &hex8_batch_force<false, true>;
  table.kernel[0][1] = &hex8_batch_force<false, false>;
  table.kernel[1][0] = &hex8_batch_force<true, true>;
  table.kernel[1][1] = &hex8_batch_force<true, false>;
  return table;
}

}  // namespace
}  // namespace cosim::fe
