#include "rigid/world.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletCollision/CollisionShapes/btEmptyShape.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "rigid/error.hpp"
#include "state/state_archive.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "cosim::rigid needs Bullet in double precision (pkg-config bullet-float64)"
#endif

namespace cosim::rigid {

namespace {

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d from_bt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform to_bt(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  const btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, to_bt(t));
}

Eigen::Matrix3d from_bt(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  }
  return r;
}

void check_pose(const Pose& pose, const std::string& name) {
  if (!pose.rotation.allFinite() || !pose.translation.allFinite()) {
    throw InvalidParameter(name, "must be finite");
  }
  const double orth = (pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-9 || pose.rotation.determinant() < 0.0) {
    throw InvalidParameter(name + ".rotation",
                           "must be a proper rotation matrix (R^T R = I, "
                           "det R = +1)");
  }
}

Eigen::Vector3d unit_or_throw(const Eigen::Vector3d& v, const std::string& name) {
  const double n = v.norm();
  if (!std::isfinite(n) || !(n > 0.0)) throw InvalidParameter(name, "must be a finite non-zero vector");
  return v / n;
}

// Rotation by the vector w * h (exponential map of so(3)).
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w, double h) {
  const double n = w.norm();
  if (!(n > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(n * h, w / n).toRotationMatrix();
}

}  // namespace

const char* to_string(BodyKind kind) {
  switch (kind) {
    case BodyKind::Static: return "static";
    case BodyKind::Kinematic: return "kinematic";
    case BodyKind::Dynamic: return "dynamic";
  }
  return "unknown";
}

// ---- KinematicMotion -------------------------------------------------------------
Pose KinematicMotion::pose_at(const Pose& initial, double t) const {
  const double theta = angle_at(t);
  const double s = travel_at(t);
  const Eigen::Matrix3d q = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
  Pose p;
  p.rotation = q * initial.rotation;
  p.translation = q * (initial.translation - pivot) + pivot + direction * s;
  return p;
}

Eigen::Vector3d KinematicMotion::angular_velocity_at(double t) const { return angular_rate_at(t) * axis; }

Eigen::Vector3d KinematicMotion::point_velocity_at(const Eigen::Vector3d& world_point, double t) const {
  const double s = travel_at(t);
  const Eigen::Vector3d centre = pivot + direction * s;
  return direction * speed_at(t) + angular_velocity_at(t).cross(world_point - centre);
}

// ---- World internals -------------------------------------------------------------
struct World::Impl {
  struct Body {
    BodyKind kind = BodyKind::Static;
    Shape shape;
    Pose pose;  // body frame -> world, current
    // Kinematic: pose at t = 0 and the motion.
    Pose initial_pose;
    KinematicMotion motion;
    // Dynamic: body-frame mass properties; principal frame P: columns of r_bp are the
    // principal axes in body axes, its origin the centre of mass mp.centre. Bullet's
    // rigid body lives in P (Bullet supports diagonal inertia only).
    MassProperties mp;
    Eigen::Matrix3d r_bp = Eigen::Matrix3d::Identity();
    Eigen::Vector3d inertia_principal = Eigen::Vector3d::Zero();
    Eigen::Matrix3d r_wp = Eigen::Matrix3d::Identity();  // principal frame -> world
    Eigen::Vector3d com = Eigen::Vector3d::Zero();       // world centre of mass
    Eigen::Vector3d v_com = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  // angular, about com, world
    // 1 = free, 0 = locked, per world axis (set_locked_dofs).
    Eigen::Vector3d free_translation = Eigen::Vector3d::Ones(), free_rotation = Eigen::Vector3d::Ones();
    double work = 0.0, gravity_work = 0.0;
    // Wrench accumulated for the next step (torque about the origin at add time) and
    // that of the last step.
    Eigen::Vector3d force_acc = Eigen::Vector3d::Zero(), torque_acc = Eigen::Vector3d::Zero();
    Eigen::Vector3d reaction_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d reaction_torque = Eigen::Vector3d::Zero();
    std::unique_ptr<btRigidBody> rb;

    Eigen::Matrix3d inertia_world() const { return r_wp * inertia_principal.asDiagonal() * r_wp.transpose(); }
    Eigen::Vector3d inv_inertia_world_times(const Eigen::Matrix3d& r, const Eigen::Vector3d& v) const {
      return r * (r.transpose() * v).cwiseQuotient(inertia_principal);
    }
  };

  WorldOptions options;
  double time = 0.0, time_compensation = 0.0;  // Neumaier-compensated sum of the dt's
  std::int64_t steps = 0;
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btEmptyShape> empty_shape;
  std::vector<std::unique_ptr<Body>> bodies;  // stable addresses: shape()/pose() references stay valid

  explicit Impl(WorldOptions opts) : options(std::move(opts)) {
    if (!options.gravity.allFinite()) throw InvalidParameter("gravity", "must be finite");
    // No contact manifolds or collision algorithms are ever created (see world.hpp):
    // minimal pools instead of the default 4096 each (which cost ~25 ms per World).
    btDefaultCollisionConstructionInfo pools;
    pools.m_defaultMaxPersistentManifoldPoolSize = 1;
    pools.m_defaultMaxCollisionAlgorithmPoolSize = 1;
    config = std::make_unique<btDefaultCollisionConfiguration>(pools);
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), config.get());
    world->setGravity(to_bt(options.gravity));
    empty_shape = std::make_unique<btEmptyShape>();
  }

  ~Impl() {
    for (auto& b : bodies) {
      if (b->rb) world->removeRigidBody(b->rb.get());
    }
    bodies.clear();
    world.reset();
  }

  Body& body(BodyId id) {
    if (id.index < 0 || id.index >= static_cast<int>(bodies.size())) {
      throw InvalidParameter("body", "unknown body id " + std::to_string(id.index));
    }
    return *bodies[static_cast<std::size_t>(id.index)];
  }
  const Body& body(BodyId id) const { return const_cast<Impl*>(this)->body(id); }

  // Bullet's body: empty shape, never collides (group 0, mask 0), never sleeps.
  void add_to_bullet(Body& b, double mass, const Eigen::Vector3d& inertia_diag, const btTransform& transform) {
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, empty_shape.get(), to_bt(inertia_diag));
    info.m_startWorldTransform = transform;
    info.m_linearDamping = 0.0;
    info.m_angularDamping = 0.0;
    info.m_linearSleepingThreshold = 0.0;
    info.m_angularSleepingThreshold = 0.0;
    b.rb = std::make_unique<btRigidBody>(info);
    int flags = b.rb->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE;
    if (b.kind == BodyKind::Kinematic) flags |= btCollisionObject::CF_KINEMATIC_OBJECT;
    if (b.kind == BodyKind::Static) flags |= btCollisionObject::CF_STATIC_OBJECT;
    b.rb->setCollisionFlags(flags);
    b.rb->setActivationState(DISABLE_DEACTIVATION);
    b.rb->setFlags(options.rotation == RotationIntegrator::BulletImplicitGyroscopic
                       ? BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY
                       : 0);
    world->addRigidBody(b.rb.get(), /*group=*/0, /*mask=*/0);
    if (b.kind == BodyKind::Dynamic) b.rb->setGravity(to_bt(options.gravity));
  }

  void sync_dynamic_from_bullet(Body& b) {
    const btTransform& t = b.rb->getCenterOfMassTransform();
    b.r_wp = from_bt(t.getBasis());
    b.com = from_bt(t.getOrigin());
    b.v_com = from_bt(b.rb->getLinearVelocity());
    // Body frame pose: T_wb = T_wp * T_pb, T_pb = (r_bp^T, -r_bp^T c).
    b.pose.rotation = b.r_wp * b.r_bp.transpose();
    b.pose.translation = b.com - b.pose.rotation * b.mp.centre;
  }

  void set_kinematic_state(Body& b, double t) {
    b.pose = b.motion.pose_at(b.initial_pose, t);
    b.omega = b.motion.angular_velocity_at(t);
    const btTransform tr = to_bt(b.pose.rotation, b.pose.translation);
    b.rb->setWorldTransform(tr);
    b.rb->setInterpolationWorldTransform(tr);
    b.rb->setLinearVelocity(to_bt(b.motion.point_velocity_at(b.pose.translation, t)));
    b.rb->setAngularVelocity(to_bt(b.omega));
    b.rb->setInterpolationLinearVelocity(b.rb->getLinearVelocity());
    b.rb->setInterpolationAngularVelocity(b.rb->getAngularVelocity());
  }

  // Implicit midpoint angular velocity for the step (see world.hpp):
  // w = I_w(R_mid)^-1 L, R_mid = exp(w dt/2) R_n, by fixed-point iteration (contraction
  // factor about |w| dt; converges to rounding in a few sweeps for |w| dt << 1).
  Eigen::Vector3d midpoint_omega(const Body& b, const Eigen::Vector3d& l, double dt) const {
    Eigen::Vector3d w = b.inv_inertia_world_times(b.r_wp, l);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Matrix3d r_mid = exp_so3(w, 0.5 * dt) * b.r_wp;
      const Eigen::Vector3d w_new = b.inv_inertia_world_times(r_mid, l);
      const double change = (w_new - w).norm();
      w = w_new;
      if (change <= 1e-15 * w.norm()) break;
    }
    return w;
  }
};

// ---- World -----------------------------------------------------------------------
World::World(WorldOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

BodyId World::add_static_body(Shape shape, const Pose& pose) {
  validate(shape);
  check_pose(pose, "pose");
  auto owned = std::make_unique<Impl::Body>();
  Impl::Body& b = *owned;
  b.kind = BodyKind::Static;
  b.shape = std::move(shape);
  b.pose = pose;
  b.initial_pose = pose;
  b.mp.centre = Eigen::Vector3d::Zero();
  impl_->add_to_bullet(b, 0.0, Eigen::Vector3d::Zero(), to_bt(pose.rotation, pose.translation));
  impl_->bodies.push_back(std::move(owned));
  return BodyId{static_cast<int>(impl_->bodies.size()) - 1};
}

BodyId World::add_kinematic_body(Shape shape, const Pose& initial_pose, KinematicMotion motion) {
  validate(shape);
  check_pose(initial_pose, "initial_pose");
  motion.direction = unit_or_throw(motion.direction, "motion.direction");
  motion.axis = unit_or_throw(motion.axis, "motion.axis");
  if (!motion.pivot.allFinite()) throw InvalidParameter("motion.pivot", "must be finite");
  auto owned = std::make_unique<Impl::Body>();
  Impl::Body& b = *owned;
  b.kind = BodyKind::Kinematic;
  b.shape = std::move(shape);
  b.initial_pose = initial_pose;
  b.motion = std::move(motion);
  b.motion.translation_drive.start(b.motion.translation, impl_->time);
  b.motion.rotation_drive.start(b.motion.rotation, impl_->time);
  impl_->add_to_bullet(b, 0.0, Eigen::Vector3d::Zero(), to_bt(initial_pose.rotation, initial_pose.translation));
  impl_->set_kinematic_state(b, impl_->time);
  impl_->bodies.push_back(std::move(owned));
  return BodyId{static_cast<int>(impl_->bodies.size()) - 1};
}

BodyId World::add_dynamic_body(Shape shape, double mass, const Pose& pose,
                               const std::optional<Eigen::Matrix3d>& inertia, const BodyVelocity& velocity) {
  validate(shape);
  check_pose(pose, "pose");
  if (!(std::isfinite(mass) && mass > 0.0)) {
    throw InvalidParameter("mass", "must be finite and > 0, got " + std::to_string(mass));
  }
  if (!velocity.linear.allFinite() || !velocity.angular.allFinite()) {
    throw InvalidParameter("velocity", "must be finite");
  }
  auto owned = std::make_unique<Impl::Body>();
  Impl::Body& b = *owned;
  b.kind = BodyKind::Dynamic;
  b.shape = std::move(shape);
  b.mp = mass_properties_for_mass(b.shape, mass);
  if (inertia) {
    const Eigen::Matrix3d& j = *inertia;
    const double scale = j.cwiseAbs().maxCoeff();
    if (!j.allFinite() || !(scale > 0.0) || (j - j.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      throw InvalidParameter("inertia", "must be a finite symmetric non-zero tensor");
    }
    b.mp.inertia = 0.5 * (j + j.transpose());
  }
  // Principal axes (Bullet holds a diagonal inertia only). A diagonal tensor keeps the
  // body axes exactly.
  const Eigen::Matrix3d& j = b.mp.inertia;
  if (j(0, 1) == 0.0 && j(0, 2) == 0.0 && j(1, 2) == 0.0) {
    b.r_bp.setIdentity();
    b.inertia_principal = j.diagonal();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(j);
    b.r_bp = eig.eigenvectors();
    if (b.r_bp.determinant() < 0.0) b.r_bp.col(2) = -b.r_bp.col(2);
    b.inertia_principal = eig.eigenvalues();
  }
  const Eigen::Vector3d& ip = b.inertia_principal;
  const double tol = 1e-12 * ip.cwiseAbs().maxCoeff();
  if (!(ip.minCoeff() > 0.0) || ip[0] > ip[1] + ip[2] + tol || ip[1] > ip[0] + ip[2] + tol ||
      ip[2] > ip[0] + ip[1] + tol) {
    throw InvalidParameter("inertia",
                           "principal moments must be > 0 and satisfy the triangle inequality "
                           "I1 <= I2 + I3");
  }
  b.pose = pose;
  b.r_wp = pose.rotation * b.r_bp;
  b.com = pose.apply(b.mp.centre);
  impl_->add_to_bullet(b, mass, ip, to_bt(b.r_wp, b.com));
  impl_->bodies.push_back(std::move(owned));
  const BodyId id{static_cast<int>(impl_->bodies.size()) - 1};
  set_velocity(id, velocity);
  return id;
}

void World::set_locked_dofs(BodyId id, const std::array<bool, 3>& translation, const std::array<bool, 3>& rotation) {
  Impl::Body& b = impl_->body(id);
  if (b.kind != BodyKind::Dynamic) {
    throw InvalidParameter("body",
                           "set_locked_dofs needs a dynamic body, got a " + std::string(to_string(b.kind)) + " one");
  }
  for (int c = 0; c < 3; ++c) {
    b.free_translation[c] = translation[static_cast<std::size_t>(c)] ? 0.0 : 1.0;
    b.free_rotation[c] = rotation[static_cast<std::size_t>(c)] ? 0.0 : 1.0;
  }
  b.rb->setLinearFactor(to_bt(b.free_translation));
  b.rb->setAngularFactor(to_bt(b.free_rotation));
  set_velocity(id, {b.v_com - b.omega.cross(b.com - b.pose.translation), b.omega});
}

void World::set_velocity(BodyId id, const BodyVelocity& velocity) {
  Impl::Body& b = impl_->body(id);
  if (b.kind != BodyKind::Dynamic) {
    throw InvalidParameter("body",
                           "set_velocity needs a dynamic body, got a " + std::string(to_string(b.kind)) + " one");
  }
  if (!velocity.linear.allFinite() || !velocity.angular.allFinite()) {
    throw InvalidParameter("velocity", "must be finite");
  }
  b.omega = velocity.angular.cwiseProduct(b.free_rotation);
  b.v_com = (velocity.linear + b.omega.cross(b.com - b.pose.translation)).cwiseProduct(b.free_translation);
  b.momentum = b.inertia_world() * b.omega;
  b.rb->setLinearVelocity(to_bt(b.v_com));
  b.rb->setAngularVelocity(to_bt(b.omega));
}

void World::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw InvalidParameter("dt", "must be finite and > 0, got " + std::to_string(dt));
  }
  if (dt < SIMD_EPSILON) {  // Bullet's btFuzzyZero(dt): it would take no step at all
    throw InvalidParameter("dt", "must be >= " + std::to_string(SIMD_EPSILON) + " (Bullet takes no step below), got " +
                                     std::to_string(dt));
  }
  Impl& im = *impl_;
  // Time after the step, compensated summation (Neumaier) so that t_n stays within
  // rounding of the exact sum of the steps.
  const double t_next_raw = im.time + dt;
  double comp = im.time_compensation;
  if (std::abs(im.time) >= dt) {
    comp += (im.time - t_next_raw) + dt;
  } else {
    comp += (dt - t_next_raw) + im.time;
  }
  const double t_next = t_next_raw + comp;

  const bool momentum_scheme = im.options.rotation == RotationIntegrator::MomentumMidpoint;
  for (auto& owned : im.bodies) {
    Impl::Body& b = *owned;
    if (b.kind != BodyKind::Dynamic) continue;
    const Eigen::Vector3d f = b.force_acc;
    const Eigen::Vector3d tau =
        (b.torque_acc - (b.com - b.pose.translation).cross(f)).cwiseProduct(b.free_rotation);  // about com
    b.rb->applyCentralForce(to_bt(f));  // Bullet adds gravity itself (both scaled by the linear factor)
    if (momentum_scheme) {
      const Eigen::Vector3d l_next = b.momentum + tau * dt;
      b.rb->setAngularVelocity(to_bt(im.midpoint_omega(b, l_next, dt).cwiseProduct(b.free_rotation)));
    } else {
      b.rb->applyTorque(to_bt(tau));
    }
  }

  // Exactly one internal Bullet step of size dt (maxSubSteps = 0: variable step).
  const int substeps = im.world->stepSimulation(dt, 0);
  if (substeps != 1) {
    throw InvalidParameter("dt", "Bullet took " + std::to_string(substeps) +
                                     " internal steps for dt = " + std::to_string(dt) + " (dt too small?)");
  }

  for (auto& owned : im.bodies) {
    Impl::Body& b = *owned;
    if (b.kind == BodyKind::Dynamic) {
      const Eigen::Vector3d f = b.force_acc;
      const Eigen::Vector3d tau = (b.torque_acc - (b.com - b.pose.translation).cross(f)).cwiseProduct(b.free_rotation);
      const Eigen::Vector3d v_old = b.v_com, w_old = b.omega;
      im.sync_dynamic_from_bullet(b);
      if (momentum_scheme) {
        b.momentum += tau * dt;
        b.omega = b.inv_inertia_world_times(b.r_wp, b.momentum);
        if (b.free_rotation != Eigen::Vector3d::Ones()) {
          // A locked axis holds no angular velocity; the momentum follows the projection.
          b.omega = b.omega.cwiseProduct(b.free_rotation);
          b.momentum = b.inertia_world() * b.omega;
        }
        b.rb->setAngularVelocity(to_bt(b.omega));
      } else {
        b.omega = from_bt(b.rb->getAngularVelocity());
        b.momentum = b.inertia_world() * b.omega;
      }
      const Eigen::Vector3d v_mid = 0.5 * (v_old + b.v_com);
      const Eigen::Vector3d w_mid = 0.5 * (w_old + b.omega);
      b.work += (f.dot(v_mid) + tau.dot(w_mid)) * dt;
      b.gravity_work += b.mp.mass * im.options.gravity.dot(v_mid) * dt;
    } else if (b.kind == BodyKind::Kinematic) {
      im.set_kinematic_state(b, t_next);
    }
    b.reaction_force = b.force_acc;
    b.reaction_torque = b.torque_acc;
    b.force_acc.setZero();
    b.torque_acc.setZero();
  }
  im.time = t_next_raw;
  im.time_compensation = comp;
  ++im.steps;
}

bool World::driven(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  return b.kind == BodyKind::Kinematic && b.motion.driven();
}

void World::advance_drives(double dt) {
  Impl& im = *impl_;
  const double t = time();
  for (auto& owned : im.bodies) {
    Impl::Body& b = *owned;
    if (b.kind != BodyKind::Kinematic || !b.motion.driven()) continue;
    KinematicMotion& m = b.motion;
    // The accumulated torque is about the body origin; about the current pivot
    // c = pivot + direction s(t): tau_c = tau_o + (o - c) x F.
    const Eigen::Vector3d centre = m.pivot + m.direction * m.travel_at(t);
    const Eigen::Vector3d torque = b.torque_acc + (b.pose.translation - centre).cross(b.force_acc);
    m.translation_drive.advance(m.translation, t, dt, m.direction.dot(b.force_acc));
    m.rotation_drive.advance(m.rotation, t, dt, m.axis.dot(torque));
  }
}

const KinematicMotion& World::kinematic_motion(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  if (b.kind != BodyKind::Kinematic)
    throw InvalidParameter("body", "body " + std::to_string(id.index) + " is not kinematic");
  return b.motion;
}

Eigen::Vector3d World::angular_velocity_at(BodyId id, double t) const {
  const Impl::Body& b = impl_->body(id);
  if (b.kind == BodyKind::Dynamic)
    throw InvalidParameter("body", "angular_velocity_at: body " + std::to_string(id.index) + " is dynamic");
  return b.kind == BodyKind::Kinematic ? b.motion.angular_velocity_at(t) : Eigen::Vector3d::Zero();
}

double World::time() const { return impl_->time + impl_->time_compensation; }
std::int64_t World::step_count() const { return impl_->steps; }
const WorldOptions& World::options() const { return impl_->options; }
int World::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

BodyKind World::kind(BodyId id) const { return impl_->body(id).kind; }
const Shape& World::shape(BodyId id) const { return impl_->body(id).shape; }
const Pose& World::pose(BodyId id) const { return impl_->body(id).pose; }

Eigen::Vector3d World::linear_velocity(BodyId id) const { return point_velocity(id, impl_->body(id).pose.translation); }

Eigen::Vector3d World::angular_velocity(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  return b.kind == BodyKind::Static ? Eigen::Vector3d::Zero() : b.omega;
}

Eigen::Vector3d World::point_velocity(BodyId id, const Eigen::Vector3d& world_point) const {
  const Impl::Body& b = impl_->body(id);
  switch (b.kind) {
    case BodyKind::Static: return Eigen::Vector3d::Zero();
    case BodyKind::Kinematic: return b.motion.point_velocity_at(world_point, time());
    case BodyKind::Dynamic: return b.v_com + b.omega.cross(world_point - b.com);
  }
  return Eigen::Vector3d::Zero();
}

double World::mass(BodyId id) const { return impl_->body(id).mp.mass; }
const MassProperties& World::mass_properties(BodyId id) const { return impl_->body(id).mp; }

Eigen::Vector3d World::centre_of_mass(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  return b.kind == BodyKind::Dynamic ? b.com : b.pose.translation;
}

Eigen::Vector3d World::centre_of_mass_velocity(BodyId id) const { return point_velocity(id, centre_of_mass(id)); }

Eigen::Vector3d World::linear_momentum(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  return b.kind == BodyKind::Dynamic ? Eigen::Vector3d(b.mp.mass * b.v_com) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d World::angular_momentum(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  return b.kind == BodyKind::Dynamic ? b.momentum : Eigen::Vector3d::Zero();
}

Pose World::pose_at(BodyId id, double t) const {
  const Impl::Body& b = impl_->body(id);
  switch (b.kind) {
    case BodyKind::Static: return b.pose;
    case BodyKind::Kinematic: return b.motion.pose_at(b.initial_pose, t);
    case BodyKind::Dynamic: break;
  }
  throw InvalidParameter("body", "pose_at(t) needs a static or kinematic body");
}

Eigen::Vector3d World::point_velocity_at(BodyId id, const Eigen::Vector3d& world_point, double t) const {
  const Impl::Body& b = impl_->body(id);
  switch (b.kind) {
    case BodyKind::Static: return Eigen::Vector3d::Zero();
    case BodyKind::Kinematic: return b.motion.point_velocity_at(world_point, t);
    case BodyKind::Dynamic: break;
  }
  throw InvalidParameter("body", "point_velocity_at(t) needs a static or kinematic body");
}

void World::add_force_at_point(BodyId id, const Eigen::Vector3d& force, const Eigen::Vector3d& world_point) {
  Impl::Body& b = impl_->body(id);
  b.force_acc += force;
  b.torque_acc += (world_point - b.pose.translation).cross(force);
}

void World::add_torque(BodyId id, const Eigen::Vector3d& torque) { impl_->body(id).torque_acc += torque; }

const Eigen::Vector3d& World::reaction_force(BodyId id) const { return impl_->body(id).reaction_force; }
const Eigen::Vector3d& World::reaction_torque(BodyId id) const { return impl_->body(id).reaction_torque; }

double World::kinetic_energy(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  if (b.kind != BodyKind::Dynamic) return 0.0;
  return 0.5 * b.mp.mass * b.v_com.squaredNorm() + 0.5 * b.omega.dot(b.inertia_world() * b.omega);
}

double World::potential_energy(BodyId id) const {
  const Impl::Body& b = impl_->body(id);
  if (b.kind != BodyKind::Dynamic) return 0.0;
  return -b.mp.mass * impl_->options.gravity.dot(b.com);
}

double World::applied_work(BodyId id) const { return impl_->body(id).work; }
double World::gravity_work(BodyId id) const { return impl_->body(id).gravity_work; }

void World::visit_state(state::StateArchive& a) {
  Impl& im = *impl_;
  a.value("time", im.time);
  a.value("time_compensation", im.time_compensation);
  a.value("steps", im.steps);
  for (std::size_t i = 0; i < im.bodies.size(); ++i) {
    Impl::Body& b = *im.bodies[i];
    state::StateGroup group(a, std::to_string(i));
    a.dense("reaction_force", b.reaction_force);
    a.dense("reaction_torque", b.reaction_torque);
    a.dense("force_accumulated", b.force_acc);
    a.dense("torque_accumulated", b.torque_acc);
    if (b.kind == BodyKind::Kinematic) {
      b.motion.translation_drive.visit_state(a);
      b.motion.rotation_drive.visit_state(a);  // (nothing for ideal drives: older checkpoints stay readable)
    }
    if (b.kind == BodyKind::Kinematic && a.reading()) im.set_kinematic_state(b, time());
    if (b.kind != BodyKind::Dynamic) continue;
    const btTransform& t = b.rb->getCenterOfMassTransform();
    std::array<double, 9> basis;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) basis[static_cast<std::size_t>(3 * r + c)] = t.getBasis()[r][c];
    std::array<double, 3> origin{t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z()};
    const btVector3& lv = b.rb->getLinearVelocity();
    const btVector3& av = b.rb->getAngularVelocity();
    std::array<double, 3> linear{lv.x(), lv.y(), lv.z()}, angular{av.x(), av.y(), av.z()};
    a.dense("bullet_basis", basis);
    a.dense("bullet_origin", origin);
    a.dense("bullet_linear_velocity", linear);
    a.dense("bullet_angular_velocity", angular);
    if (a.reading()) {
      // Velocities first: setCenterOfMassTransform copies them into the interpolation
      // state, and it recomputes the world inverse inertia from the basis, as a step does.
      b.rb->setLinearVelocity(btVector3(linear[0], linear[1], linear[2]));
      b.rb->setAngularVelocity(btVector3(angular[0], angular[1], angular[2]));
      const btMatrix3x3 m(basis[0], basis[1], basis[2], basis[3], basis[4], basis[5], basis[6], basis[7], basis[8]);
      b.rb->setCenterOfMassTransform(btTransform(m, btVector3(origin[0], origin[1], origin[2])));
      im.sync_dynamic_from_bullet(b);
    }
    a.dense("v_com", b.v_com);
    a.dense("omega", b.omega);
    a.dense("angular_momentum", b.momentum);
    a.value("applied_work", b.work);
    a.value("gravity_work", b.gravity_work);
  }
}

EnergyReport World::energy() const {
  EnergyReport e;
  for (int i = 0; i < num_bodies(); ++i) {
    const BodyId id{i};
    if (kind(id) != BodyKind::Dynamic) continue;
    e.kinetic += kinetic_energy(id);
    e.potential += potential_energy(id);
    e.applied_work += applied_work(id);
    e.gravity_work += gravity_work(id);
  }
  return e;
}

}  // namespace cosim::rigid
