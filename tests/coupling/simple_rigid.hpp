#pragma once
// A minimal rigid-body system with analytic shapes (sphere, box, plane): a test double
// of coupling::RigidSystem, compiled into test_coupling only. Static bodies, kinematic
// bodies driven by functions of time, and dynamic bodies integrated with the same
// staggered (symplectic Euler / central difference) scheme as the FE side:
//   v_{n+1/2} = v_{n-1/2} + dt (F_n / m + g),  x_{n+1} = x_n + dt v_{n+1/2}
//   w_{n+1/2} = w_{n-1/2} + dt I_n^-1 (tau_n - w x I_n w),  R_{n+1} = exp(dt [w_{n+1/2}]x) R_n
// (Euler's equations in the world frame, I_n = R_n I_body R_n^T).
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "coupling/rigid_interface.hpp"

namespace cosim::coupling {

// Shapes in body-local coordinates; signed_distance(p_local) follows SurfacePoint.
struct SphereShape {
  double radius = 0.0;
};
// Box of half extents (hx, hy, hz) centred on the body origin.
struct BoxShape {
  Vec3 half_extents = Vec3::Zero();
};
// Half-space z_local <= 0 (outward normal +z_local). The signed distance is that of
// the infinite half-space; the bounding box used by the broad phase is the slab
// |x|, |y| <= half_extent, -depth <= z <= 0 (so only bodies over that patch meet it).
struct PlaneShape {
  double half_extent = 1.0;  // m
  double depth = 0.1;        // m
};
using RigidShape = std::variant<SphereShape, BoxShape, PlaneShape>;

// Exact signed distance (negative inside), outward normal and closest surface point
// of a shape at a body-local point, from rigid/shapes (rigid::signed_distance; the box
// takes the closest face for interior points). Throws std::invalid_argument for a
// non-positive size.
SurfacePoint shape_signed_distance(const RigidShape& shape, const Vec3& local_point);
Aabb shape_local_aabb(const RigidShape& shape);

struct KinematicMotion {
  std::function<Pose(double)> pose;              // pose at time t
  std::function<Vec3(double)> linear_velocity;   // velocity of the body origin (m/s)
  std::function<Vec3(double)> angular_velocity;  // (rad/s), world frame; null = none
};

// Pure translation: pose(t) = {R0, p0 + s(t)}, velocity s'(t).
KinematicMotion translating_motion(const Pose& initial, std::function<Vec3(double)> displacement,
                                   std::function<Vec3(double)> velocity);
// Rotation about a fixed world axis through `point` at constant rate omega (rad/s),
// starting at t_start (at rest before): a drum.
KinematicMotion rotating_motion(const Pose& initial, const Vec3& axis, const Vec3& point, double omega,
                                double t_start = 0.0);

struct DynamicProperties {
  double mass = 1.0;                     // kg
  Vec3 inertia_diagonal = Vec3::Ones();  // principal inertia in the body frame (kg m^2)
  Vec3 velocity = Vec3::Zero();          // initial v_{-1/2} (m/s)
  Vec3 angular_velocity = Vec3::Zero();  // initial (rad/s)
};

class SimpleRigidSystem final : public RigidSystem {
 public:
  explicit SimpleRigidSystem(const Vec3& gravity = Vec3::Zero()) : gravity_(gravity) {}

  std::size_t add_static(std::string name, RigidShape shape, const Pose& pose);
  std::size_t add_kinematic(std::string name, RigidShape shape, KinematicMotion motion);
  std::size_t add_dynamic(std::string name, RigidShape shape, const Pose& pose, const DynamicProperties& properties);

  // RigidSystem
  std::size_t num_bodies() const override { return bodies_.size(); }
  std::string body_name(std::size_t body) const override { return at(body).name; }
  RigidMotion motion(std::size_t body) const override { return at(body).motion; }
  Pose pose(std::size_t body) const override { return at(body).pose; }
  Vec3 point_velocity(std::size_t body, const Vec3& world_point) const override;
  Pose pose_at(std::size_t body, double time) const override;
  SurfacePoint signed_distance(std::size_t body, const Vec3& world_point) const override;
  double mass(std::size_t body) const override { return at(body).motion == RigidMotion::Dynamic ? at(body).mass : 0.0; }
  // Spheres as ellipsoids, boxes as boxes (coupling/surface_samples.hpp); planes: false.
  bool sample_surface(std::size_t body, double spacing, const SampleHalf& half, SurfaceSamples& out) const override;
  Aabb world_aabb(std::size_t body) const override;
  // rigid/shapes.hpp's sphere (an ellipsoid), box or plane (turned so that its y is the
  // half-space's z); valid until the next add_*.
  ShapeInstance shape_instance(std::size_t body) const override;
  void add_force_at_point(std::size_t body, const Vec3& force, const Vec3& world_point) override;
  void set_kinematics(double time) override;
  void step(double dt) override;
  double mechanical_energy() const override;
  double external_work() const override { return 0.0; }  // gravity is in the potential

  // Force and torque (about the body origin) accumulated in the last step before
  // step() cleared them: the contact reaction on static/kinematic bodies.
  const Vec3& last_force(std::size_t body) const { return at(body).last_force; }
  const Vec3& last_torque(std::size_t body) const { return at(body).last_torque; }
  Vec3 linear_velocity(std::size_t body) const { return at(body).velocity; }
  Vec3 angular_velocity(std::size_t body) const { return at(body).angular_velocity; }
  double time() const { return time_; }

 private:
  struct Body {
    std::string name;
    RigidMotion motion = RigidMotion::Static;
    RigidShape shape;
    rigid::Shape exact;  // the same in rigid/shapes.hpp's terms
    Pose pose;
    KinematicMotion kinematic;
    double mass = 0.0;
    Vec3 inertia_diagonal = Vec3::Zero();
    Vec3 velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    Vec3 last_force = Vec3::Zero(), last_torque = Vec3::Zero();
  };
  const Body& at(std::size_t body) const;
  Body& at(std::size_t body);

  Vec3 gravity_;
  std::vector<Body> bodies_;
  double time_ = 0.0;
};

}  // namespace cosim::coupling
