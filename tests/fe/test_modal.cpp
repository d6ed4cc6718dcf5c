// Modal analysis (fe/modal.hpp) against analytic results: the lumped axial chain of a
// guided bar (exact), rigid modes of free bodies, a slender rubber cantilever against
// Euler-Bernoulli bending, St-Venant torsion and bar elongation, the mode classifier
// on synthetic fields, and the explicit solver's free vibration started in mode 1
// (the frequency the explicit run shows is the modal one, and both are Euler-Bernoulli's).
#include "fe/modal.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <complex>
#include <numbers>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/stiffness.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::nodes_at;

namespace {

constexpr double kPi = std::numbers::pi;

ModelOptions quiet_options() {
  ModelOptions options;
  options.global_step_estimate = false;  // modal runs need no stable step
  return options;
}

// A bar of n elements of length `le` and square section `side` along x, linear elastic with nu = 0 (so that the
// sections stay plane and the bar is an exact spring-mass chain), y and z fixed
// everywhere: the free DOFs are the axial ones, k = E A / Le per element and lumped
// masses rho A Le (interior planes), rho A Le / 2 (end planes).
Model guided_bar(int n, double le, double side, bool clamp_root) {
  BoxMeshSpec spec;
  spec.lx = n * le;
  spec.ly = side;
  spec.lz = side;
  spec.nx = n;
  MaterialParameters m;
  m.model = MaterialModel::LinearElastic;
  m.poisson_ratio = 0.0;
  // FB hourglass springs: with x-only DOFs the assumed-strain form leaves the slender
  // elements' bending-type hourglass modes (section rotation with an interior bubble,
  // as in an incompatible-modes hex) below the axial ones, and these tests are about
  // the axial chain.
  const HourglassControl fb{1.0, 0.0, HourglassForm::FlanaganBelytschko};
  Model model(make_box_mesh(spec), {BlockSettings{m, {}, fb}}, quiet_options());
  std::vector<Index> all(model.num_nodes());
  for (Index i = 0; i < model.num_nodes(); ++i) all[i] = i;
  model.fix_nodes(all, 6u);  // y and z
  if (clamp_root) model.fix_nodes(nodes_at(model.mesh(), 0, 0.0), 1u);
  model.initialize();
  return model;
}

// Largest relative residual |K phi - w^2 M phi| / |K phi| over the modes (free DOFs
// only: the reactions at constrained DOFs are not part of the eigenproblem), and the
// largest deviation of Phi^T M Phi from the identity.
std::pair<double, double> eigen_checks(const Model& model, const ModalResult& r) {
  const Eigen::SparseMatrix<double> K = assemble_reference_stiffness(model);
  const std::vector<double> mass = lumped_mass_vector(model);
  Eigen::VectorXd free_dof(K.rows());
  for (Index i = 0; i < model.num_nodes(); ++i)
    for (int c = 0; c < 3; ++c)
      free_dof[3 * i + c] = (!model.is_prescribed(i) && !(model.fixed_mask()[i] >> c & 1u)) ? 1.0 : 0.0;
  const Eigen::Map<const Eigen::VectorXd> M(mass.data(), static_cast<Eigen::Index>(mass.size()));
  double residual = 0.0;
  for (Eigen::Index k = 0; k < r.shapes.cols(); ++k) {
    const Eigen::VectorXd Kphi = K * r.shapes.col(k);
    const double w2 = r.angular_frequencies[k] * r.angular_frequencies[k];
    const Eigen::VectorXd res = (Kphi - w2 * M.cwiseProduct(r.shapes.col(k))).cwiseProduct(free_dof);
    residual = std::max(residual, res.norm() / Kphi.cwiseProduct(free_dof).norm());
  }
  const Eigen::MatrixXd gram = r.shapes.transpose() * M.asDiagonal() * r.shapes;
  const double orthonormality = (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
  return {residual, orthonormality};
}

// ---- signal helpers for the explicit free vibration ----------------------------

// Frequency (Hz) from the zero crossings of y(t) (linear interpolation between
// samples): (number of half periods) / (2 x time between the first and last crossing).
double zero_crossing_frequency(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < y.size(); ++i)
    if ((y[i - 1] < 0.0) != (y[i] < 0.0))
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]));
  if (crossings.size() < 3) return 0.0;
  return (crossings.size() - 1) / (2.0 * (crossings.back() - crossings.front()));
}

// Radix-2 Cooley-Tukey FFT in place (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2.0 * kPi / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1.0;
      for (std::size_t k = 0; k < len / 2; ++k, wk *= w) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

// Dominant frequency (Hz) of y(t): resampled onto 4096 uniform samples, Hann window,
// zero-padded 8x, and the peak bin refined by a parabola through the log magnitudes of
// it and its neighbours (Gaussian interpolation; for a Hann window its bias is below
// 2% of a bin, i.e. < 0.03% of f here: Gasior & Gonzalez, CERN AB-Note-2004-021).
double fft_peak_frequency(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t samples = 4096, padded = 8 * samples;
  const double t0 = t.front(), span = t.back() - t.front(), dt = span / (samples - 1);
  std::vector<std::complex<double>> a(padded, 0.0);
  std::size_t j = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double ti = t0 + i * dt;
    while (j + 2 < t.size() && t[j + 1] < ti) ++j;
    const double s = std::clamp((ti - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    const double hann = 0.5 - 0.5 * std::cos(2.0 * kPi * i / (samples - 1));
    a[i] = hann * ((1.0 - s) * y[j] + s * y[j + 1]);
  }
  fft(a);
  std::size_t peak = 1;
  for (std::size_t k = 2; k < padded / 2; ++k)
    if (std::abs(a[k]) > std::abs(a[peak])) peak = k;
  const double l = std::log(std::abs(a[peak - 1])), c = std::log(std::abs(a[peak])),
               r = std::log(std::abs(a[peak + 1]));
  const double shift = 0.5 * (l - r) / (l - 2.0 * c + r);
  return (peak + shift) / (padded * dt);
}

}  // namespace

// Clamped-free guided bar of N = 10 elements: the axial chain's exact modes
// w_k = 2 c / Le sin((2k - 1) pi / (4N)) (lumped masses, half mass at the free end),
// c = sqrt(E / rho); shapes u_j ~ sin((2k - 1) j pi / (2N)) at plane j. Relative 1e-9.
TEST(Modal, GuidedClampedBarMatchesDiscreteAxialChain) {
  const int n = 10;
  const double side = 0.01, c = std::sqrt(6.1e6 / 1000.0);
  const Model model = guided_bar(n, side, side, true);
  const ModalResult r = compute_modes(model, 3);
  ASSERT_EQ(r.frequencies_hz.size(), 3u);
  EXPECT_EQ(r.free_dofs, 4 * n);  // 4 nodes per plane, the root plane clamped
  for (int k = 1; k <= 3; ++k) {
    const double w = 2.0 * c / side * std::sin((2 * k - 1) * kPi / (4 * n));
    EXPECT_NEAR(r.angular_frequencies[k - 1] / w, 1.0, 1e-9) << "mode " << k;
    EXPECT_NEAR(r.frequencies_hz[k - 1], r.angular_frequencies[k - 1] / (2 * kPi), 1e-12);
    EXPECT_EQ(r.kinds[k - 1], ModeKind::Elongation) << "mode " << k;
    // Shape: plane-uniform, proportional to the analytic one, zero at the clamp.
    const Mesh& mesh = model.mesh();
    const Index tip = nodes_at(mesh, 0, n * side).front();
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      const double j = mesh.x[i] / side;
      const double expected = std::sin((2 * k - 1) * j * kPi / (2 * n)) / std::sin((2 * k - 1) * kPi / 2);
      EXPECT_NEAR(r.shapes(3 * i, k - 1) / r.shapes(3 * tip, k - 1), expected, 1e-8) << "mode " << k << " node " << i;
      EXPECT_EQ(r.shapes(3 * i + 1, k - 1), 0.0);
      EXPECT_EQ(r.shapes(3 * i + 2, k - 1), 0.0);
    }
  }
  const auto [residual, orthonormality] = eigen_checks(model, r);
  EXPECT_LT(residual, 1e-8);
  EXPECT_LT(orthonormality, 1e-10);
}

// A 2-DOF chain (two guided elements, the eight axial DOFs solved densely since
// Lanczos needs more DOFs than modes): the lumped generalized eigenproblem
// [2k -k; -k k] u = w^2 [m 0; 0 m/2] u, k = E A / Le, m = rho A Le, has
// w = 2 sqrt(k/m) sin(pi/8), 2 sqrt(k/m) sin(3 pi/8); the other six modes are the
// sections' axial warping (shear and hourglass), far above for a 2 mm section.
TEST(Modal, TwoDofChainDenseSolveMatchesAnalytic) {
  const double le = 0.01, c = std::sqrt(6.1e6 / 1000.0);
  const Model model = guided_bar(2, le, 0.002, true);
  const ModalResult r = compute_modes(model, 8);
  ASSERT_EQ(r.free_dofs, 8);
  EXPECT_EQ(r.iterations, 0);  // the dense path
  EXPECT_NEAR(r.angular_frequencies[0] / (2 * c / le * std::sin(kPi / 8)), 1.0, 1e-12);
  EXPECT_NEAR(r.angular_frequencies[1] / (2 * c / le * std::sin(3 * kPi / 8)), 1.0, 1e-12);
  EXPECT_GT(r.angular_frequencies[2], 2.0 * r.angular_frequencies[1]);
  EXPECT_EQ(r.kinds[0], ModeKind::Elongation);
  EXPECT_EQ(r.kinds[1], ModeKind::Elongation);
  for (std::size_t k = 1; k < r.frequencies_hz.size(); ++k) EXPECT_GE(r.frequencies_hz[k], r.frequencies_hz[k - 1]);
  EXPECT_LT(eigen_checks(model, r).second, 1e-12);
}

// Free-free guided bar: one rigid mode (axial translation, w ~ 0, kind rigid), then
// the chain's w_k = 2 c / Le sin(k pi / (2N)); with include_rigid_modes = false the
// rigid mode is dropped and the elastic ones are returned.
TEST(Modal, FreeFreeBarRigidModeKeptOrDropped) {
  const int n = 10;
  const double side = 0.01, c = std::sqrt(6.1e6 / 1000.0);
  const Model model = guided_bar(n, side, side, false);
  const double w1 = 2.0 * c / side * std::sin(kPi / (2 * n)), w2 = 2.0 * c / side * std::sin(2 * kPi / (2 * n));

  const ModalResult kept = compute_modes(model, 3);
  EXPECT_EQ(kept.rigid_modes, 1);
  EXPECT_EQ(kept.kinds[0], ModeKind::Rigid);
  EXPECT_LT(kept.angular_frequencies[0], 1e-5 * w1);
  EXPECT_NEAR(kept.angular_frequencies[1] / w1, 1.0, 1e-9);
  EXPECT_NEAR(kept.angular_frequencies[2] / w2, 1.0, 1e-9);
  EXPECT_EQ(kept.kinds[1], ModeKind::Elongation);

  ModalOptions drop;
  drop.include_rigid_modes = false;
  const ModalResult elastic = compute_modes(model, 2, drop);
  ASSERT_EQ(elastic.frequencies_hz.size(), 2u);
  EXPECT_EQ(elastic.rigid_modes, 1);
  EXPECT_NEAR(elastic.angular_frequencies[0] / w1, 1.0, 1e-9);
  EXPECT_NEAR(elastic.angular_frequencies[1] / w2, 1.0, 1e-9);
  EXPECT_EQ(elastic.kinds[0], ModeKind::Elongation);
}

// Nodes driven by prescribe_motion are constrained like fixed ones: a cantilever
// clamped by a (motionless) prescribed pose has the frequencies of the fixed one, and
// its shapes are zero there.
TEST(Modal, PrescribedNodesAreConstrainedLikeFixedOnes) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 10;
  Model fixed(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, quiet_options());
  Model driven(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, quiet_options());
  const auto root = nodes_at(fixed.mesh(), 0, 0.0);
  fixed.fix_nodes(root);
  driven.prescribe_motion(root, [](double) { return RigidPose{}; });
  fixed.initialize();
  driven.initialize();
  const ModalResult a = compute_modes(fixed, 3), b = compute_modes(driven, 3);
  EXPECT_EQ(a.free_dofs, b.free_dofs);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.frequencies_hz[k] / a.frequencies_hz[k], 1.0, 1e-10);
  for (Index i : root)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(b.shapes(3 * i + c, 0), 0.0);
}

// An unconstrained 3D block has six rigid modes (the shift below zero keeps
// K - sigma M factorable); dropping them gives its first elastic modes, the same as
// the seventh and eighth when they are kept.
TEST(Modal, UnconstrainedBlockHasSixRigidModes) {
  BoxMeshSpec spec;
  spec.lx = 0.04;
  spec.ly = 0.02;
  spec.lz = 0.01;
  spec.nx = 8;
  spec.ny = 4;
  spec.nz = 2;
  Model model(make_box_mesh(spec), {BlockSettings{MaterialParameters{}, {}, {}}}, quiet_options());
  model.initialize();
  const ModalResult all = compute_modes(model, 8);
  EXPECT_EQ(all.rigid_modes, 6);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(all.kinds[k], ModeKind::Rigid) << k;
  EXPECT_NE(all.kinds[6], ModeKind::Rigid);
  EXPECT_LT(all.angular_frequencies[5], 1e-6 * all.angular_frequencies[6]);
  ModalOptions drop;
  drop.include_rigid_modes = false;
  const ModalResult elastic = compute_modes(model, 2, drop);
  EXPECT_NEAR(elastic.frequencies_hz[0] / all.frequencies_hz[6], 1.0, 1e-8);
  EXPECT_NEAR(elastic.frequencies_hz[1] / all.frequencies_hz[7], 1.0, 1e-8);
  EXPECT_LT(eigen_checks(model, elastic).first, 1e-6);
}

// The slender rubber cantilever of the explicit tests (100 x 10 x 10 mm, 4 x 4 x 40
// hexes, E 6.1 MPa, nu 0.49, rho 1000), clamped at x = 0:
//  - modes 1 and 2: bending in y and in z, equal frequency by symmetry (1e-6), within
//    3% of Euler-Bernoulli f = 1.8751^2 / (2 pi L^2) sqrt(E I / (rho A));
//  - first torsion mode within 5% of St-Venant's f = sqrt(G J_t / (rho I_p)) / (4 L),
//    J_t = 0.1406 a^4 (square section; Timoshenko & Goodier, Theory of Elasticity,
//    1970, sec. 109), I_p = a^4 / 6;
//  - first elongation mode within 3% of the bar's f = sqrt(E / rho) / (4 L).
TEST(Modal, SlenderCantileverBendingTorsionElongation) {
  const Cantilever beam;
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, quiet_options());
  model.fix_nodes(nodes_at(model.mesh(), 0, 0.0));
  model.initialize();
  const ModalResult r = compute_modes(model, 8);
  ASSERT_EQ(r.kinds.size(), 8u);
  EXPECT_NEAR(std::abs(r.axis.x()), 1.0, 1e-12);

  const double eb = beam.euler_bernoulli_frequency();
  EXPECT_NEAR(r.frequencies_hz[0] / eb, 1.0, 0.03) << "modal " << r.frequencies_hz[0] << " Hz, EB " << eb;
  EXPECT_NEAR(r.frequencies_hz[1] / r.frequencies_hz[0], 1.0, 1e-6);
  ASSERT_EQ(r.kinds[0], ModeKind::Bending);
  ASSERT_EQ(r.kinds[1], ModeKind::Bending);
  EXPECT_GT(std::abs(r.measures[0].bending_direction.y()), 0.999);  // aligned by the degenerate-pair rule
  EXPECT_GT(std::abs(r.measures[1].bending_direction.z()), 0.999);

  const double a = beam.side, G = beam.material.shear_modulus(), rho = beam.material.density;
  const double torsion = std::sqrt(G * 0.1406 * std::pow(a, 4) / (rho * std::pow(a, 4) / 6.0)) / (4.0 * beam.length);
  const double elongation = std::sqrt(beam.material.youngs_modulus / rho) / (4.0 * beam.length);
  int first_torsion = -1, first_elongation = -1;
  for (int k = 0; k < 8; ++k) {
    if (r.kinds[k] == ModeKind::Torsion && first_torsion < 0) first_torsion = k;
    if (r.kinds[k] == ModeKind::Elongation && first_elongation < 0) first_elongation = k;
  }
  ASSERT_GE(first_torsion, 0);
  ASSERT_GE(first_elongation, 0);
  EXPECT_NEAR(r.frequencies_hz[first_torsion] / torsion, 1.0, 0.05)
      << "modal " << r.frequencies_hz[first_torsion] << " Hz, St-Venant " << torsion;
  EXPECT_NEAR(r.frequencies_hz[first_elongation] / elongation, 1.0, 0.03)
      << "modal " << r.frequencies_hz[first_elongation] << " Hz, bar " << elongation;
  // The kind is clear-cut: the winning measure carries > 90% of the total.
  for (int k : {0, 1, first_torsion, first_elongation}) {
    const ModeShapeMeasures& m = r.measures[k];
    const double top = std::max({m.bending, m.torsion, m.elongation});
    EXPECT_GT(top, 0.9 * (m.bending + m.torsion + m.elongation)) << "mode " << k;
  }
  const auto [residual, orthonormality] = eigen_checks(model, r);
  EXPECT_LT(residual, 1e-6);
  EXPECT_LT(orthonormality, 1e-10);
}

namespace {

// Free vibration of the explicit solver started in mode 1 of the same mesh
// (v(0) = s phi_1, tip amplitude 0.1% of L, no damping of any kind: no Rayleigh terms,
// no bulk viscosity, no viscous hourglass control), over `periods` periods. Returns
// (modal, zero-crossing, FFT) frequencies of the tip deflection along the mode's
// bending direction (Hz).
struct FreeVibration {
  double modal = 0.0, crossings = 0.0, fft = 0.0;
};
FreeVibration explicit_free_vibration(const Cantilever& beam, double periods) {
  ModelOptions options;
  options.bulk_viscosity = {0.0, 0.0};
  options.rayleigh = {0.0, 0.0};
  const BlockSettings block{beam.material, {}, {1.0, 0.0}};
  Model modal_model(beam.mesh(), {block}, quiet_options());
  const auto root = nodes_at(modal_model.mesh(), 0, 0.0);
  modal_model.fix_nodes(root);
  modal_model.initialize();
  const ModalResult modes = compute_modes(modal_model, 1);
  EXPECT_EQ(modes.kinds[0], ModeKind::Bending);
  const Eigen::VectorXd phi = modes.shapes.col(0);
  const Vec3 direction = modes.measures[0].bending_direction;
  FreeVibration out;
  out.modal = modes.frequencies_hz[0];

  Model model(beam.mesh(), {block}, options);
  model.fix_nodes(root);
  const Mesh& mesh = model.mesh();
  const auto tip = nodes_at(mesh, 0, beam.length);
  double tip_amplitude = 0.0;
  for (Index i : tip) tip_amplitude += direction.dot(phi.segment<3>(3 * i)) / tip.size();
  // Tip displacement amplitude A = 0.1% of L: v = w A phi / phi_tip.
  const double scale = 2 * kPi * out.modal * 1e-3 * beam.length / tip_amplitude;
  for (Index i = 0; i < mesh.num_nodes(); ++i) model.set_initial_velocity(i, scale * Vec3(phi.segment<3>(3 * i)));
  model.initialize();
  std::vector<double> t, y;
  const double end = periods / out.modal;
  while (model.time() < end) {
    model.step(model.stable_time_step());
    double deflection = 0.0;
    for (Index i : tip) deflection += direction.dot(model.displacement(i)) / tip.size();
    t.push_back(model.time());
    y.push_back(deflection);
  }
  out.crossings = zero_crossing_frequency(t, y);
  out.fft = fft_peak_frequency(t, y);
  return out;
}

void expect_explicit_matches_modal(const Cantilever& beam, double periods) {
  const FreeVibration f = explicit_free_vibration(beam, periods);
  const double eb = beam.euler_bernoulli_frequency();
  std::printf("EB %.4f Hz, modal %.4f Hz, explicit zero crossings %.4f Hz, explicit FFT %.4f Hz\n", eb, f.modal,
              f.crossings, f.fft);
  EXPECT_NEAR(f.crossings / f.modal, 1.0, 0.01) << "explicit " << f.crossings << " Hz, modal " << f.modal;
  EXPECT_NEAR(f.fft / f.modal, 1.0, 0.01) << "FFT " << f.fft << " Hz, modal " << f.modal;
  EXPECT_NEAR(f.fft / eb, 1.0, 0.03) << "FFT " << f.fft << " Hz, EB " << eb;
  EXPECT_NEAR(f.modal / eb, 1.0, 0.03) << "modal " << f.modal << " Hz, EB " << eb;
}

}  // namespace

// Issue requirement: the explicit solver started in mode 1 vibrates at the modal
// frequency within 1% (zero crossings of the tip deflection, and the FFT peak, over 10
// periods), and the FFT peak is within 3% of Euler-Bernoulli, as is `cosim modal`'s
// value. The 2 x 2 x 20 mesh keeps the run short (its f1 is within 0.01% of the
// 4 x 4 x 40 one); the Long variant runs the 4 x 4 x 40 mesh.
TEST(Modal, ExplicitFreeVibrationMatchesModalFrequency) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  expect_explicit_matches_modal(beam, 10.0);
}

TEST(Modal, ExplicitFreeVibrationFineMeshLong) { expect_explicit_matches_modal(Cantilever{}, 10.0); }

// The classifier on synthetic fields of a box along z (so the axis is found from the
// node cloud): a uniform axial field is elongation, a rigid rotation about the axis is
// torsion, a transverse field growing along the axis is bending with its direction.
TEST(Modal, ClassifierRecognisesSyntheticFields) {
  BoxMeshSpec spec;
  spec.lx = 0.01;
  spec.ly = 0.02;
  spec.lz = 0.1;
  spec.nx = 2;
  spec.ny = 3;
  spec.nz = 10;
  const Mesh mesh = make_box_mesh(spec);
  const Vec3 axis = long_axis(mesh);
  EXPECT_NEAR(axis.z(), 1.0, 1e-12);
  const std::vector<double> mass(mesh.num_nodes(), 1.0);
  Eigen::VectorXd axial = Eigen::VectorXd::Zero(3 * mesh.num_nodes()), twist = axial, bend = axial;
  const Vec3 d = Vec3(1.0, 2.0, 0.0).normalized();
  for (Index i = 0; i < mesh.num_nodes(); ++i) {
    const double z = mesh.z[i] / spec.lz;
    axial[3 * i + 2] = z;
    twist.segment<3>(3 * i) = z * Vec3::UnitZ().cross(Vec3(mesh.x[i] - 0.005, mesh.y[i] - 0.01, 0.0));
    bend.segment<3>(3 * i) = z * z * d;
  }
  const ModeShapeMeasures a = classify_mode_shape(mesh, mass, axial, axis, 10);
  const ModeShapeMeasures t = classify_mode_shape(mesh, mass, twist, axis, 10);
  const ModeShapeMeasures b = classify_mode_shape(mesh, mass, bend, axis, 10);
  EXPECT_EQ(a.kind, ModeKind::Elongation);
  EXPECT_EQ(t.kind, ModeKind::Torsion);
  EXPECT_LT(t.bending + t.elongation, 1e-20 * t.torsion);
  EXPECT_EQ(b.kind, ModeKind::Bending);
  EXPECT_NEAR(b.bending_direction.dot(d), 1.0, 1e-12);
  EXPECT_STREQ(to_string(ModeKind::Torsion), "torsion");
  EXPECT_THROW(classify_mode_shape(mesh, mass, bend, axis, 0), InvalidParameter);
  EXPECT_THROW(classify_mode_shape(mesh, mass, bend.head(6), axis, 10), InvalidParameter);
}

TEST(Modal, InvalidRequestsAreTypedErrors) {
  BoxMeshSpec spec;
  spec.nx = 2;
  Model model(make_box_mesh(spec), {BlockSettings{MaterialParameters{}, {}, {}}}, quiet_options());
  model.fix_nodes(nodes_at(model.mesh(), 0, 0.0));
  EXPECT_THROW(compute_modes(model, 1), InvalidParameter);  // before initialize()
  model.initialize();
  const int free_dofs = 3 * (model.num_nodes() - 4);
  try {
    compute_modes(model, 0);
    ADD_FAILURE() << "count 0 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "count");
  }
  try {
    compute_modes(model, free_dofs + 1);
    ADD_FAILURE() << "count above the free DOFs accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "count");
    EXPECT_NE(std::string(e.what()).find(std::to_string(free_dofs) + " free DOFs"), std::string::npos) << e.what();
  }
  EXPECT_EQ(compute_modes(model, free_dofs).frequencies_hz.size(), static_cast<std::size_t>(free_dofs));
  ModalOptions bad;
  bad.shift = 1.0;  // above zero: would not be below the spectrum
  EXPECT_THROW(compute_modes(model, 2, bad), InvalidParameter);
  // More elastic modes than exist once the rigid ones are dropped.
  Model free_body(make_box_mesh(spec), {BlockSettings{MaterialParameters{}, {}, {}}}, quiet_options());
  free_body.initialize();
  ModalOptions drop;
  drop.include_rigid_modes = false;
  EXPECT_THROW(compute_modes(free_body, 3 * free_body.num_nodes() - 5, drop), InvalidParameter);
}

// The paper's finger (114 mm, elliptical section with semi-axes 7.6 mm in y and 12 mm
// in z, 5 x 5 x 29 hexes, the SM-A counts; 0.1 s, so not a Long test): the first mode
// bends in y (the thin direction) within 3% of Euler-Bernoulli for the ellipse
// (I / A = a_y^2 / 4), and the first ten modes hold bending, torsion and elongation, as
// the paper's modal study of its 8-inch finger (bending, 5th and 10th torsional, 9th
// elongation).
TEST(Modal, FingerFirstTenModes) {
  FingerMeshSpec spec{0.114, 0.0076, 0.012, 5, 29};
  MaterialParameters rubber;
  Model model(make_finger_mesh(spec), {BlockSettings{rubber, {}, {}}}, quiet_options());
  model.fix_nodes(model.mesh().node_sets.at("root"));
  model.initialize();
  const ModalResult r = compute_modes(model, 10);
  const double eb = 1.87510407 * 1.87510407 / (2 * kPi * spec.length * spec.length) *
                    std::sqrt(rubber.youngs_modulus * spec.semi_axis_y * spec.semi_axis_y / (4 * rubber.density));
  for (int k = 0; k < 10; ++k)
    std::printf("finger mode %2d  %8.3f Hz  %s\n", k + 1, r.frequencies_hz[k], to_string(r.kinds[k]));
  ASSERT_EQ(r.kinds[0], ModeKind::Bending);
  EXPECT_GT(std::abs(r.measures[0].bending_direction.y()), 0.99);
  EXPECT_NEAR(r.frequencies_hz[0] / eb, 1.0, 0.03) << "modal " << r.frequencies_hz[0] << " Hz, EB " << eb;
  int torsion = 0, elongation = 0;
  for (ModeKind k : r.kinds) {
    torsion += k == ModeKind::Torsion;
    elongation += k == ModeKind::Elongation;
  }
  EXPECT_GE(torsion, 1);
  EXPECT_GE(elongation, 1);
}
