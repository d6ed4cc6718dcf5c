// The reference tangent stiffness (fe/stiffness.hpp) is the derivative of the explicit
// model's internal force: K u equals the central difference of
// Model::compute_internal_forces() for random u on distorted hex, constant-strain tet
// and nodal-pressure tet meshes; K is symmetric, and the six rigid motions are in its
// null space. The lumped mass equals the model's nodal masses.
#include "fe/stiffness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"

using namespace cosim::fe;

namespace {

// A 3 x 2 x 2 box of 10 mm hexes with every node moved randomly by up to 15% of the
// element size, so that no element is a parallelepiped (the hourglass vectors and the
// mean gradients then differ from the regular ones).
Mesh distorted_box(unsigned seed) {
  BoxMeshSpec spec;
  spec.lx = 0.03;
  spec.ly = 0.02;
  spec.lz = 0.02;
  spec.nx = 3;
  spec.ny = 2;
  spec.nz = 2;
  Mesh mesh = make_box_mesh(spec);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.0015, 0.0015);
  for (Index i = 0; i < mesh.num_nodes(); ++i) {
    mesh.x[i] += jitter(rng);
    mesh.y[i] += jitter(rng);
    mesh.z[i] += jitter(rng);
  }
  return mesh;
}

Eigen::VectorXd packed_forces(Model& model) {
  model.compute_internal_forces();
  const auto& f = model.internal_forces();
  Eigen::VectorXd out(3 * model.num_nodes());
  for (Index i = 0; i < model.num_nodes(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = f[c][i];
  return out;
}

// (f_int(X + eps u) - f_int(X - eps u)) / (2 eps): second-order accurate, and the
// step gives strains ~1e-5, far above the rounding of F (~1e-15) and small enough that
// the O(eps^2) cubic term is ~1e-10 of K u.
Eigen::VectorXd central_difference(Model& model, const Eigen::VectorXd& u, double eps) {
  const Mesh& mesh = model.mesh();
  auto displace = [&](double scale) {
    for (Index i = 0; i < mesh.num_nodes(); ++i)
      model.set_position(i, Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) + scale * Vec3(u.segment<3>(3 * i)));
  };
  displace(eps);
  const Eigen::VectorXd plus = packed_forces(model);
  displace(-eps);
  const Eigen::VectorXd minus = packed_forces(model);
  displace(0.0);
  return (plus - minus) / (2.0 * eps);
}

Eigen::VectorXd random_vector(Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd u(n);
  for (Index k = 0; k < n; ++k) u[k] = d(rng);
  return u;
}

double max_abs(const Eigen::SparseMatrix<double>& K) {
  double m = 0.0;
  for (Eigen::Index j = 0; j < K.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it) m = std::max(m, std::abs(it.value()));
  return m;
}

// Checks on one model: K u against finite differences for three random u (relative
// 1e-6), symmetry (1e-12 of the largest entry), and the rigid motions (translations
// and infinitesimal rotations w x X) giving |K u| < 1e-10 |K| |u|.
void check_stiffness(Model& model, const std::string& label) {
  SCOPED_TRACE(label);
  model.initialize();
  const Eigen::SparseMatrix<double> K = assemble_reference_stiffness(model);
  const Index n = model.num_nodes();
  ASSERT_EQ(K.rows(), 3 * n);
  ASSERT_EQ(K.cols(), 3 * n);
  const double h = 0.01;  // element size (m)
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd u = random_vector(3 * n, seed);
    const Eigen::VectorXd Ku = K * u;
    const Eigen::VectorXd fd = central_difference(model, u, 1e-5 * h);
    EXPECT_LT((Ku - fd).norm(), 1e-6 * Ku.norm()) << "seed " << seed << ": |Ku| " << Ku.norm();
  }
  const Eigen::SparseMatrix<double> Kt = K.transpose();
  EXPECT_LT(max_abs(K - Kt), 1e-12 * max_abs(K));

  const Mesh& mesh = model.mesh();
  const double scale = max_abs(K);
  for (int r = 0; r < 6; ++r) {
    Eigen::VectorXd u(3 * n);
    for (Index i = 0; i < n; ++i) {
      const Vec3 X(mesh.x[i], mesh.y[i], mesh.z[i]);
      u.segment<3>(3 * i) = r < 3 ? Vec3(Vec3::Unit(r)) : Vec3(Vec3::Unit(r - 3).cross(X));
    }
    EXPECT_LT((K * u).norm(), 1e-10 * scale * u.norm()) << "rigid mode " << r;
  }
}

}  // namespace

// One-point hexes (Neo-Hookean and linear elastic) with FB hourglass stiffness and,
// in one case, every viscous term on: they act on velocities only, so they add no
// stiffness and the central difference at v = 0 does not see them either.
TEST(ReferenceStiffness, DistortedHexMatchesFiniteDifferenceOfInternalForce) {
  MaterialParameters rubber;  // E 6.1 MPa, nu 0.49, Neo-Hookean
  ModelOptions options;
  options.global_step_estimate = false;
  {
    Model model(distorted_box(7), {BlockSettings{rubber, TetFormulation::NodalPressure, {1.0, 0.0}}}, options);
    check_stiffness(model, "hex8 neo-hookean");
  }
  {
    MaterialParameters linear = rubber;
    linear.model = MaterialModel::LinearElastic;
    linear.poisson_ratio = 0.3;
    ModelOptions viscous = options;
    viscous.bulk_viscosity = {1.5, 0.06};
    viscous.rayleigh = {10.0, 1e-5};
    Model model(distorted_box(8), {BlockSettings{linear, TetFormulation::NodalPressure, {0.7, 0.5}}}, viscous);
    check_stiffness(model, "hex8 linear, viscous terms on, hourglass 0.7");
  }
}

TEST(ReferenceStiffness, ConstantStrainTetMatchesFiniteDifferenceOfInternalForce) {
  MaterialParameters m;
  m.poisson_ratio = 0.3;
  ModelOptions options;
  options.global_step_estimate = false;
  Model model(split_hex_to_tets(distorted_box(9)), {BlockSettings{m, TetFormulation::ConstantStrain, {}}}, options);
  check_stiffness(model, "tet4 constant strain");
}

// Bonet & Burton's nodal pressure: the volumetric stiffness couples every node of a
// nodal patch (K is far from element-local), at nu = 0.49 where it dominates.
TEST(ReferenceStiffness, NodalPressureTetMatchesFiniteDifferenceOfInternalForce) {
  MaterialParameters rubber;
  ModelOptions options;
  options.global_step_estimate = false;
  Model model(split_hex_to_tets(distorted_box(10)), {BlockSettings{rubber, TetFormulation::NodalPressure, {}}},
              options);
  check_stiffness(model, "tet4 nodal pressure");
}

// The lumped mass is the model's nodal mass per DOF (rho V in each direction, plus
// point masses), and asking for it before initialize() is a typed error.
TEST(ReferenceStiffness, LumpedMassVectorMatchesModelMass) {
  MaterialParameters m;
  ModelOptions options;
  options.global_step_estimate = false;
  Model model(distorted_box(11), {BlockSettings{m, {}, {}}}, options);
  EXPECT_THROW(lumped_mass_vector(model), InvalidParameter);
  model.add_point_mass(5, 0.002);
  model.initialize();
  const std::vector<double> mass = lumped_mass_vector(model);
  ASSERT_EQ(mass.size(), 3u * model.num_nodes());
  double sum = 0.0;
  for (Index i = 0; i < model.num_nodes(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(mass[3 * i + c], model.nodal_mass()[i]);
      sum += mass[3 * i + c];
    }
  // The jitter keeps the outer faces planar on average only; the mesh volume is the
  // sum of the element volumes, which the model's physical mass uses.
  EXPECT_NEAR(sum, 3.0 * (model.physical_mass() + 0.002), 1e-12);
}
