// Constitutive laws against closed forms, and a reusable consistency check applied to
// every material: the first Piola stress is the derivative of the stored energy,
// P = dW/dF, and its derivative dP/dF (by finite differences) has the major symmetry
// of a hyperelastic tangent (after Drake, multibody/fem/test/
// constitutive_model_test_utilities: TestPIsDerivativeOfPsi, TestdPdFIsDerivativeOfP).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <functional>
#include <random>

#include "fe/error.hpp"
#include "fe/material.hpp"

using namespace cosim::fe;

namespace {

// A material as the kernels use it: F -> (P, W). LinearElastic's P is its tau
// (small strain); the Neo-Hookean P = tau F^-T.
using Law = std::function<std::pair<Mat3, double>(const Mat3& F)>;

Law linear_elastic_law(const MaterialParameters& m) {
  return [m](const Mat3& F) {
    const PointStress s = linear_elastic_stress(F, m.shear_modulus(), m.lame_lambda());
    return std::pair{s.kirchhoff, s.energy_density};
  };
}
Law neo_hookean_law(const MaterialParameters& m) {
  return [m](const Mat3& F) {
    const double J = F.determinant();
    const PointStress s = neo_hookean_stress(F, J, m.shear_modulus(), m.bulk_modulus());
    return std::pair{Mat3(s.kirchhoff * F.inverse().transpose()), s.energy_density};
  };
}
// The nodal-pressure tet's split: deviatoric part plus the volumetric U(J), p = U'(J).
Law neo_hookean_split_law(const MaterialParameters& m) {
  return [m](const Mat3& F) {
    const double J = F.determinant(), kappa = m.bulk_modulus();
    PointStress s = neo_hookean_deviatoric_stress(F, J, m.shear_modulus());
    s.kirchhoff.diagonal().array() += J * neo_hookean_pressure(J, kappa);
    return std::pair{Mat3(s.kirchhoff * F.inverse().transpose()),
                     s.energy_density + neo_hookean_volumetric_energy(J, kappa)};
  };
}

// Mooney-Rivlin with C10, C01 and kappa; the split form as the nodal-pressure tet uses it.
Law mooney_rivlin_law(double c10, double c01, double kappa) {
  return [=](const Mat3& F) {
    const double J = F.determinant();
    const PointStress s = mooney_rivlin_stress(F, J, c10, c01, kappa);
    return std::pair{Mat3(s.kirchhoff * F.inverse().transpose()), s.energy_density};
  };
}
Law mooney_rivlin_split_law(double c10, double c01, double kappa) {
  return [=](const Mat3& F) {
    const double J = F.determinant();
    PointStress s = mooney_rivlin_deviatoric_stress(F, J, c10, c01);
    s.kirchhoff.diagonal().array() += J * neo_hookean_pressure(J, kappa);
    return std::pair{Mat3(s.kirchhoff * F.inverse().transpose()),
                     s.energy_density + neo_hookean_volumetric_energy(J, kappa)};
  };
}

// P = dW/dF by central differences (step h, relative tolerance `tol` of |P|max), and
// the finite-difference tangent A_iJkL = dP_iJ / dF_kL major-symmetric within
// `tol_tangent` of |A|max.
void expect_consistent_law(const Law& law, const Mat3& F, double h, double tol, double tol_tangent, const char* name) {
  const auto [P, W] = law(F);
  (void)W;
  const double p_scale = P.cwiseAbs().maxCoeff();
  double A[3][3][3][3];
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      Mat3 Fp = F, Fm = F;
      Fp(k, l) += h;
      Fm(k, l) -= h;
      const auto [Pp, Wp] = law(Fp);
      const auto [Pm, Wm] = law(Fm);
      EXPECT_NEAR(P(k, l), (Wp - Wm) / (2 * h), tol * p_scale) << name << " P(" << k << "," << l << ")";
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) A[i][j][k][l] = (Pp(i, j) - Pm(i, j)) / (2 * h);
    }
  double a_scale = 0.0;
  for (auto& a : A)
    for (auto& b : a)
      for (auto& c : b)
        for (double d : c) a_scale = std::max(a_scale, std::abs(d));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          EXPECT_NEAR(A[i][j][k][l], A[k][l][i][j], tol_tangent * a_scale) << name << " dP/dF major symmetry";
}

MaterialParameters rubber(double nu) {
  MaterialParameters m;
  m.youngs_modulus = 2e6;
  m.poisson_ratio = nu;
  return m;
}

}  // namespace

// Every material: P = dW/dF to 1e-7 of |P| (h = 1e-6, truncation ~h^2) and a
// major-symmetric FD tangent to 1e-5, at random deformations of up to 50% (J away
// from 1 as well, so the volumetric terms are exercised).
TEST(Material, StressIsEnergyDerivativeAndTangentIsSymmetricForEveryMaterial) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> d(-0.5, 0.5);
  const MaterialParameters m = rubber(0.45);
  const std::pair<const char*, Law> laws[] = {{"linear-elastic", linear_elastic_law(m)},
                                              {"neo-hookean", neo_hookean_law(m)},
                                              {"neo-hookean (split)", neo_hookean_split_law(m)},
                                              {"mooney-rivlin", mooney_rivlin_law(0.3e6, 0.1e6, 4e7)},
                                              {"mooney-rivlin (split)", mooney_rivlin_split_law(0.3e6, 0.1e6, 4e7)}};
  for (int sample = 0; sample < 5; ++sample) {
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += 0.6 * d(rng);
    if (F.determinant() < 0.3) continue;
    for (const auto& [name, law] : laws) expect_consistent_law(law, F, 1e-6, 1e-7, 1e-5, name);
  }
}

// Neo-Hookean simple shear x = X + gamma Y e_x at gamma = 0.5: J = 1 exactly, so the
// decoupled law gives the incompressible closed forms (Treloar; Ogden, Non-linear
// Elastic Deformations, 1984, sec. 5.2): sigma_xy = mu gamma, sigma_xx - sigma_yy =
// mu gamma^2 (the Poynting normal-stress difference), sigma_yy = sigma_zz, no
// pressure from kappa. Relative 1e-12.
TEST(Material, NeoHookeanSimpleShearAt50PercentMatchesClosedForm) {
  const MaterialParameters m = rubber(0.49);
  const double mu = m.shear_modulus(), gamma = 0.5;
  Mat3 F = Mat3::Identity();
  F(0, 1) = gamma;
  const PointStress s = neo_hookean_stress(F, F.determinant(), mu, m.bulk_modulus());
  const Mat3 sigma = s.kirchhoff;  // J = 1
  EXPECT_NEAR(sigma(0, 1), mu * gamma, 1e-12 * mu);
  EXPECT_NEAR(sigma(0, 0) - sigma(1, 1), mu * gamma * gamma, 1e-12 * mu);
  EXPECT_NEAR(sigma(1, 1), sigma(2, 2), 1e-12 * mu);
  EXPECT_NEAR(s.energy_density, 0.5 * mu * gamma * gamma, 1e-12 * mu);  // W = mu/2 (I1 - 3)
}

// Neo-Hookean uniaxial tension at 50% stretch (lambda = 1.5), lateral stretch found so
// that the lateral stress vanishes. Nearly incompressible (nu = 0.4999): the axial
// Cauchy stress is the incompressible closed form mu (lambda^2 - 1 / lambda) (Treloar,
// The Physics of Rubber Elasticity, 1975) within 0.1%, and J = 1 within 1e-3; the
// nominal stress P_xx = sigma_xx / lambda likewise.
TEST(Material, NeoHookeanUniaxialAt50PercentMatchesClosedForm) {
  const MaterialParameters m = rubber(0.4999);
  const double mu = m.shear_modulus(), kappa = m.bulk_modulus(), lambda = 1.5;
  auto stress = [&](double lateral) {
    Mat3 F = Mat3::Identity();
    F(0, 0) = lambda;
    F(1, 1) = F(2, 2) = lateral;
    const double J = F.determinant();
    return std::pair{Mat3(neo_hookean_stress(F, J, mu, kappa).kirchhoff / J), J};
  };
  double lo = 0.5, hi = 1.0;  // sigma_yy(lo) < 0 < sigma_yy(hi)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stress(mid).first(1, 1) > 0.0 ? hi : lo) = mid;
  }
  const auto [sigma, J] = stress(0.5 * (lo + hi));
  const double closed = mu * (lambda * lambda - 1.0 / lambda);
  EXPECT_NEAR(sigma(0, 0) / closed, 1.0, 1e-3);
  EXPECT_NEAR(J, 1.0, 1e-3);
  EXPECT_NEAR(sigma(1, 1), 0.0, 1e-9 * mu);
  EXPECT_NEAR(sigma(0, 0) / lambda * J / (mu * (lambda - 1.0 / (lambda * lambda))), 1.0, 1e-3);
}

// Mooney-Rivlin simple shear at gamma = 0.5 (J = 1): Rivlin's universal relations for
// an incompressible isotropic solid (Ogden 1984, sec. 5.2.2) with W1 = C10, W2 = C01:
// sigma_xy = 2 (C10 + C01) gamma, sigma_xx - sigma_yy = 2 (C10 + C01) gamma^2,
// sigma_yy - sigma_zz = -2 C01 gamma^2, W = (C10 + C01) gamma^2. Relative 1e-12.
TEST(Material, MooneyRivlinSimpleShearAt50PercentMatchesRivlinsRelations) {
  const double c10 = 0.4e6, c01 = 0.15e6, kappa = 1e8, gamma = 0.5, scale = c10 + c01;
  Mat3 F = Mat3::Identity();
  F(0, 1) = gamma;
  const PointStress s = mooney_rivlin_stress(F, F.determinant(), c10, c01, kappa);
  const Mat3 sigma = s.kirchhoff;  // J = 1
  EXPECT_NEAR(sigma(0, 1), 2 * (c10 + c01) * gamma, 1e-12 * scale);
  EXPECT_NEAR(sigma(0, 0) - sigma(1, 1), 2 * (c10 + c01) * gamma * gamma, 1e-12 * scale);
  EXPECT_NEAR(sigma(1, 1) - sigma(2, 2), -2 * c01 * gamma * gamma, 1e-12 * scale);
  EXPECT_NEAR(s.energy_density, (c10 + c01) * gamma * gamma, 1e-12 * scale);
}

// Mooney-Rivlin uniaxial tension at 50% stretch, lateral stress zero, nearly
// incompressible (kappa / mu = 1e4): the incompressible closed form (Treloar 1975;
// the Mooney plot) sigma_xx = 2 (lambda^2 - 1/lambda)(C10 + C01 / lambda) within 0.1%.
TEST(Material, MooneyRivlinUniaxialAt50PercentMatchesClosedForm) {
  const double c10 = 0.4e6, c01 = 0.15e6, kappa = 1e4 * 2 * (c10 + c01), lambda = 1.5;
  auto stress = [&](double lateral) {
    Mat3 F = Mat3::Identity();
    F(0, 0) = lambda;
    F(1, 1) = F(2, 2) = lateral;
    const double J = F.determinant();
    return std::pair{Mat3(mooney_rivlin_stress(F, J, c10, c01, kappa).kirchhoff / J), J};
  };
  double lo = 0.5, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stress(mid).first(1, 1) > 0.0 ? hi : lo) = mid;
  }
  const auto [sigma, J] = stress(0.5 * (lo + hi));
  const double closed = 2 * (lambda * lambda - 1 / lambda) * (c10 + c01 / lambda);
  EXPECT_NEAR(sigma(0, 0) / closed, 1.0, 1e-3);
  EXPECT_NEAR(J, 1.0, 1e-3);
}

// C01 = 0 is the Neo-Hookean law with mu = 2 C10 (to round-off), and the small-strain
// moduli of a Mooney-Rivlin material are those of that Neo-Hookean material.
TEST(Material, MooneyRivlinWithoutC01IsNeoHookean) {
  const MaterialParameters nh = rubber(0.49);
  MaterialParameters mr;
  mr.model = MaterialModel::MooneyRivlin;
  mr.mooney_c10 = nh.shear_modulus() / 2;
  mr.mooney_kappa = nh.bulk_modulus();
  EXPECT_NEAR(mr.small_strain_youngs_modulus() / nh.youngs_modulus, 1.0, 1e-14);
  EXPECT_NEAR(mr.small_strain_poisson_ratio(), nh.poisson_ratio, 1e-14);
  EXPECT_NEAR(mr.lame_lambda() / nh.lame_lambda(), 1.0, 1e-12);
  Mat3 F;
  F << 1.3, 0.2, -0.1, 0.05, 0.8, 0.15, -0.2, 0.1, 1.1;
  const double J = F.determinant();
  const Mat3 a = mooney_rivlin_stress(F, J, mr.mooney_c10, 0.0, mr.mooney_kappa).kirchhoff;
  const Mat3 b = neo_hookean_stress(F, J, nh.shear_modulus(), nh.bulk_modulus()).kirchhoff;
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * b.cwiseAbs().maxCoeff());
}

TEST(Material, MooneyRivlinParametersAreValidated) {
  MaterialParameters m;
  m.model = MaterialModel::MooneyRivlin;
  m.mooney_c10 = 0.3e6;
  m.mooney_kappa = 1e8;
  EXPECT_NO_THROW(m.validate());
  m.mooney_c01 = -1.0;
  EXPECT_THROW(m.validate(), InvalidParameter);
  m.mooney_c01 = 0.0;
  m.mooney_kappa = 0.0;
  EXPECT_THROW(m.validate(), InvalidParameter);
  EXPECT_EQ(parse_material_model("mooney-rivlin"), MaterialModel::MooneyRivlin);
}
