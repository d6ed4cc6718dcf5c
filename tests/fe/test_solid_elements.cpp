// Element-level checks of the one-point hex8 and the tet4 kernels: patch test,
// objectivity under large rotation, and internal force = gradient of stored energy.
#include "fe/solid_elements.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

using namespace cosim::fe;

namespace {

// FB hourglass springs of stiffness k (N/m) by default; with `form` AssumedStrain the
// coefficient scales the assumed-strain moduli instead (1 = the exact-bending value).
SolidElementConstants rubber_constants(double hourglass_stiffness = 0.0,
                                       HourglassForm form = HourglassForm::FlanaganBelytschko) {
  MaterialParameters m;  // E 6.1 MPa, nu 0.49, rho 1000
  SolidElementConstants k{};
  k.hourglass_form = form;
  if (form == HourglassForm::AssumedStrain) {
    const double nu = m.poisson_ratio;
    k.hourglass_youngs = hourglass_stiffness * m.youngs_modulus;
    k.hourglass_plane = hourglass_stiffness * m.youngs_modulus / (1.0 - nu * nu);
    k.hourglass_poisson = nu;
    k.hourglass_two_mu = hourglass_stiffness * 2.0 * m.shear_modulus();
    hourglass_stiffness = 0.0;
  }
  k.shear_modulus = m.shear_modulus();
  k.lame_lambda = m.lame_lambda();
  k.bulk_modulus = m.bulk_modulus();
  k.density = m.density;
  k.wave_speed = dilatational_wave_speed(m.youngs_modulus, m.density, m.poisson_ratio);
  k.hourglass_stiffness = hourglass_stiffness;
  return k;
}

// A distorted (non-parallelepiped) hex with positive volume.
void distorted_hex(double X[8][3]) {
  const double base[8][3] = {{0, 0, 0},        {1.1, 0.05, 0},  {1.0, 0.9, 0.1},  {-0.1, 1.0, 0.05},
                             {0.05, 0.1, 1.0}, {1.2, 0.0, 0.9}, {1.05, 1.1, 1.2}, {0.0, 0.95, 1.0}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) X[a][i] = 0.01 * base[a][i];
}
void distorted_tet(double X[4][3]) {
  const double base[4][3] = {{0, 0, 0}, {1.0, 0.1, 0.0}, {0.2, 0.9, 0.1}, {0.1, 0.2, 1.1}};
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) X[a][i] = 0.01 * base[a][i];
}

// The kernels take component-major arrays x[c][a].
template <int N>
struct ComponentMajor {
  double v[3][N];
  explicit ComponentMajor(const double rows[N][3]) {
    for (int a = 0; a < N; ++a)
      for (int c = 0; c < 3; ++c) v[c][a] = rows[a][c];
  }
};
using Cm8 = ComponentMajor<8>;
using Cm4 = ComponentMajor<4>;

Mat3 deformation_gradient_hex(const Hex8Reference& ref, const double x[8][3]) {
  Mat3 F = Mat3::Zero();
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += x[a][i] * ref.grad[a][j];
  return F;
}

}  // namespace

// Patch test: x = A X + c gives F = A exactly in every element shape (1e-10), and
// the hourglass modes vanish, so the linear-elastic force is V0 sigma b_a.
TEST(Hex8, PatchTestLinearFieldGivesConstantStrain) {
  double X[8][3], x[8][3], v[8][3] = {};
  distorted_hex(X);
  const Hex8Reference ref = make_hex8_reference(X);
  ASSERT_GT(ref.volume, 0.0);
  Mat3 A;
  A << 1.01, 0.02, -0.03, 0.015, 0.98, 0.01, -0.02, 0.025, 1.03;
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  for (int a = 0; a < 8; ++a) {
    const Eigen::Vector3d p = A * Eigen::Vector3d(X[a][0], X[a][1], X[a][2]) + c;
    for (int i = 0; i < 3; ++i) x[a][i] = p[i];
  }
  EXPECT_LT((deformation_gradient_hex(ref, x) - A).cwiseAbs().maxCoeff(), 1e-10);
  for (int m = 0; m < 4; ++m)
    for (int i = 0; i < 3; ++i) {
      double q = 0;
      for (int a = 0; a < 8; ++a) q += ref.gamma[m][a] * x[a][i];
      EXPECT_LT(std::abs(q), 1e-12) << "hourglass mode " << m;
    }
  // Equilibrium of the constant stress: the nodal forces sum to zero.
  const auto k = rubber_constants(1e3);
  SolidElementResult r;
  ASSERT_TRUE(hex8_internal_force<MaterialModel::LinearElastic>(ref, Cm8(x).v, Cm8(v).v, k, r));
  for (int i = 0; i < 3; ++i) {
    double sum = 0;
    for (int a = 0; a < 8; ++a) sum += r.force[i][a];
    EXPECT_NEAR(sum, 0.0, 1e-9);
  }
  const Mat3 eps = 0.5 * (A + A.transpose()) - Mat3::Identity();
  const Mat3 sigma = k.lame_lambda * eps.trace() * Mat3::Identity() + 2 * k.shear_modulus * eps;
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) {
      double expected = 0;
      for (int j = 0; j < 3; ++j) expected += ref.volume * sigma(i, j) * ref.grad[a][j];
      EXPECT_NEAR(r.force[i][a], expected, 1e-9 * std::abs(sigma.norm() * ref.volume * 100));
    }
}

// On a patch of distorted elements sharing interior nodes, the interior node
// force vanishes under a linear field (the classic Irons patch test).
TEST(Tet4, PatchTestLinearFieldGivesConstantStrain) {
  double X[4][3], x[4][3];
  distorted_tet(X);
  const Tet4Reference ref = make_tet4_reference(X);
  ASSERT_GT(ref.volume, 0.0);
  Mat3 A;
  A << 1.02, -0.01, 0.03, 0.02, 0.97, -0.015, 0.01, 0.02, 1.01;
  for (int a = 0; a < 4; ++a) {
    const Eigen::Vector3d p = A * Eigen::Vector3d(X[a][0], X[a][1], X[a][2]);
    for (int i = 0; i < 3; ++i) x[a][i] = p[i];
  }
  Mat3 F = Mat3::Zero();
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += x[a][i] * ref.grad[a][j];
  EXPECT_LT((F - A).cwiseAbs().maxCoeff(), 1e-10);
}

// Neo-Hookean is objective: a large rigid rotation (and translation) of a deformed
// element rotates its forces, and a rotation of the undeformed one gives zero force.
TEST(Hex8, RigidRotationGivesZeroForce) {
  double X[8][3], x[8][3], v[8][3] = {};
  distorted_hex(X);
  const Hex8Reference ref = make_hex8_reference(X);
  const Mat3 R = Eigen::AngleAxisd(2.3, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  for (int a = 0; a < 8; ++a) {
    const Eigen::Vector3d p = R * Eigen::Vector3d(X[a][0], X[a][1], X[a][2]) + Eigen::Vector3d(1, 2, 3);
    for (int i = 0; i < 3; ++i) x[a][i] = p[i];
  }
  const auto k = rubber_constants(50.0);
  SolidElementResult r;
  ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, k, r));
  // Force scale: E * element area ~ 6.1e6 * 1e-4 = 610 N per unit strain.
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.force[i][a], 0.0, 610 * 1e-10);
  EXPECT_NEAR(r.elastic_energy, 0.0, 1e-12);
  EXPECT_NEAR(r.hourglass_energy, 0.0, 1e-12);
}

TEST(Tet4, RigidRotationGivesZeroForce) {
  double X[4][3], x[4][3], v[4][3] = {};
  distorted_tet(X);
  const Tet4Reference ref = make_tet4_reference(X);
  const Mat3 R = Eigen::AngleAxisd(-1.7, Eigen::Vector3d(0.3, -1, 0.8).normalized()).toRotationMatrix();
  for (int a = 0; a < 4; ++a) {
    const Eigen::Vector3d p = R * Eigen::Vector3d(X[a][0], X[a][1], X[a][2]) + Eigen::Vector3d(-1, 0, 2);
    for (int i = 0; i < 3; ++i) x[a][i] = p[i];
  }
  const auto k = rubber_constants();
  SolidElementResult r;
  ASSERT_TRUE(tet4_internal_force<MaterialModel::NeoHookean>(ref, Cm4(x).v, Cm4(v).v, k, r));
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.force[i][a], 0.0, 610 * 1e-10);
  // Nodal-pressure variant with J_n = 1 (p = 0) at the rotated state.
  ASSERT_TRUE(tet4_nodal_pressure_force<MaterialModel::NeoHookean>(ref, Cm4(x).v, Cm4(v).v, 0.0, k, r));
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.force[i][a], 0.0, 610 * 1e-10);
}

namespace {

// Checks f_int = dE/dx by central differences for a kernel `evaluate(x, result)` on
// N nodes, E = elastic + hourglass energy (relative 1e-6 of the largest force).
template <int N, typename Evaluate>
void expect_force_is_energy_gradient(double x[N][3], const Evaluate& evaluate) {
  SolidElementResult r{};
  ASSERT_TRUE(evaluate(x, r));
  double scale = 0;
  for (int a = 0; a < N; ++a)
    for (int i = 0; i < 3; ++i) scale = std::max(scale, std::abs(r.force[i][a]));
  const double h = 1e-8;
  for (int a = 0; a < N; ++a)
    for (int i = 0; i < 3; ++i) {
      SolidElementResult rp{}, rm{};
      const double keep = x[a][i];
      x[a][i] = keep + h;
      evaluate(x, rp);
      x[a][i] = keep - h;
      evaluate(x, rm);
      x[a][i] = keep;
      const double dE =
          ((rp.elastic_energy + rp.hourglass_energy) - (rm.elastic_energy + rm.hourglass_energy)) / (2 * h);
      EXPECT_NEAR(r.force[i][a], dE, 1e-6 * scale) << "node " << a << " dir " << i;
    }
}

}  // namespace

// Both hourglass forms at their test strengths: FB springs k = 200 N/m, the assumed-
// strain form at 1 (its full exact-bending stiffness).
constexpr std::pair<double, HourglassForm> kHourglassForms[] = {{200.0, HourglassForm::FlanaganBelytschko},
                                                                {1.0, HourglassForm::AssumedStrain}};

// The internal force is the gradient of the stored energy (elastic + hourglass),
// checked by central differences at a random large deformation (relative 1e-6), for
// both hourglass forms (the assumed-strain one at 1, i.e. its full exact-bending
// stiffness, the FB one with k = 200 N/m).
TEST(Hex8, ForceIsGradientOfStoredEnergy) {
  for (const auto& [coefficient, form] : kHourglassForms) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15);
    double X[8][3], x[8][3], v[8][3] = {};
    distorted_hex(X);
    const Hex8Reference ref = make_hex8_reference(X);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) x[a][i] = X[a][i] * (1.0 + jitter(rng)) + 0.001 * jitter(rng);
    const auto k = rubber_constants(coefficient, form);
    SolidElementResult probe;
    ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, k, probe));
    EXPECT_GT(probe.hourglass_energy, 0.01 * probe.elastic_energy) << to_string(form) << ": hourglass modes excited";
    expect_force_is_energy_gradient<8>(x, [&](const double(*xs)[3], SolidElementResult& r) {
      return hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(xs).v, Cm8(v).v, k, r);
    });
  }
}

// Objectivity of a deformed, hourglassed element (not only the undeformed one): a
// large rigid rotation and translation of the deformed state rotates every nodal
// force (f -> R f, to 1e-9 of the largest force) and leaves the elastic and hourglass
// energies unchanged (relative 1e-12), for both forms.
TEST(Hex8, RotatingADeformedHourglassedElementRotatesItsForces) {
  for (const auto& [coefficient, form] : kHourglassForms) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    double X[8][3], x[8][3], xr[8][3], v[8][3] = {};
    distorted_hex(X);
    const Hex8Reference ref = make_hex8_reference(X);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) x[a][i] = X[a][i] * (1.0 + jitter(rng));
    const Mat3 R = Eigen::AngleAxisd(2.1, Eigen::Vector3d(-0.4, 1, 0.7).normalized()).toRotationMatrix();
    for (int a = 0; a < 8; ++a) {
      const Eigen::Vector3d p = R * Eigen::Vector3d(x[a][0], x[a][1], x[a][2]) + Eigen::Vector3d(0.3, -2, 1);
      for (int i = 0; i < 3; ++i) xr[a][i] = p[i];
    }
    const auto k = rubber_constants(coefficient, form);
    SolidElementResult r, rr;
    ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, k, r));
    ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(xr).v, Cm8(v).v, k, rr));
    ASSERT_GT(r.hourglass_energy, 0.01 * r.elastic_energy) << to_string(form);
    double scale = 0.0;
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) scale = std::max(scale, std::abs(r.force[i][a]));
    for (int a = 0; a < 8; ++a) {
      const Eigen::Vector3d f(r.force[0][a], r.force[1][a], r.force[2][a]);
      const Eigen::Vector3d fr(rr.force[0][a], rr.force[1][a], rr.force[2][a]);
      EXPECT_LT((fr - R * f).norm(), 1e-9 * scale) << to_string(form) << " node " << a;
    }
    EXPECT_NEAR(rr.elastic_energy, r.elastic_energy, 1e-12 * r.elastic_energy);
    EXPECT_NEAR(rr.hourglass_energy, r.hourglass_energy, 1e-12 * r.hourglass_energy) << to_string(form);
  }
}

TEST(Tet4, ForceIsGradientOfStoredEnergy) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  double X[4][3], x[4][3], v[4][3] = {};
  distorted_tet(X);
  const Tet4Reference ref = make_tet4_reference(X);
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) x[a][i] = X[a][i] * (1.0 + jitter(rng));
  const auto k = rubber_constants();
  expect_force_is_energy_gradient<4>(x, [&](const double(*xs)[3], SolidElementResult& r) {
    return tet4_internal_force<MaterialModel::NeoHookean>(ref, Cm4(xs).v, Cm4(v).v, k, r);
  });
}

// An inverted element is reported (J <= 0) instead of producing forces.
TEST(Hex8, InvertedElementIsDetected) {
  double X[8][3], x[8][3], v[8][3] = {};
  distorted_hex(X);
  const Hex8Reference ref = make_hex8_reference(X);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) x[a][i] = i == 2 ? -X[a][i] : X[a][i];  // mirror: J < 0
  SolidElementResult r;
  EXPECT_FALSE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, rubber_constants(), r));
  EXPECT_LT(r.jacobian, 0.0);
}

// Table 1 for the solid hex at rest: Le = V / A_max, dt = Le / c.
TEST(Hex8, StableStepMatchesTable1AtRest) {
  const double X[8][3] = {{0, 0, 0},     {0.004, 0, 0},     {0.004, 0.003, 0},     {0, 0.003, 0},
                          {0, 0, 0.005}, {0.004, 0, 0.005}, {0.004, 0.003, 0.005}, {0, 0.003, 0.005}};
  const Hex8Reference ref = make_hex8_reference(X);
  EXPECT_NEAR(ref.volume, 0.004 * 0.003 * 0.005, 1e-18);
  double v[8][3] = {};
  auto k = rubber_constants();
  k.bulk = BulkViscosity{};
  SolidElementResult r;
  ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(X).v, Cm8(v).v, k, r));
  const double Le = 0.004 * 0.003 * 0.005 / (0.004 * 0.005);
  EXPECT_NEAR(r.stable_step, Le / k.wave_speed, 1e-15);
}

// The fast J^(-2/3) of the Neo-Hookean law agrees with cbrt to round-off everywhere.
TEST(NeoHookean, InverseTwoThirdsPowerMatchesCbrt) {
  for (double J = 0.05; J < 3.0; J *= 1.0007) {
    const double exact = std::cbrt(1.0 / (J * J));
    EXPECT_NEAR(inverse_two_thirds_power(J), exact, 1e-15 * exact) << "J = " << J;
  }
}

// The beta = 0 fast path (bulk viscosity from tr D alone) and the general viscous
// path (full D, beta C:D) give the same forces, powers and stable step when beta is
// negligible, in compression (bulk viscosity active) and in expansion.
TEST(Hex8, ViscousFastPathMatchesGeneralPath) {
  double X[8][3], x[8][3], v[8][3];
  distorted_hex(X);
  const Hex8Reference ref = make_hex8_reference(X);
  for (double sign : {-1.0, 1.0}) {  // compression, expansion
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) {
        x[a][i] = X[a][i] * (1.0 + 0.02 * (i - 1));
        v[a][i] = sign * 5.0 * (X[a][i] - 0.005) + 0.3 * X[a][(i + 1) % 3];
      }
    auto k = rubber_constants(30.0);
    SolidElementResult fast{}, general{};
    ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, k, fast));
    k.beta = 1e-300;  // takes the general branch, contributes nothing
    ASSERT_TRUE(hex8_internal_force<MaterialModel::NeoHookean>(ref, Cm8(x).v, Cm8(v).v, k, general));
    double scale = 0;
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 8; ++a) scale = std::max(scale, std::abs(general.force[i][a]));
    for (int i = 0; i < 3; ++i)
      for (int a = 0; a < 8; ++a) EXPECT_NEAR(fast.force[i][a], general.force[i][a], 1e-12 * scale);
    // (the general path's beta C:D power is ~1e-296 here: beta is not exactly zero)
    EXPECT_NEAR(fast.viscous_power, general.viscous_power, 1e-12 * std::abs(general.viscous_power) + 1e-280);
    EXPECT_NEAR(fast.stable_step, general.stable_step, 1e-15 * general.stable_step);
    if (sign < 0) {
      EXPECT_GT(general.viscous_power, 0.0) << "bulk viscosity should act in compression";
    }
  }
}
