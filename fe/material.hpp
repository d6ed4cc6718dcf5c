#pragma once
// Constitutive models, evaluated at one integration point from the deformation
// gradient F. The model is chosen once per element block (a template parameter of
// the element loop), never by a virtual call per point.
//
// Parameters are given as E, nu (as the paper does) and converted to Lame constants:
// mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 nu)), kappa = lambda + 2 mu / 3;
// the Mooney-Rivlin law takes C10, C01 and kappa instead, and its small-strain limit
// has mu = 2 (C10 + C01), from which E and nu follow (for wave speeds and hourglass
// stiffness).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

namespace cosim::fe {

using Mat3 = Eigen::Matrix3d;

enum class MaterialModel {
  LinearElastic,  // small-strain Hooke's law; verification only (not objective)
  NeoHookean,     // compressible, decoupled Neo-Hookean (large deformation)
  MooneyRivlin,   // compressible, decoupled two-term Mooney-Rivlin (large deformation)
};
const char* to_string(MaterialModel model);
MaterialModel parse_material_model(const std::string& name);  // "linear-elastic" | "neo-hookean" | "mooney-rivlin"

// One term of a Prony series on the isochoric stress (fe/viscoelastic.hpp): a Maxwell
// branch that carries the fraction g of the instantaneous shear response and relaxes
// with time constant tau.
struct PronyTerm {
  double g = 0.0;    // relative modulus g_i (-), >= 0 (0: the term is off); the terms' sum < 1
  double tau = 0.0;  // relaxation time tau_i (s), > 0
  // false: on the isochoric stress only (the material's series); true: on the whole
  // elastic stress, volumetric part included (the frequency-range damping's terms).
  bool volumetric = false;
};
inline constexpr int kMaxPronyTerms = 8;

struct MaterialParameters {
  MaterialModel model = MaterialModel::NeoHookean;
  double youngs_modulus = 6.1e6;  // E (Pa), paper Table 8 rubber
  double poisson_ratio = 0.49;    // nu (-)
  double density = 1000.0;        // rho (kg/m^3)
  // MooneyRivlin only (E and nu unused): W = C10 (I1_bar - 3) + C01 (I2_bar - 3) +
  // kappa/2 (J - 1)^2.
  double mooney_c10 = 0.0;    // C10 (Pa)
  double mooney_c01 = 0.0;    // C01 (Pa)
  double mooney_kappa = 0.0;  // kappa (Pa), the bulk modulus (Abaqus D1 = 2 / kappa)
  // Viscoelastic relaxation of the isochoric stress (hyperelastic laws only; empty:
  // purely elastic). E (or C10, C01) is then the instantaneous modulus, and the
  // long-term one is (1 - sum g) times it.
  std::vector<PronyTerm> prony;

  // Throws InvalidParameter naming `prefix`.E / .nu / .rho (.C10 / .C01 / .K for
  // Mooney-Rivlin, .prony[i].g / .tau_s) unless E > 0, -1 < nu < 0.5 (C10 > 0,
  // C01 >= 0, K > 0), rho > 0, every Prony g >= 0 and tau > 0 with sum g < 1, at most
  // kMaxPronyTerms terms, and a hyperelastic law when there are any (all finite).
  void validate(const std::string& prefix = "material") const;
  void validate_prony(const std::string& prefix) const;

  // The small-strain moduli of every law.
  double shear_modulus() const {
    return model == MaterialModel::MooneyRivlin ? 2.0 * (mooney_c10 + mooney_c01)
                                                : youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  }
  double bulk_modulus() const {
    return model == MaterialModel::MooneyRivlin ? mooney_kappa : youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
  }
  double lame_lambda() const {
    if (model == MaterialModel::MooneyRivlin) return mooney_kappa - 2.0 * shear_modulus() / 3.0;
    return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  }
  // lambda + 2 mu, the P-wave (constrained) modulus.
  double p_wave_modulus() const { return lame_lambda() + 2.0 * shear_modulus(); }
  // E = 9 kappa mu / (3 kappa + mu), nu = (3 kappa - 2 mu) / (2 (3 kappa + mu)): the
  // given E and nu, or those of Mooney-Rivlin's small-strain limit.
  double small_strain_youngs_modulus() const {
    if (model != MaterialModel::MooneyRivlin) return youngs_modulus;
    const double mu = shear_modulus(), kappa = bulk_modulus();
    return 9.0 * kappa * mu / (3.0 * kappa + mu);
  }
  double small_strain_poisson_ratio() const {
    if (model != MaterialModel::MooneyRivlin) return poisson_ratio;
    const double mu = shear_modulus(), kappa = bulk_modulus();
    return (3.0 * kappa - 2.0 * mu) / (2.0 * (3.0 * kappa + mu));
  }
};

// Stress at one point. The Kirchhoff stress tau = J sigma is returned because the
// total-Lagrangian element force is V0 tau F^-T grad0(N): no division by J needed.
struct PointStress {
  Mat3 kirchhoff;             // tau (Pa)
  double energy_density = 0;  // stored energy per reference volume W (J/m^3)
};

// Small-strain Hooke's law: eps = sym(F) - I, sigma = lambda tr(eps) I + 2 mu eps,
// W = sigma:eps / 2. Returned as tau = sigma (no distinction at small strain).
inline PointStress linear_elastic_stress(const Mat3& F, double mu, double lambda) {
  const Mat3 eps = 0.5 * (F + F.transpose()) - Mat3::Identity();
  const double tr = eps.trace();
  PointStress out;
  out.kirchhoff = lambda * tr * Mat3::Identity() + 2.0 * mu * eps;
  out.energy_density = 0.5 * (out.kirchhoff.cwiseProduct(eps)).sum();
  return out;
}

// J^(-2/3), the isochoric scale of the Neo-Hookean law. Rubber stays near J = 1, so
// start from the Taylor series 1 - 2/3 e + 5/9 e^2 (e = J - 1, error ~ 0.4 e^3) and take
// two Halley steps on y^3 = 1/J^2 (cubic convergence: ~1e-9, then round-off for
// |e| < 0.2); elsewhere use std::cbrt. About 3x cheaper than cbrt on the hot path.
inline double inverse_two_thirds_power(double J) {
  const double e = J - 1.0;
  if (!(std::abs(e) < 0.2)) return std::cbrt(1.0 / (J * J));
  const double c = 1.0 / (J * J);
  double y = 1.0 - e * (2.0 / 3.0) + e * e * (5.0 / 9.0);
  for (int it = 0; it < 2; ++it) {
    const double y3 = y * y * y;
    y *= (y3 + 2.0 * c) / (2.0 * y3 + c);  // Halley's method for y^3 - c = 0
  }
  return y;
}

// Decoupled compressible Neo-Hookean (Abaqus/CalculiX *HYPERELASTIC, NEO HOOKE;
// Simo & Hughes, Computational Inelasticity, 1998, eq. 9.2.7):
//   W = mu/2 (I1_bar - 3) + kappa/2 (J - 1)^2,  I1_bar = J^(-2/3) tr(F F^T)
//   tau = mu dev(B_bar) + kappa J (J - 1) I,     B_bar = J^(-2/3) F F^T
// Its small-strain limit is Hooke's law with the same mu and kappa, so E and nu keep
// their meaning. Requires J > 0 (checked by the caller).
[[gnu::always_inline]] inline PointStress neo_hookean_stress(const Mat3& F, double J, double mu, double kappa) {
  const Mat3 B = F * F.transpose();
  const double j23 = inverse_two_thirds_power(J);
  const double i1_bar = j23 * B.trace();
  PointStress out;
  out.kirchhoff = mu * j23 * B;
  out.kirchhoff.diagonal().array() += -mu * i1_bar / 3.0 + kappa * J * (J - 1.0);
  out.energy_density = 0.5 * mu * (i1_bar - 3.0) + 0.5 * kappa * (J - 1.0) * (J - 1.0);
  return out;
}

// The deviatoric (isochoric) part of the Neo-Hookean law alone, for elements that
// take the pressure from elsewhere (nodal-averaged pressure tetrahedra).
inline PointStress neo_hookean_deviatoric_stress(const Mat3& F, double J, double mu) {
  const Mat3 B = F * F.transpose();
  const double j23 = inverse_two_thirds_power(J);
  const double i1_bar = j23 * B.trace();
  PointStress out;
  out.kirchhoff = mu * j23 * B;
  out.kirchhoff.diagonal().array() -= mu * i1_bar / 3.0;
  out.energy_density = 0.5 * mu * (i1_bar - 3.0);
  return out;
}

// Decoupled compressible Mooney-Rivlin (Abaqus/CalculiX *HYPERELASTIC, MOONEY-RIVLIN;
// Holzapfel, Nonlinear Solid Mechanics, 2000, eq. 6.148 and sec. 6.6):
//   W = C10 (I1_bar - 3) + C01 (I2_bar - 3) + kappa/2 (J - 1)^2,
//   I2_bar = (I1_bar^2 - tr(B_bar^2)) / 2,
//   tau = dev(2 (C10 + C01 I1_bar) B_bar - 2 C01 B_bar^2) + kappa J (J - 1) I.
// C01 = 0 is the Neo-Hookean law with mu = 2 C10. The deviatoric part alone (for the
// nodal-pressure tetrahedra): mooney_rivlin_deviatoric_stress.
inline PointStress mooney_rivlin_deviatoric_stress(const Mat3& F, double J, double c10, double c01) {
  const double j23 = inverse_two_thirds_power(J);
  const Mat3 B_bar = j23 * (F * F.transpose());
  const Mat3 B_bar2 = B_bar * B_bar;
  const double i1 = B_bar.trace(), i2 = 0.5 * (i1 * i1 - B_bar2.trace());
  PointStress out;
  out.kirchhoff = 2.0 * (c10 + c01 * i1) * B_bar - 2.0 * c01 * B_bar2;
  out.kirchhoff.diagonal().array() -= out.kirchhoff.trace() / 3.0;
  out.energy_density = c10 * (i1 - 3.0) + c01 * (i2 - 3.0);
  return out;
}
inline PointStress mooney_rivlin_stress(const Mat3& F, double J, double c10, double c01, double kappa) {
  PointStress out = mooney_rivlin_deviatoric_stress(F, J, c10, c01);
  out.kirchhoff.diagonal().array() += kappa * J * (J - 1.0);
  out.energy_density += 0.5 * kappa * (J - 1.0) * (J - 1.0);
  return out;
}

// Volumetric energy U(J) = kappa/2 (J - 1)^2 and pressure p = U'(J) of both laws.
inline double neo_hookean_volumetric_energy(double J, double kappa) { return 0.5 * kappa * (J - 1) * (J - 1); }
inline double neo_hookean_pressure(double J, double kappa) { return kappa * (J - 1.0); }

}  // namespace cosim::fe
