#pragma once
// The RigidSystem interface over the Bullet world of rigid/ (rigid::World): body i of
// the interface is rigid::BodyId{i}. A thin forwarding layer:
//   * geometry: rigid/shapes.hpp's exact signed distance in the body frame, normal and
//     closest point carried to the world frame;
//   * broad-phase boxes: the shape's local box through the pose (Arvo); unbounded
//     boxes (a plane: y <= 0, x and z infinite) are clipped to +-unbounded_extent in
//     the body frame first, since FCL's tree cannot balance infinite volumes;
//   * time: rigid::World::step(dt) moves kinematic bodies to their exact profile pose
//     at t + dt itself, so set_kinematics(t) only checks that the world is at t;
//   * energy: mechanical_energy() is the dynamic bodies' kinetic energy and
//     external_work() the world's discrete gravity work (rigid::EnergyReport:
//     kinetic - gravity_work - applied_work is constant to rounding with Bullet's
//     semi-implicit Euler, where -delta(potential) is not); applied_work is the
//     contact work and is accounted for by the contact layer.
#include "coupling/rigid_interface.hpp"
#include "rigid/world.hpp"

namespace cosim::coupling {

struct WorldRigidSystemOptions {
  double unbounded_extent = 10.0;  // m, half size of the box an infinite shape gets
};

class WorldRigidSystem final : public RigidSystem {
 public:
  explicit WorldRigidSystem(rigid::World& world, WorldRigidSystemOptions options = {});

  std::size_t num_bodies() const override { return static_cast<std::size_t>(world_.num_bodies()); }
  std::string body_name(std::size_t body) const override;
  RigidMotion motion(std::size_t body) const override;
  Pose pose(std::size_t body) const override;
  Vec3 point_velocity(std::size_t body, const Vec3& world_point) const override;
  Pose pose_at(std::size_t body, double time) const override;
  SurfacePoint signed_distance(std::size_t body, const Vec3& world_point) const override;
  double mass(std::size_t body) const override;
  // rigid/shapes.hpp's shape sampled by coupling/surface_samples.hpp (planes: false).
  bool sample_surface(std::size_t body, double spacing, const SampleHalf& half, SurfaceSamples& out) const override;
  Aabb world_aabb(std::size_t body) const override;
  // rigid::World's shape; its frame is the body frame.
  ShapeInstance shape_instance(std::size_t body) const override { return {&world_.shape(id(body)), pose(body)}; }
  void add_force_at_point(std::size_t body, const Vec3& force, const Vec3& world_point) override;
  void add_torque(std::size_t body, const Vec3& torque) override {
    if (!held_) world_.add_torque(id(body), torque);  // held at rest: the hold takes it
  }
  bool driven(std::size_t body) const override { return world_.driven(id(body)); }
  void advance_drives(double dt) override { world_.advance_drives(dt); }
  void set_kinematics(double time) override;
  // Held: point_velocity() is zero and contact forces are dropped (not accumulated).
  void hold_at_rest(bool hold) override { held_ = hold; }
  void step(double dt) override { world_.step(dt); }
  double mechanical_energy() const override;
  double external_work() const override;

  rigid::World& world() { return world_; }

 private:
  rigid::BodyId id(std::size_t body) const;
  rigid::World& world_;
  WorldRigidSystemOptions options_;
  bool held_ = false;
};

}  // namespace cosim::coupling
