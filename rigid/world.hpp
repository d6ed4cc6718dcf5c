#pragma once
// The rigid multibody world: a wrapper around Bullet's btDiscreteDynamicsWorld
// (double precision) holding static, kinematic (profile-driven) and dynamic bodies.
//
// * Kinematic bodies (drums, conveyor pallet) are placed exactly at their profile
//   pose at every step end: the pose is computed from the profile integrals (closed
//   form), never integrated, so they do not drift.
// * Dynamic bodies (the rigid football option) are stepped by Bullet exactly once per
//   step(dt) with internal step dt: stepSimulation(dt, 0) ("variable time step": one
//   internal step of the given size, no sub-stepping, no interpolation), so the rigid
//   state stays in lock-step with the FE time integration.
// * Contact between rigid bodies is NOT Bullet's business here (the coupling layer's
//   penalty contact does it): every body gets a btEmptyShape (Bullet needs a shape to
//   put a body in its world) and is added with collision filter group 0 and mask 0,
//   so the broad phase never forms a pair and no narrow phase, manifold or contact
//   constraint is ever created; CF_NO_CONTACT_RESPONSE is set as well. The geometry
//   the contact layer uses is the exact one of rigid/shapes.hpp.
// * Conventions: SI units, radians. A body's pose maps its local (shape) frame to the
//   world. linear_velocity() is the velocity of the body-frame origin (the pose's
//   translation); centre_of_mass*() name the centre of mass explicitly.
//
// Time integration of dynamic bodies (Bullet's, semi-implicit Euler):
//   v_{n+1} = v_n + (F/m + g) dt,  x_{n+1} = x_n + v_{n+1} dt
// (centre of mass), first order: under a constant acceleration a the position after N
// steps is x0 + v0 t + a dt^2 N (N+1)/2 = x0 + v0 t + a t^2/2 + a t dt/2.
// Rotation (selectable, WorldOptions::rotation):
//   MomentumMidpoint (default): the world-frame angular momentum about the centre of
//     mass L is the state, L_{n+1} = L_n + tau dt (exact conservation without torque);
//     the step's angular velocity solves w = I_w(R_mid)^-1 L_{n+1}, R_mid =
//     exp(w dt/2) R_n (implicit midpoint on SO(3), fixed-point iteration), and Bullet
//     rotates the body by exp(w dt) (its exponential-map integrateTransform). Second
//     order, time-reversible; the gyroscopic effect is contained in it.
//   BulletImplicitGyroscopic: Bullet's default for 2.83+
//     (BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY, one Newton step of the implicit
//     body-frame Euler equations): stable but dissipative, does not conserve L.
//   BulletNoGyroscopic: w_{n+1} = w_n + I_w^-1 tau dt, no gyroscopic term (wrong for
//     tumbling asymmetric bodies; kept for comparison).
//
// Allocation: adding bodies allocates; step() and the queries do not (Bullet reuses
// its arrays after the first step).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "rigid/drive.hpp"
#include "rigid/motion_profile.hpp"
#include "rigid/shapes.hpp"

namespace cosim::state {
class StateArchive;
}

namespace cosim::rigid {

// Standard acceleration of gravity, 9.80665 m/s^2 (3rd CGPM 1901, ISO 80000-3).
constexpr double kStandardGravity = 9.80665;

// Rigid transform: x_world = rotation * x_local + translation.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return rotation * local + translation; }
  Eigen::Vector3d apply_inverse(const Eigen::Vector3d& world) const {
    return rotation.transpose() * (world - translation);
  }
  Pose operator*(const Pose& other) const {
    return {rotation * other.rotation, rotation * other.translation + translation};
  }
  Pose inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
  static Pose from_translation(const Eigen::Vector3d& t) { return {Eigen::Matrix3d::Identity(), t}; }
  // Rotation by `angle` (rad) about unit `axis`, then translation.
  static Pose from_axis_angle(const Eigen::Vector3d& axis, double angle,
                              const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
    return {Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(), t};
  }
};

struct BodyVelocity {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // of the body-frame origin (m/s)
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // world frame (rad/s)
};

// A commanded motion: translation s(t) = translation.integral(t) along the unit
// `direction`, plus rotation theta(t) = rotation.integral(t) about the unit `axis`
// through `pivot` (world frame; the pivot travels with the translation). A world
// point x0 of the body at t = 0 is at
//   x(t) = Rot(axis, theta) (x0 - pivot) + pivot + direction s(t)
// and a world point x of the body moves with
//   v = direction s'(t) + theta'(t) axis x (x - pivot - direction s(t)).
// With a non-ideal drive (rigid/drive.hpp) the profile is the command and theta(t)
// (s(t)) the drive's actual motion; World::advance_drives steps it under the load.
struct KinematicMotion {
  MotionProfile translation;                             // speed along direction (m/s)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // normalised on add
  MotionProfile rotation;                                // rate about axis (rad/s)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();       // normalised on add
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();       // a point of the axis at t = 0
  Drive translation_drive;                               // ideal: s(t) = the profile's integral
  Drive rotation_drive;                                  // ideal: theta(t) = the profile's integral

  bool driven() const { return !translation_drive.ideal() || !rotation_drive.ideal(); }
  // Actual angle theta(t) (rad) and travel s(t) (m), and their rates.
  double angle_at(double t) const { return rotation_drive.position_at(rotation, t); }
  double travel_at(double t) const { return translation_drive.position_at(translation, t); }
  double angular_rate_at(double t) const { return rotation_drive.rate_at(rotation, t); }
  double speed_at(double t) const { return translation_drive.rate_at(translation, t); }

  Pose pose_at(const Pose& initial, double t) const;
  // Angular velocity at t (world).
  Eigen::Vector3d angular_velocity_at(double t) const;
  // Velocity at t of the body point that is at `world_point` at t.
  Eigen::Vector3d point_velocity_at(const Eigen::Vector3d& world_point, double t) const;
};

enum class BodyKind { Static, Kinematic, Dynamic };
const char* to_string(BodyKind kind);

struct BodyId {
  int index = -1;
  bool valid() const { return index >= 0; }
  friend bool operator==(BodyId, BodyId) = default;
};

enum class RotationIntegrator { MomentumMidpoint, BulletImplicitGyroscopic, BulletNoGyroscopic };

struct WorldOptions {
  // Y is vertical in the paper's scene (lift along +Y), hence -Y gravity by default.
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, -kStandardGravity, 0.0);
  RotationIntegrator rotation = RotationIntegrator::MomentumMidpoint;
};

// Sums over the dynamic bodies (J). With E_pot = -m g . x_com, the continuous balance
// is kinetic + potential - applied_work = const. Bullet's semi-implicit Euler makes
// the discrete gravity work sum(m g . v_mid dt) differ from -delta(potential) by
// m |g|^2 dt t / 2 in free flight (first order in dt); with `gravity_work` instead,
// kinetic - gravity_work - applied_work = const holds to rounding for translation
// (and for rotation about a fixed axis).
struct EnergyReport {
  double kinetic = 0.0;       // 1/2 m |v_com|^2 + 1/2 w . I_w w
  double potential = 0.0;     // -m g . x_com (zero at the world origin)
  double applied_work = 0.0;  // sum over steps of F . v_mid dt + tau . w_mid dt
  double gravity_work = 0.0;  // sum over steps of m g . v_com,mid dt
};

class World {
 public:
  explicit World(WorldOptions options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- building (allocates) ----
  BodyId add_static_body(Shape shape, const Pose& pose);
  // `initial_pose` is the pose at t = 0; the body is placed at its pose at the
  // current time() immediately.
  BodyId add_kinematic_body(Shape shape, const Pose& initial_pose, KinematicMotion motion);
  // Mass properties from the shape scaled to `mass` (centre and inertia in the body
  // frame), unless `inertia` (about the centre of mass, body axes) overrides the
  // inertia tensor. `velocity`: initial velocity of the body origin and angular
  // velocity.
  BodyId add_dynamic_body(Shape shape, double mass, const Pose& pose,
                          const std::optional<Eigen::Matrix3d>& inertia = std::nullopt,
                          const BodyVelocity& velocity = {});

  // ---- stepping ----
  // Advance time by dt: kinematic bodies to their exact pose at t + dt, dynamic bodies
  // one Bullet step of dt under gravity and the forces accumulated since the last
  // step; the accumulated wrenches become the last step's reactions and are cleared.
  void step(double dt);
  double time() const;
  std::int64_t step_count() const;
  const WorldOptions& options() const;
  int num_bodies() const;

  // ---- queries (current time) ----
  // References returned (shape, pose, mass properties, reactions) stay valid for the
  // World's lifetime; the values behind pose() and the reactions change with step().
  BodyKind kind(BodyId id) const;
  const Shape& shape(BodyId id) const;
  const Pose& pose(BodyId id) const;
  Eigen::Vector3d linear_velocity(BodyId id) const;  // of the body origin
  Eigen::Vector3d angular_velocity(BodyId id) const;
  Eigen::Vector3d point_velocity(BodyId id, const Eigen::Vector3d& world_point) const;
  // Dynamic bodies: mass, body-frame mass properties, world centre of mass and its
  // velocity, momenta (angular about the centre of mass, world frame). Static and
  // kinematic bodies report zero mass and their origin as centre.
  double mass(BodyId id) const;
  const MassProperties& mass_properties(BodyId id) const;
  Eigen::Vector3d centre_of_mass(BodyId id) const;
  Eigen::Vector3d centre_of_mass_velocity(BodyId id) const;
  Eigen::Vector3d linear_momentum(BodyId id) const;
  Eigen::Vector3d angular_momentum(BodyId id) const;
  // Static and kinematic bodies at any time t (e.g. t + dt/2 for a central-difference
  // coupling); throws InvalidParameter("body") for a dynamic body.
  Pose pose_at(BodyId id, double t) const;
  Eigen::Vector3d point_velocity_at(BodyId id, const Eigen::Vector3d& world_point, double t) const;

  // ---- drives of kinematic bodies (rigid/drive.hpp) ----
  // True when the kinematic body has a non-ideal drive (its motion depends on loads).
  bool driven(BodyId id) const;
  // Steps every non-ideal drive over [time(), time() + dt] under the wrench
  // accumulated since the last step (add_force_at_point / add_torque: its moment about
  // the axis through the current pivot, its force along the direction). Call once per
  // step, after the loads of the step start are in and before step(dt) and before
  // pose_at(t) for t past time(); without it the drive keeps its last step's law.
  void advance_drives(double dt);
  // The kinematic body's motion (profiles, command, drive state).
  const KinematicMotion& kinematic_motion(BodyId id) const;
  // Angular velocity at time t of a static or kinematic body (world).
  Eigen::Vector3d angular_velocity_at(BodyId id, double t) const;

  // Overwrite a dynamic body's velocity (origin velocity + angular velocity).
  void set_velocity(BodyId id, const BodyVelocity& velocity);
  // Locks translation along and rotation about world axes (true = locked) of a dynamic
  // body: a body cut by the symmetry plane z = const of a half model keeps uz, rx, ry
  // locked. Locked components of the velocity are zeroed; forces and torques along
  // them are taken by the lock (they do no work).
  void set_locked_dofs(BodyId id, const std::array<bool, 3>& translation, const std::array<bool, 3>& rotation);

  // ---- forces ----
  // Accumulate a force applied at a world point for the next step (torque about the
  // body's current origin, and for dynamic bodies about the centre of mass). On static
  // and kinematic bodies the wrench moves nothing and is only recorded.
  void add_force_at_point(BodyId id, const Eigen::Vector3d& force, const Eigen::Vector3d& world_point);
  void add_torque(BodyId id, const Eigen::Vector3d& torque);
  // The wrench accumulated during the last completed step, for every body kind (for
  // static and kinematic bodies the reaction the prescribed motion had to supply the
  // negative of; for dynamic bodies the applied load). Torque about the body origin at
  // the time the forces were added.
  const Eigen::Vector3d& reaction_force(BodyId id) const;
  const Eigen::Vector3d& reaction_torque(BodyId id) const;

  // ---- energy of dynamic bodies (0 for the others) ----
  double kinetic_energy(BodyId id) const;
  double potential_energy(BodyId id) const;
  double applied_work(BodyId id) const;
  double gravity_work(BodyId id) const;
  EnergyReport energy() const;

  // ---- checkpoint state (state/state_archive.hpp) ----
  // The clock (time, its compensation, step count) and, one group per body ("0",
  // "1", ...): the last step's reactions; for dynamic bodies Bullet's centre-of-mass
  // transform as its 9 basis entries and origin (a quaternion would not round-trip
  // bit for bit), Bullet's velocities, and the body's centre-of-mass velocity, angular
  // velocity, angular momentum and works. Kinematic bodies are functions of time: on
  // restore they are placed at their profile pose at the restored time. Everything
  // else (pose, centre of mass, inertia in the world) follows from the transform as in
  // step(). Bodies must have been added as in the saved world.
  void visit_state(state::StateArchive& archive);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cosim::rigid
