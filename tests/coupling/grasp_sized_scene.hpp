#pragma once
// A grasp-sized contact problem for cost measurements: a football (ellipsoid
// 244 x 132 x 132 mm, 8^3 = 512 hexes, rho 275) held by four SM-A fingers
// (5 x 5 x 29 = 725 hexes each, vertical, roots clamped, pressed 0.5 mm into the
// ball) above a kinematic pallet box, with a ground plane and two kinematic drums:
// 5 FE bodies, 3412 hexes, 4 rigid bodies, 9 contact pair definitions.
#include <memory>
#include <vector>

#include "coupling/cosimulation.hpp"
#include "coupling/world_rigid_system.hpp"
#include "fe/mesh_generators.hpp"
#include "rigid/world.hpp"
#include "tests/coupling/contact_fixtures.hpp"

namespace cosim::coupling::testing {

struct GraspSizedScene {
  std::unique_ptr<fe::Model> ball_model;
  std::vector<std::unique_ptr<fe::Model>> fingers;
  std::unique_ptr<rigid::World> world_ptr;
  std::unique_ptr<WorldRigidSystem> rigid_ptr;
  CoSimulation sim;

  GraspSizedScene() {
    const double g = rigid::kStandardGravity;
    fe::ModelOptions options;
    options.gravity = Vec3(0, -g, 0);
    ball_model = std::make_unique<fe::Model>(fe::make_ellipsoid_mesh({0.122, 0.066, 0.066}, 8),
                                             std::vector<fe::BlockSettings>{fe::BlockSettings{
                                                 material(fe::MaterialModel::NeoHookean, 6.1e6, 0.49, 275.0), {}, {}}},
                                             options);
    fe::Model& ball = *ball_model;
    fe::FingerMeshSpec spec{0.114, 0.0076, 0.012, 5, 29};
    for (int k = 0; k < 4; ++k) {
      fe::Mesh m = fe::make_finger_mesh(spec);
      const double x0 = k < 2 ? -0.04 : 0.04, side = k % 2 == 0 ? 1.0 : -1.0;
      // Surface of the ball at (x0, 0): z = 0.066 sqrt(1 - x0^2 / 0.122^2).
      const double z0 = side * (0.066 * std::sqrt(1 - x0 * x0 / (0.122 * 0.122)) + 0.012 - 0.0005);
      for (fe::Index i = 0; i < m.num_nodes(); ++i) {  // a proper rotation (det = +1)
        const double x = m.x[i], y = m.y[i], z = m.z[i];
        m.x[i] = x0 + y;     // bending direction along world x
        m.y[i] = -0.06 + x;  // finger axis vertical (world y), root at y = -0.06
        m.z[i] = z0 - z;
      }
      fingers.push_back(
          std::make_unique<fe::Model>(m, std::vector<fe::BlockSettings>{fe::BlockSettings{rubber(), {}, {}}}, options));
      fingers.back()->fix_nodes(fingers.back()->mesh().node_sets.at("root"));
    }
    world_ptr = std::make_unique<rigid::World>();
    rigid::World& world = *world_ptr;
    world.add_static_body(rigid::Plane{}, rigid::Pose::from_translation(Vec3(0, -0.2, 0)));
    rigid::KinematicMotion belt;
    belt.translation = rigid::MotionProfile::constant(0.0);
    const rigid::BodyId pallet = world.add_kinematic_body(rigid::Box{Vec3(0.1, 0.005, 0.025)},
                                                          rigid::Pose::from_translation(Vec3(0, -0.0708, 0)), belt);
    rigid::KinematicMotion spin;
    spin.rotation = rigid::MotionProfile::constant(rigid::rpm_to_rad_per_s(20.0));
    for (double z : {-0.2, 0.2}) {
      spin.pivot = Vec3(0, 0, z);
      world.add_kinematic_body(rigid::Cylinder{0.083, 0.05}, rigid::Pose::from_translation(Vec3(0, 0, z)), spin);
    }
    rigid_ptr = std::make_unique<WorldRigidSystem>(world);
    WorldRigidSystem& rigid = *rigid_ptr;
    sim.set_rigid_system(rigid);
    const int ib = sim.add_fe_body(ball, {"football"});
    std::vector<int> ifs;
    for (auto& f : fingers) ifs.push_back(sim.add_fe_body(*f, {"finger"}));
    ContactPairDefinition d;
    d.a = BodyRef::fe(ib);
    d.b = BodyRef::rigid(pallet.index);
    sim.add_contact(d);
    for (int f : ifs) {
      d.a = BodyRef::fe(f);
      d.b = BodyRef::fe(ib);
      sim.add_contact(d);
      d.b = BodyRef::rigid(0);
      sim.add_contact(d);
    }
    sim.initialize();
  }
  int hexes() const {
    int n = ball_model->num_elements();
    for (const auto& f : fingers) n += f->num_elements();
    return n;
  }
};

}  // namespace cosim::coupling::testing
