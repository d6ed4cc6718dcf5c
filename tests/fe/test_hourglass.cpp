// Hourglass control of the one-point hex (fe/solid_elements.hpp): the assumed-strain
// form is exact in pure bending of rectangular elements, so one element through the
// thickness bends like Euler-Bernoulli; the FB form is kept as a choice.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "fe/stiffness.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::nodes_at;

namespace {

struct StripResult {
  double sag_over_euler_bernoulli;  // tip deflection / (P L^3 / 3 E I)
  double clapeyron_error;           // |U_kernel - P delta / 2| / (P delta / 2)
  double hourglass_share;           // stabilisation energy / total stored energy
};

// The review's strip: 50 x 6 x 3 mm, 20 x 2 x 1 hexes (one element through the
// 3 mm thickness), clamped at x = 0, tip load P along z as consistent nodal loads of
// a uniform traction. Linear static solve K u = f with the reference stiffness
// (which test_stiffness checks against finite differences of the kernels), then the
// kernel's stored energies at x = X + u.
StripResult strip_sag(HourglassForm form, double nu) {
  const double L = 0.05, b = 0.006, h = 0.003, E = 2e6;
  BoxMeshSpec spec;
  spec.lx = L;
  spec.ly = b;
  spec.lz = h;
  spec.nx = 20;
  spec.ny = 2;
  spec.nz = 1;
  spec.origin = {0.0, -b / 2, -h / 2};
  MaterialParameters m;
  m.model = MaterialModel::LinearElastic;
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  ModelOptions options;
  options.global_step_estimate = false;
  Model model(make_box_mesh(spec), {BlockSettings{m, {}, {1.0, 0.0, form}}}, options);
  const Mesh& mesh = model.mesh();
  const auto root = nodes_at(mesh, 0, 0.0);
  model.fix_nodes(root);
  model.initialize();
  const Eigen::SparseMatrix<double> K = assemble_reference_stiffness(model);
  const Index n = model.num_nodes();
  std::vector<int> free_index(3 * n, -1);
  int nf = 0;
  for (Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if (!(model.fixed_mask()[i] >> c & 1u)) free_index[3 * i + c] = nf++;
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < K.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, k); it; ++it)
      if (free_index[it.row()] >= 0 && free_index[it.col()] >= 0)
        t.emplace_back(free_index[it.row()], free_index[it.col()], it.value());
  Eigen::SparseMatrix<double> Kf(nf, nf);
  Kf.setFromTriplets(t.begin(), t.end());
  const double P = 1e-3;  // N: tip sag ~ 0.3 mm, small strain
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nf);
  const auto tip = nodes_at(mesh, 0, L);
  double weight_sum = 0.0;
  std::vector<double> weights;
  for (Index i : tip) {
    const bool edge_y = std::abs(std::abs(mesh.y[i]) - b / 2) < 1e-9;
    weights.push_back(edge_y ? 0.5 : 1.0);  // z: both nodes are edge nodes (one element)
    weight_sum += weights.back();
  }
  for (std::size_t k = 0; k < tip.size(); ++k) f[free_index[3 * tip[k] + 2]] = P * weights[k] / weight_sum;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Kf);
  const Eigen::VectorXd u = solver.solve(f);
  double sag = 0.0;
  for (Index i : tip) sag += u[free_index[3 * i + 2]] / tip.size();
  for (Index i = 0; i < n; ++i) {
    Vec3 x(mesh.x[i], mesh.y[i], mesh.z[i]);
    for (int c = 0; c < 3; ++c)
      if (free_index[3 * i + c] >= 0) x[c] += u[free_index[3 * i + c]];
    model.set_position(i, x);
  }
  model.compute_internal_forces();
  // Stored energies of that force evaluation, from the report of a negligible step
  // (the report gives the stored energies at x_n, before the step moves anything).
  model.step(1e-12);
  const double internal = model.energies().internal, hourglass = model.energies().hourglass;
  const double work = 0.5 * f.dot(u);
  const double I = b * h * h * h / 12.0;
  StripResult r;
  r.sag_over_euler_bernoulli = sag / (P * L * L * L / (3.0 * E * I));
  r.clapeyron_error = std::abs(internal + hourglass - work) / work;
  r.hourglass_share = hourglass / (internal + hourglass);
  return r;
}

}  // namespace

// Assumed strain: tip sag within 3% of Euler-Bernoulli P L^3 / (3 E I) (measured
// below; shear adds (E / G)(h / L)^2 / (4 kappa) = 0.3%, the clamped root's Poisson
// constraint a little stiffness) at nu = 0.3 and nu = 0.49. The kernel's stored
// energy equals P delta / 2 (Clapeyron) within 0.2% (measured 6e-4: the kernel pulls
// the hourglass vectors back with F^-1, nonlinear at the tip rotation of ~1e-2 rad;
// the assembled stiffness is its linearisation), so kernel and stiffness agree. With one element through the thickness
// the centroid strain of bending is zero: the bending energy is the stabilisation energy itself (a share near 1 here,
// for either form), which for this form is the exact bending energy of rectangular elements, not a spurious one.
TEST(Hourglass, OneElementThickStripSagsLikeEulerBernoulliWithAssumedStrain) {
  for (double nu : {0.3, 0.49}) {
    const StripResult r = strip_sag(HourglassForm::AssumedStrain, nu);
    RecordProperty("sag_over_eb_nu" + std::to_string(nu), std::to_string(r.sag_over_euler_bernoulli));
    EXPECT_NEAR(r.sag_over_euler_bernoulli, 1.0, 0.03) << "nu " << nu;
    std::printf(
        "[ assumed-strain strip, nu %.2f: sag / Euler-Bernoulli %.4f, hourglass share %.4f, "
        "Clapeyron error %.1e ]\n",
        nu, r.sag_over_euler_bernoulli, r.hourglass_share, r.clapeyron_error);
    EXPECT_LT(r.clapeyron_error, 2e-3) << "nu " << nu;
    EXPECT_GT(r.hourglass_share, 0.9) << "nu " << nu;
  }
}

// FB (kept as a choice) misses the strip's bending badly: its isotropic springs scale
// with sum |b_a|^2, dominated by the short element directions, not with the bending
// mode's 1 / a_x^2. Measured ratio printed; the assertion records that it is off by
// more than 20% (the review measured 1.5 with the former calibration).
TEST(Hourglass, FlanaganBelytschkoStripIsFarFromEulerBernoulli) {
  const StripResult r = strip_sag(HourglassForm::FlanaganBelytschko, 0.49);
  RecordProperty("sag_over_eb", std::to_string(r.sag_over_euler_bernoulli));
  std::printf("[ FB strip sag / Euler-Bernoulli: %.3f ]\n", r.sag_over_euler_bernoulli);
  EXPECT_GT(std::abs(r.sag_over_euler_bernoulli - 1.0), 0.2);
  EXPECT_LT(r.clapeyron_error, 1e-6);
}
