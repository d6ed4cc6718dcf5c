// Rigid clusters (fe/rigid_cluster.hpp): a node set and a concentrated mass with offset
// and rotary inertia moving as one rigid body.
//   - free rotation of a body that is all cluster: the angular momentum is conserved to
//     1e-10 (relative), the nodes keep their distances, the energy balance holds;
//   - a cantilever's tip face as a cluster with an offset mass: the offset's moment
//     m g e adds m g e L^2 / (2 E I) to the tip deflection (Euler-Bernoulli), so the
//     deflection from the mass grows by 1 + 3 e / (2 L) against the same mass at e = 0.
#include "fe/rigid_cluster.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::nodes_at;

namespace {

std::vector<Index> all_nodes(const Mesh& mesh) {
  std::vector<Index> out(static_cast<std::size_t>(mesh.num_nodes()));
  for (Index i = 0; i < mesh.num_nodes(); ++i) out[static_cast<std::size_t>(i)] = i;
  return out;
}

}  // namespace

// A 10 mm rubber cube, every node in one cluster with a 5 g mass 10 mm off its centre
// and an anisotropic own inertia, spun at (5, 20, -3) rad/s without gravity: torque
// free, so L stays L_0 (the moments of the internal forces of a rigid motion vanish to
// rounding) while w precesses; node distances stay fixed to 1e-12 m.
TEST(RigidCluster, FreeRotationKeepsAngularMomentum) {
  BoxMeshSpec spec;
  spec.lx = spec.ly = spec.lz = 0.01;
  spec.nx = spec.ny = spec.nz = 2;
  Model model(make_box_mesh(spec), {BlockSettings{}});
  const Mesh& mesh = model.mesh();
  ClusterMass mass;
  mass.mass = 0.005;
  mass.offset = Vec3(0.01, 0.003, 0.0);
  mass.inertia = Vec3(1e-7, 3e-7, 5e-7).asDiagonal();
  model.add_rigid_cluster(all_nodes(mesh), mass);
  const Vec3 w0(5.0, 20.0, -3.0), c(0.005, 0.005, 0.005);
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    model.set_initial_velocity(i, w0.cross(Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) - c));
  model.initialize();
  const RigidCluster& cluster = model.rigid_clusters().front();
  const Vec3 L0 = cluster.angular_momentum();
  const double d0 = (model.position(0) - model.position(mesh.num_nodes() - 1)).norm();
  ASSERT_GT(L0.norm(), 0.0);
  double max_change = 0.0;
  for (int n = 0; n < 3000; ++n) {
    model.step(model.stable_time_step());
    max_change = std::max(max_change, (cluster.angular_momentum() - L0).norm() / L0.norm());
  }
  EXPECT_LT(max_change, 1e-10);
  EXPECT_GT((cluster.angular_velocity() - w0).norm(), 1.0) << "w precesses (the inertia is anisotropic)";
  EXPECT_NEAR((model.position(0) - model.position(mesh.num_nodes() - 1)).norm(), d0, 1e-12);
  EXPECT_GT(model.time() * w0.norm(), 1.0) << "turned by more than a radian";
  EXPECT_LT(model.energies().relative_balance_error(), 1e-3) << model.energies().balance_error();
  RecordProperty("angular_momentum_change", std::to_string(max_change));
}

// Static tip deflection by dynamic relaxation (critically damped first mode): a 2 g
// mass on the tip face (a cluster) at offset e = 20 mm along the beam against e = 0,
// the beam's own weight subtracted: (d_e - d_self) / (d_0 - d_self) = 1 + 3 e / (2 L)
// = 1.3 (Euler-Bernoulli: P L^3 / 3EI + P e L^2 / 2EI) within 2% (shear and the mesh
// change the force's part and the moment's part a little differently). The energy
// balance of the cluster run, its kinetic energy and alpha's work on it included,
// holds within 1e-3 of the peak energy.
TEST(RigidCluster, OffsetMassMomentAddsTipDeflection) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  beam.material.model = MaterialModel::LinearElastic;
  beam.material.poisson_ratio = 0.3;
  const double L = beam.length, m = 0.002, g = 9.81;
  auto tip_deflection = [&](bool with_mass, double e, double* balance) {
    ModelOptions options;
    options.rayleigh.alpha = 160.0;  // ~2 w_1 with the tip mass
    options.gravity = Vec3(0.0, -g, 0.0);
    Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
    const Mesh& mesh = model.mesh();
    model.fix_nodes(nodes_at(mesh, 0, 0.0));
    const std::vector<Index> tip = nodes_at(mesh, 0, L);
    if (with_mass) {
      ClusterMass cm;
      cm.mass = m;
      cm.offset = Vec3(e, 0.0, 0.0);
      cm.inertia = Eigen::Matrix3d::Identity() * 1e-15;  // a cluster also at e = 0
      model.add_rigid_cluster(tip, cm);
    }
    model.initialize();
    model.run_until(0.4);
    if (balance) *balance = model.energies().relative_balance_error();
    double d = 0.0;
    for (Index i : tip) d += model.displacement(i)[1] / static_cast<double>(tip.size());
    return d;
  };
  double balance = 1.0;
  const double self = tip_deflection(false, 0.0, nullptr), centred = tip_deflection(true, 0.0, nullptr),
               offset = tip_deflection(true, 0.02, &balance);
  const double ratio = (offset - self) / (centred - self), expected = 1.0 + 3.0 * 0.02 / (2.0 * L);
  EXPECT_NEAR(ratio / expected, 1.0, 0.02) << "ratio " << ratio << ", expected " << expected;
  const double EI = beam.material.youngs_modulus * beam.second_moment();
  EXPECT_NEAR((centred - self) / (-m * g * L * L * L / (3.0 * EI)), 1.0, 0.05);
  EXPECT_LT(balance, 1e-3);
  RecordProperty("deflection_ratio", std::to_string(ratio));
}
