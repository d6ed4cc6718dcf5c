#pragma once
// The narrow interface through which the coupling layer sees rigid bodies: poses,
// point velocities, signed distance to the body's surface, world bounding boxes, and
// a sink for contact forces. tests/coupling/simple_rigid.hpp (a test double) implements it with analytic
// shapes (tests, scenes without Bullet); an adapter over rigid::World (Bullet) only
// has to forward these calls body by body.
//
// Time convention (DESIGN.md, "Data flow of one run"): CoSimulation calls
// set_kinematics(t_n) before contact detection, so that static/kinematic bodies are
// at the same time t_n as the FE positions x_n; contact forces accumulate through
// add_force_at_point; step(dt) then advances dynamic bodies to t_n + dt with them
// and clears them.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rigid/shapes.hpp"

namespace cosim::coupling {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// x_world = rotation x_local + translation.
struct Pose {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  Vec3 to_world(const Vec3& local) const { return rotation * local + translation; }
  Vec3 to_local(const Vec3& world) const { return rotation.transpose() * (world - translation); }
};

// Axis-aligned box in world coordinates.
struct Aabb {
  Vec3 lower = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 upper = Vec3::Constant(-std::numeric_limits<double>::infinity());

  void expand(const Vec3& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void inflate(double margin) {
    lower.array() -= margin;
    upper.array() += margin;
  }
  bool valid() const { return (lower.array() <= upper.array()).all(); }
  // Closed-interval overlap (touching boxes overlap), as FCL's AABB::overlap.
  bool overlaps(const Aabb& o) const {
    return (lower.array() <= o.upper.array()).all() && (o.lower.array() <= upper.array()).all();
  }
  bool contains(const Vec3& p) const {
    return (lower.array() <= p.array()).all() && (p.array() <= upper.array()).all();
  }
};

// Signed distance query result, world frame: `distance` < 0 inside the body,
// `normal` the outward unit normal of the surface at `closest`, the closest surface
// point (for a point inside, the nearest point on the surface).
struct SurfacePoint {
  double distance = std::numeric_limits<double>::infinity();
  Vec3 normal = Vec3::UnitZ();
  Vec3 closest = Vec3::Zero();
};

// Points on a body's surface in its body frame, each with the area it stands for:
// the sampled (slave) side of rigid-rigid contact (coupling/surface_samples.hpp).
struct SampleHalf {      // which half of the surface (body frame) is sampled
  int axis = -1;         // 0, 1, 2 = x, y, z; -1 = all of it
  bool positive = true;  // keep axis >= 0 (true) or <= 0 (false)
};
struct SurfaceSamples {
  std::vector<Vec3> points;   // body frame (m)
  std::vector<double> areas;  // m^2, > 0
  double total_area() const {
    double a = 0.0;
    for (double x : areas) a += x;
    return a;
  }
};

// A body's exact shape (rigid/shapes.hpp) and the world pose of the shape's frame: what
// the narrow phase (coupling/convex_contact.hpp) needs. `shape` is null where the
// system has none to give; it stays valid as long as the system.
struct ShapeInstance {
  const rigid::Shape* shape = nullptr;
  Pose pose;
};

enum class RigidMotion {
  Static,     // never moves
  Kinematic,  // pose is a prescribed function of time; contact forces are reactions
  Dynamic,    // integrated by the rigid system under contact and other forces
};
const char* to_string(RigidMotion motion);

class RigidSystem {
 public:
  virtual ~RigidSystem() = default;

  virtual std::size_t num_bodies() const = 0;
  virtual std::string body_name(std::size_t body) const = 0;
  virtual RigidMotion motion(std::size_t body) const = 0;

  // Current pose and velocity of a material point currently at `world_point`.
  virtual Pose pose(std::size_t body) const = 0;
  virtual Vec3 point_velocity(std::size_t body, const Vec3& world_point) const = 0;
  // Pose at an arbitrary time for static and kinematic bodies (the prescribed
  // motion), so that FE nodes attached to them can follow exactly; throws
  // std::logic_error for dynamic bodies.
  virtual Pose pose_at(std::size_t body, double time) const = 0;

  virtual SurfacePoint signed_distance(std::size_t body, const Vec3& world_point) const = 0;
  // Dynamic bodies: mass (kg); 0 for static and kinematic ones.
  virtual double mass(std::size_t body) const = 0;
  // Samples of the body's surface about `spacing` (m) apart, in its body frame
  // (coupling/surface_samples.hpp). False when its shape cannot be sampled (a plane).
  virtual bool sample_surface(std::size_t body, double spacing, const SampleHalf& half, SurfaceSamples& out) const = 0;
  virtual Aabb world_aabb(std::size_t body) const = 0;
  // The body's shape and its frame's current pose, for rigid-rigid narrow_phase pairs;
  // the default has none (such pairs then use the sampled method or are refused).
  virtual ShapeInstance shape_instance(std::size_t /*body*/) const { return {}; }

  // Contact force (N) acting on the body at a world point (force and torque about
  // the centre of mass); accumulated until step(). On static/kinematic bodies it is
  // recorded as a reaction.
  virtual void add_force_at_point(std::size_t body, const Vec3& force, const Vec3& world_point) = 0;

  // Drives (rigid/drive.hpp): true for a kinematic body whose motion answers its
  // loads. advance_drives(dt) steps those drives from the current time by dt under
  // the forces added since the last step; the co-simulation calls it after all the
  // step's loads are in and before anything asks pose_at past the current time.
  virtual bool driven(std::size_t /*body*/) const { return false; }
  virtual void advance_drives(double /*dt*/) {}

  // A torque (N m, world) on the body, accumulated like add_force_at_point's; the
  // default refuses (a rigid system without it cannot take elastic supports' moments).
  virtual void add_torque(std::size_t body, const Vec3& /*torque*/) {
    throw std::logic_error("add_torque: rigid system does not take torques (body " + body_name(body) + ")");
  }

  // Moves static/kinematic bodies to time t (their prescribed pose and velocity).
  virtual void set_kinematics(double time) = 0;
  // Advances dynamic bodies by dt under the accumulated forces, then clears them.
  virtual void step(double dt) = 0;

  // The initial equilibrium stage (CoSimulation::run_equilibrium_stage): while held,
  // every body stays where it is at rest (point velocities zero, contact forces on it
  // dropped, step() not called), so that FE bodies settle against a scene frozen at
  // t = 0. A system that cannot hold refuses (the default).
  virtual void hold_at_rest(bool hold) {
    if (hold) throw std::logic_error("this rigid system cannot be held at rest for an equilibrium stage");
  }

  // Kinetic + potential energy of the dynamic bodies (J), and work of forces other
  // than contact on them (J); both 0 when there are none.
  virtual double mechanical_energy() const = 0;
  virtual double external_work() const = 0;
};

}  // namespace cosim::coupling
