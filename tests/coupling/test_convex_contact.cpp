// Rigid-rigid contact through FCL's narrow phase (coupling/convex_contact.hpp): depth,
// normal and witness points against exact distances (sphere-sphere, box-plane, box-box
// face and edge, cylinder-plane, ellipsoid-plane and -box), the manifold of face
// contacts, and through the contact solver: a box resting on a plane carries m g on
// four points without rocking at the penetration m g / k, a dropped ball bounces with
// the energy balance closed, and auto picks the narrow phase for convex pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/convex_contact.hpp"
#include "coupling/cosimulation.hpp"
#include "coupling/world_rigid_system.hpp"
#include "rigid/world.hpp"
#include "tests/coupling/contact_fixtures.hpp"

using namespace cosim;
using namespace cosim::coupling;
using namespace cosim::coupling::testing;

namespace {

constexpr double kG = rigid::kStandardGravity;

Pose at(const Vec3& t, const Mat3& r = Mat3::Identity()) { return {r, t}; }
Mat3 turn(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

ContactManifold query(const rigid::Shape& a, const Pose& pa, const rigid::Shape& b, const Pose& pb,
                      double thickness = 0.0) {
  ConvexPairQuery q(a, b);
  ContactManifold m;
  q.manifold(pa, pb, thickness, m);
  return m;
}

void expect_vec(const Vec3& actual, const Vec3& expected, double tolerance, const char* what) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

}  // namespace

// Two spheres (radii 0.5 and 0.3), penetrating by 0.1 and apart by 0.1: d within 1e-5
// of the size, the witness points within 2e-4 and the normal (b's outward, towards a)
// within 2e-3 rad: GJK/EPA at FCL's tolerance on curved surfaces (measured 5.5e-6,
// 8.4e-5 and 1.3e-3).
TEST(ConvexContact, SphereSphereDepthNormalAndWitnesses) {
  const rigid::Shape a = rigid::Ellipsoid{Vec3::Constant(0.5)}, b = rigid::Ellipsoid{Vec3::Constant(0.3)};
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  for (const double gap : {-0.1, 0.1}) {
    SCOPED_TRACE(gap);
    const Vec3 cb = (0.8 + gap) * axis;
    ContactManifold m;
    ConvexPairQuery(a, b).deepest_point(at(Vec3::Zero()), at(cb), m);
    EXPECT_NEAR(m.distance, gap, 1e-5);
    expect_vec(m.normal, -axis, 2e-3, "normal");
    expect_vec(m.witness_a, 0.5 * axis, 2e-4, "witness on a");
    expect_vec(m.witness_b, cb - 0.3 * axis, 2e-4, "witness on b");
  }
  const ContactManifold m = query(a, at(Vec3::Zero()), b, at(0.7 * axis));
  ASSERT_EQ(m.count, 1) << "a point feature gives one point";
  EXPECT_NEAR(m.gaps[0], -0.1, 1e-5);
  EXPECT_TRUE(query(a, at(Vec3::Zero()), b, at(0.9 * axis)).count == 0) << "apart: no contact";
  EXPECT_EQ(query(a, at(Vec3::Zero()), b, at(0.9 * axis), 0.11).count, 1) << "within the thickness";
}

// A box (0.2 x 0.1 x 0.4) on a plane: flat, 1 mm deep, the four bottom corners at
// g = -1 mm exactly (support points, no iteration: 1e-12); turned 0.3 rad about z, its
// bottom edge (two points) at the exact depth h_x sin + h_y cos - y_c.
TEST(ConvexContact, BoxOnPlaneFaceAndEdgeManifolds) {
  const rigid::Shape box = rigid::Box{Vec3(0.1, 0.05, 0.2)}, plane = rigid::Plane{};
  ContactManifold flat = query(box, at(Vec3(0.3, 0.049, -0.2)), plane, at(Vec3::Zero()));
  ASSERT_EQ(flat.count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(flat.gaps[i], -0.001, 1e-12);
  expect_vec(flat.normal, Vec3::UnitY(), 1e-12, "normal");
  EXPECT_NEAR(flat.distance, -0.001, 1e-12);
  EXPECT_NEAR(flat.witness_a.y(), -0.001, 1e-12) << "a bottom corner";
  EXPECT_NEAR(flat.witness_b.y(), 0.0, 1e-12) << "its projection on the plane";
  EXPECT_NEAR((flat.witness_a - flat.witness_b).norm(), 0.001, 1e-12);

  const double theta = 0.3, yc = 0.1 * std::sin(theta) + 0.05 * std::cos(theta) - 0.002;
  ContactManifold edge = query(box, at(Vec3(0, yc, 0), turn(Vec3::UnitZ(), theta)), plane, at(Vec3::Zero()));
  ASSERT_EQ(edge.count, 2) << "the edge along z";
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(edge.gaps[i], -0.002, 1e-12);
  EXPECT_NEAR(std::abs(edge.points[0].z() - edge.points[1].z()), 0.4, 1e-12);

  // A tilted plane (normal turned 0.2 rad about x) as the first body: the normal
  // still points from the master (the box) towards the plane's side.
  const Mat3 tilt = turn(Vec3::UnitX(), 0.2);
  const Vec3 np = tilt.col(1);
  ContactManifold reverse = query(plane, at(Vec3::Zero(), tilt), box, at(0.049 * np, tilt));
  ASSERT_EQ(reverse.count, 4);
  expect_vec(reverse.normal, -np, 1e-12, "normal of the box towards the plane");
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(reverse.gaps[i], -0.001, 1e-12);
}

// A cube (half 0.1) on a large box's face: 2 mm deep, four points at g = -2 mm (EPA
// depth 1e-6 of the size; the clipped points' depths from the face, 1e-9); turned 45
// degrees about the normal and half over the box's edge, the points are clipped to
// the face (x <= 1); standing on an edge (turned 45 degrees about z), two points; edge
// on edge (crossed), one.
TEST(ConvexContact, BoxBoxFaceEdgeAndCrossedEdges) {
  const rigid::Shape cube = rigid::Box{Vec3::Constant(0.1)}, slab = rigid::Box{Vec3(1.0, 0.1, 1.0)};
  const Pose base = at(Vec3::Zero());
  ContactManifold face = query(cube, at(Vec3(0.2, 0.198, 0.1)), slab, base);
  ASSERT_EQ(face.count, 4);
  EXPECT_NEAR(face.distance, -0.002, 1e-6);
  expect_vec(face.normal, Vec3::UnitY(), 1e-9, "normal");
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(face.gaps[i], -0.002, 1e-9);

  ContactManifold over = query(cube, at(Vec3(0.95, 0.198, 0.0), turn(Vec3::UnitY(), std::numbers::pi / 4)), slab, base);
  ASSERT_GE(over.count, 3);
  double x_max = -1.0;
  for (int i = 0; i < over.count; ++i) {
    x_max = std::max(x_max, over.points[i].x());
    EXPECT_NEAR(over.gaps[i], -0.002, 1e-9);
  }
  EXPECT_NEAR(x_max, 1.0, 1e-9) << "clipped to the slab's side";

  const double r2 = 0.1 * std::sqrt(2.0);
  ContactManifold edge =
      query(cube, at(Vec3(0, 0.1 + r2 - 0.001, 0), turn(Vec3::UnitZ(), std::numbers::pi / 4)), slab, base);
  ASSERT_EQ(edge.count, 2);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(edge.gaps[i], -0.001, 1e-9);
  EXPECT_NEAR(edge.distance, -0.001, 1e-6);

  // Edge across edge: the cube turned about z, the other cube about x.
  ContactManifold crossed = query(cube, at(Vec3(0, 2 * r2 - 0.001, 0), turn(Vec3::UnitZ(), std::numbers::pi / 4)), cube,
                                  at(Vec3::Zero(), turn(Vec3::UnitX(), std::numbers::pi / 4)));
  ASSERT_EQ(crossed.count, 1);
  EXPECT_NEAR(crossed.distance, -0.001, 1e-6);
  expect_vec(crossed.normal, Vec3::UnitY(), 1e-6, "normal");
  expect_vec(crossed.points[0], Vec3(0, r2 - 0.0005, 0), 1e-6, "point");
}

// A cylinder (r 0.05, half height 0.1): standing on its cap 0.5 mm deep, twelve cap
// points at g = -0.5 mm; tilted 0.4 rad, one rim point at the exact depth
// r sin + h cos - y_c; lying on its side, a line of two points.
TEST(ConvexContact, CylinderOnPlane) {
  const rigid::Shape cyl = rigid::Cylinder{0.05, 0.1}, plane = rigid::Plane{};
  const Pose ground = at(Vec3::Zero());
  ContactManifold cap = query(cyl, at(Vec3(0, 0.0995, 0)), plane, ground);
  ASSERT_EQ(cap.count, 12);
  for (int i = 0; i < cap.count; ++i) EXPECT_NEAR(cap.gaps[i], -0.0005, 1e-12);

  const double theta = 0.4, yc = 0.05 * std::sin(theta) + 0.1 * std::cos(theta) - 0.001;
  ContactManifold rim = query(cyl, at(Vec3(0, yc, 0), turn(Vec3::UnitZ(), theta)), plane, ground);
  ASSERT_EQ(rim.count, 1);
  EXPECT_NEAR(rim.gaps[0], -0.001, 1e-12);

  ContactManifold side = query(cyl, at(Vec3(0, 0.049, 0), turn(Vec3::UnitZ(), std::numbers::pi / 2)), plane, ground);
  ASSERT_EQ(side.count, 2);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(side.gaps[i], -0.001, 1e-12);
}

// The football (semi-axes 122, 66, 66 mm) turned 0.5 rad about z: on a plane its depth
// is exact, y_c - |A R^T e_y| (support point); on the pallet box (through FCL's EPA
// on the ellipsoid) within 1e-6 m of the same, normal +y within 1e-4.
TEST(ConvexContact, EllipsoidOnPlaneAndOnBox) {
  const Vec3 axes(0.122, 0.066, 0.066);
  const rigid::Shape ball = rigid::Ellipsoid{axes};
  const Mat3 r = turn(Vec3::UnitZ(), 0.5);
  const double reach = axes.cwiseProduct(r.transpose() * Vec3::UnitY()).norm();
  const Pose pose = at(Vec3(0.01, reach - 0.0015, 0.0), r);
  ContactManifold on_plane = query(ball, pose, rigid::Plane{}, at(Vec3::Zero()));
  ASSERT_EQ(on_plane.count, 1);
  EXPECT_NEAR(on_plane.gaps[0], -0.0015, 1e-12);
  // The witness on the ellipsoid is its support point x = A^2 d / |A d| (d = -R^T e_y).
  const Vec3 d = r.transpose() * -Vec3::UnitY();
  const Vec3 tip = pose.to_world(axes.cwiseProduct(axes.cwiseProduct(d)) / axes.cwiseProduct(d).norm());
  expect_vec(on_plane.witness_a, tip, 1e-12, "witness on the ellipsoid");
  expect_vec(on_plane.witness_b, Vec3(tip.x(), 0.0, tip.z()), 1e-12, "witness on the plane");
  ContactManifold box_deepest;
  ConvexPairQuery(ball, rigid::Box{Vec3(0.1, 0.0025, 0.025)}).deepest_point(pose, at(Vec3(0, -0.0025, 0)), box_deepest);
  expect_vec(box_deepest.witness_a, tip, 1e-5, "EPA witness on the ellipsoid");
  EXPECT_NEAR(box_deepest.witness_b.y(), 0.0, 1e-6) << "EPA witness on the box's top";
  ContactManifold on_box = query(ball, pose, rigid::Box{Vec3(0.1, 0.0025, 0.025)}, at(Vec3(0, -0.0025, 0)));
  ASSERT_EQ(on_box.count, 1);
  EXPECT_NEAR(on_box.gaps[0], -0.0015, 1e-6);
  expect_vec(on_box.normal, Vec3::UnitY(), 1e-4, "normal");
}

TEST(ConvexContact, NonConvexMeshIsRefused) {
  // A closed L-shaped prism is not convex; a tetrahedron is.
  rigid::TriangleMesh tet;
  tet.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_TRUE(is_convex(tet));
  rigid::TriangleMesh dent = tet;
  dent.vertices[3] = Vec3(0.2, 0.2, -0.5);  // folds the mesh through itself
  EXPECT_FALSE(is_convex(dent));
  EXPECT_THROW(ConvexPairQuery(dent, rigid::Plane{}), InvalidContactParameter);
  EXPECT_THROW(ConvexPairQuery(rigid::Plane{}, rigid::Plane{}), InvalidContactParameter);
}

namespace {

CoSimulationOptions rigid_only(double max_dt) {
  CoSimulationOptions o;
  o.contact_time_step_limit = ContactTimeStepLimit::Combined;
  o.max_time_step = max_dt;
  return o;
}

ContactPairDefinition narrow_pair(int slave, int master, double k, double zeta, double mu) {
  ContactPairDefinition d;
  d.name = "pair";
  d.a = BodyRef::rigid(slave);
  d.b = BodyRef::rigid(master);
  d.parameters.friction = {mu, mu, 0.0};
  d.parameters.damping_ratio = zeta;
  d.rigid_rigid.method = RigidRigidMethod::NarrowPhase;
  d.rigid_rigid.narrow_phase_stiffness = k;
  return d;
}

}  // namespace

// A box (2 kg, 0.2 x 0.1 x 0.3 m) released 0.5 mm above a plane, k = 1e5 N/m, zeta 0.5:
// after 0.5 s it rests at the penetration m g / k (0.5%), on four points sharing m g
// (0.5%), level (tilt < 1e-9 rad) and still (spin < 1e-9 rad/s).
TEST(ConvexContact, BoxRestsOnPlaneAtMgOverKWithoutRocking) {
  const double m = 2.0, k = 1e5;
  const Vec3 half(0.1, 0.05, 0.15);
  rigid::World world;
  world.add_static_body(rigid::Plane{}, rigid::Pose::from_translation(Vec3::Zero()));
  const rigid::BodyId box =
      world.add_dynamic_body(rigid::Box{half}, m, rigid::Pose::from_translation(Vec3(0.0, half.y() + 5e-4, 0.0)));
  WorldRigidSystem rigid(world);
  CoSimulation sim(rigid_only(2e-4));
  sim.set_rigid_system(rigid);
  sim.add_contact(narrow_pair(box.index, 0, k, 0.5, 0.4));
  sim.initialize();
  EXPECT_EQ(sim.contact().rigid_rigid_method(0), RigidRigidMethod::NarrowPhase);
  sim.run_until(0.5);
  const double delta = half.y() - world.pose(box).translation.y();
  EXPECT_NEAR(delta / (m * kG / k), 1.0, 5e-3) << "delta = " << delta;
  const ContactPairOutput& out = sim.pair_outputs()[0];
  EXPECT_EQ(out.active, 4);
  EXPECT_NEAR(out.force_on_a.y() / (m * kG), 1.0, 5e-3);
  for (const ActiveContact& c : sim.contact().contacts()) EXPECT_NEAR(c.normal_force / (m * kG / 4), 1.0, 5e-3);
  const Mat3 r = world.pose(box).rotation;
  EXPECT_LT(std::acos(std::min(1.0, r(1, 1))), 1e-9) << "tilt";
  EXPECT_LT(world.angular_velocity(box).norm(), 1e-9);
  EXPECT_LT(sim.energies().relative_balance_error(), 0.01);
  RecordProperty("delta_over_mg_k", std::to_string(delta / (m * kG / k)));
}

// A ball (0.1 kg, r 0.05) dropped from 50 mm onto a box, no damping, no friction: it
// bounces back to the drop height (1%), and the co-simulation's energy balance
// (kinetic + potential + contact stored vs the start) closes within 0.5% of its
// peak all the way.
TEST(ConvexContact, DroppedBallEnergyBalance) {
  const double r = 0.05, m = 0.1, h = 0.05;
  rigid::World world;
  world.add_static_body(rigid::Box{Vec3(0.3, 0.02, 0.3)}, rigid::Pose::from_translation(Vec3(0, -0.02, 0)));
  const rigid::BodyId ball =
      world.add_dynamic_body(rigid::Ellipsoid{Vec3::Constant(r)}, m, rigid::Pose::from_translation(Vec3(0, r + h, 0)));
  WorldRigidSystem rigid(world);
  CoSimulation sim(rigid_only(1e-4));
  sim.set_rigid_system(rigid);
  sim.add_contact(narrow_pair(ball.index, 0, 1e5, 0.0, 0.0));
  sim.initialize();
  double worst = 0.0, apex = 0.0, contact_seen = 0.0;
  while (sim.time() < 0.25) {
    sim.step();
    worst = std::max(worst, sim.energies().relative_balance_error());
    const double y = world.pose(ball).translation.y() - r;
    if (sim.pair_outputs()[0].active > 0) contact_seen = sim.time();
    if (contact_seen > 0.0 && sim.pair_outputs()[0].active == 0) apex = std::max(apex, y);
  }
  EXPECT_GT(contact_seen, 0.0);
  EXPECT_NEAR(apex / h, 1.0, 0.01) << "apex " << apex;
  EXPECT_LT(worst, 5e-3);
  RecordProperty("worst_balance", sci(worst));
  RecordProperty("apex_over_drop", std::to_string(apex / h));
}
