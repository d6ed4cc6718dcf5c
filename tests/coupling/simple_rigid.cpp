#include "tests/coupling/simple_rigid.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "coupling/surface_samples.hpp"
#include "rigid/shapes.hpp"

namespace cosim::coupling {

const char* to_string(RigidMotion motion) {
  switch (motion) {
    case RigidMotion::Static: return "static";
    case RigidMotion::Kinematic: return "kinematic";
    case RigidMotion::Dynamic: return "dynamic";
  }
  return "?";
}

namespace {

// Signed distances from rigid/shapes (one implementation of each): the sphere as
// an ellipsoid of equal semi-axes, the box directly, and the half-space z <= 0 as
// rigid::Plane (y <= 0) in a frame turned by -90 degrees about x.
Vec3 to_plane_frame(const Vec3& p) { return {p.x(), p.z(), -p.y()}; }    // e_z -> e_y
Vec3 from_plane_frame(const Vec3& q) { return {q.x(), -q.z(), q.y()}; }  // its inverse
SurfacePoint surface_point(const rigid::SignedDistance& d) { return {d.distance, d.normal, d.closest}; }

struct DistanceVisitor {
  const Vec3& p;
  SurfacePoint operator()(const SphereShape& s) const {
    return surface_point(rigid::signed_distance(rigid::Ellipsoid{Vec3::Constant(s.radius)}, p));
  }
  SurfacePoint operator()(const BoxShape& b) const {
    return surface_point(rigid::signed_distance(rigid::Box{b.half_extents}, p));
  }
  SurfacePoint operator()(const PlaneShape&) const {
    const rigid::SignedDistance d = rigid::signed_distance(rigid::Plane{}, to_plane_frame(p));
    return {d.distance, from_plane_frame(d.normal), from_plane_frame(d.closest)};
  }
};

struct AabbVisitor {
  Aabb operator()(const SphereShape& s) const {
    Aabb b;
    b.lower = Vec3::Constant(-s.radius);
    b.upper = Vec3::Constant(s.radius);
    return b;
  }
  Aabb operator()(const BoxShape& s) const {
    Aabb b;
    b.lower = -s.half_extents;
    b.upper = s.half_extents;
    return b;
  }
  Aabb operator()(const PlaneShape& s) const {
    Aabb b;
    b.lower = Vec3(-s.half_extent, -s.half_extent, -s.depth);
    b.upper = Vec3(s.half_extent, s.half_extent, 0.0);
    return b;
  }
};

void validate(const RigidShape& shape) {
  bool ok = true;
  if (const auto* s = std::get_if<SphereShape>(&shape)) ok = s->radius > 0.0;
  if (const auto* b = std::get_if<BoxShape>(&shape)) ok = (b->half_extents.array() > 0.0).all();
  if (const auto* p = std::get_if<PlaneShape>(&shape)) ok = p->half_extent > 0.0 && p->depth > 0.0;
  if (!ok) throw std::invalid_argument("rigid shape: sizes must be > 0");
}

}  // namespace

SurfacePoint shape_signed_distance(const RigidShape& shape, const Vec3& local_point) {
  return std::visit(DistanceVisitor{local_point}, shape);
}

Aabb shape_local_aabb(const RigidShape& shape) { return std::visit(AabbVisitor{}, shape); }

KinematicMotion translating_motion(const Pose& initial, std::function<Vec3(double)> displacement,
                                   std::function<Vec3(double)> velocity) {
  KinematicMotion m;
  m.pose = [initial, displacement](double t) {
    Pose p = initial;
    p.translation += displacement(t);
    return p;
  };
  m.linear_velocity = std::move(velocity);
  return m;
}

KinematicMotion rotating_motion(const Pose& initial, const Vec3& axis, const Vec3& point, double omega,
                                double t_start) {
  const Vec3 a = axis.normalized();
  KinematicMotion m;
  m.pose = [=](double t) {
    const double angle = omega * std::max(0.0, t - t_start);
    const Mat3 R = Eigen::AngleAxisd(angle, a).toRotationMatrix();
    Pose p;
    p.rotation = R * initial.rotation;
    p.translation = R * (initial.translation - point) + point;
    return p;
  };
  // Velocity of the body origin: w x (x_origin - point).
  m.linear_velocity = [=](double t) {
    if (t < t_start) return Vec3(Vec3::Zero());
    const double angle = omega * (t - t_start);
    const Vec3 origin = Eigen::AngleAxisd(angle, a).toRotationMatrix() * (initial.translation - point) + point;
    return Vec3(omega * a.cross(origin - point));
  };
  m.angular_velocity = [=](double t) { return t < t_start ? Vec3(Vec3::Zero()) : Vec3(omega * a); };
  return m;
}

const SimpleRigidSystem::Body& SimpleRigidSystem::at(std::size_t body) const {
  if (body >= bodies_.size())
    throw std::out_of_range("rigid body " + std::to_string(body) + " of " + std::to_string(bodies_.size()));
  return bodies_[body];
}
SimpleRigidSystem::Body& SimpleRigidSystem::at(std::size_t body) {
  return const_cast<Body&>(static_cast<const SimpleRigidSystem&>(*this).at(body));
}

namespace {
// rigid/shapes.hpp's equivalent (the plane in its own frame, see shape_instance).
rigid::Shape exact_shape(const RigidShape& shape) {
  if (const auto* s = std::get_if<SphereShape>(&shape)) return rigid::Ellipsoid{Vec3::Constant(s->radius)};
  if (const auto* b = std::get_if<BoxShape>(&shape)) return rigid::Box{b->half_extents};
  return rigid::Plane{};
}
}  // namespace

std::size_t SimpleRigidSystem::add_static(std::string name, RigidShape shape, const Pose& pose) {
  validate(shape);
  Body b;
  b.name = std::move(name);
  b.shape = shape;
  b.exact = exact_shape(shape);
  b.pose = pose;
  bodies_.push_back(std::move(b));
  return bodies_.size() - 1;
}

std::size_t SimpleRigidSystem::add_kinematic(std::string name, RigidShape shape, KinematicMotion motion) {
  validate(shape);
  if (!motion.pose || !motion.linear_velocity)
    throw std::invalid_argument("kinematic body " + name + ": pose and linear_velocity functions are required");
  Body b;
  b.name = std::move(name);
  b.motion = RigidMotion::Kinematic;
  b.shape = shape;
  b.exact = exact_shape(shape);
  b.kinematic = std::move(motion);
  b.pose = b.kinematic.pose(time_);
  b.velocity = b.kinematic.linear_velocity(time_);
  if (b.kinematic.angular_velocity) b.angular_velocity = b.kinematic.angular_velocity(time_);
  bodies_.push_back(std::move(b));
  return bodies_.size() - 1;
}

std::size_t SimpleRigidSystem::add_dynamic(std::string name, RigidShape shape, const Pose& pose,
                                           const DynamicProperties& properties) {
  validate(shape);
  if (!(properties.mass > 0.0) || !(properties.inertia_diagonal.array() > 0.0).all())
    throw std::invalid_argument("dynamic body " + name + ": mass and inertia must be > 0");
  Body b;
  b.name = std::move(name);
  b.motion = RigidMotion::Dynamic;
  b.shape = shape;
  b.exact = exact_shape(shape);
  b.pose = pose;
  b.mass = properties.mass;
  b.inertia_diagonal = properties.inertia_diagonal;
  b.velocity = properties.velocity;
  b.angular_velocity = properties.angular_velocity;
  bodies_.push_back(std::move(b));
  return bodies_.size() - 1;
}

Vec3 SimpleRigidSystem::point_velocity(std::size_t body, const Vec3& world_point) const {
  const Body& b = at(body);
  return b.velocity + b.angular_velocity.cross(world_point - b.pose.translation);
}

Pose SimpleRigidSystem::pose_at(std::size_t body, double time) const {
  const Body& b = at(body);
  switch (b.motion) {
    case RigidMotion::Static: return b.pose;
    case RigidMotion::Kinematic: return b.kinematic.pose(time);
    case RigidMotion::Dynamic: break;
  }
  throw std::logic_error("pose_at: body " + b.name + " is dynamic; its future pose is not prescribed");
}

SurfacePoint SimpleRigidSystem::signed_distance(std::size_t body, const Vec3& world_point) const {
  const Body& b = at(body);
  SurfacePoint s = shape_signed_distance(b.shape, b.pose.to_local(world_point));
  s.normal = b.pose.rotation * s.normal;
  s.closest = b.pose.to_world(s.closest);
  return s;
}

Aabb SimpleRigidSystem::world_aabb(std::size_t body) const {
  const Body& b = at(body);
  const Aabb local = shape_local_aabb(b.shape);
  // Arvo's transformed box: centre moves with the pose, half extents |R| h.
  const Vec3 centre = b.pose.to_world(0.5 * (local.lower + local.upper));
  const Vec3 half = b.pose.rotation.cwiseAbs() * (0.5 * (local.upper - local.lower));
  Aabb out;
  out.lower = centre - half;
  out.upper = centre + half;
  return out;
}

void SimpleRigidSystem::add_force_at_point(std::size_t body, const Vec3& force, const Vec3& world_point) {
  Body& b = at(body);
  b.force += force;
  b.torque += (world_point - b.pose.translation).cross(force);
}

void SimpleRigidSystem::set_kinematics(double time) {
  time_ = time;
  for (Body& b : bodies_) {
    if (b.motion != RigidMotion::Kinematic) continue;
    b.pose = b.kinematic.pose(time);
    b.velocity = b.kinematic.linear_velocity(time);
    b.angular_velocity = b.kinematic.angular_velocity ? b.kinematic.angular_velocity(time) : Vec3(Vec3::Zero());
  }
}

void SimpleRigidSystem::step(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("SimpleRigidSystem::step: dt must be > 0");
  for (Body& b : bodies_) {
    if (b.motion == RigidMotion::Dynamic) {
      b.velocity += dt * (b.force / b.mass + gravity_);
      b.pose.translation += dt * b.velocity;
      const Mat3& R = b.pose.rotation;
      const Mat3 I = R * b.inertia_diagonal.asDiagonal() * R.transpose();
      b.angular_velocity += dt * I.ldlt().solve(b.torque - b.angular_velocity.cross(I * b.angular_velocity));
      const double angle = b.angular_velocity.norm() * dt;
      if (angle > 0.0)
        b.pose.rotation = Eigen::AngleAxisd(angle, b.angular_velocity.normalized()).toRotationMatrix() * R;
    }
    b.last_force = b.force;
    b.last_torque = b.torque;
    b.force.setZero();
    b.torque.setZero();
  }
  time_ += dt;
}

double SimpleRigidSystem::mechanical_energy() const {
  double e = 0.0;
  for (const Body& b : bodies_) {
    if (b.motion != RigidMotion::Dynamic) continue;
    const Mat3& R = b.pose.rotation;
    const Vec3 w_body = R.transpose() * b.angular_velocity;
    e += 0.5 * b.mass * b.velocity.squaredNorm() + 0.5 * w_body.dot(b.inertia_diagonal.cwiseProduct(w_body));
    e -= b.mass * gravity_.dot(b.pose.translation);
  }
  return e;
}

ShapeInstance SimpleRigidSystem::shape_instance(std::size_t body) const {
  const Body& b = at(body);
  if (!std::holds_alternative<PlaneShape>(b.shape)) return {&b.exact, b.pose};
  // rigid::Plane is y <= 0: its frame turns y onto the half-space's z.
  Mat3 y_to_z;
  y_to_z << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return {&b.exact, {b.pose.rotation * y_to_z, b.pose.translation}};
}

bool SimpleRigidSystem::sample_surface(std::size_t body, double spacing, const SampleHalf& half,
                                       SurfaceSamples& out) const {
  const RigidShape& shape = at(body).shape;
  if (const auto* s = std::get_if<SphereShape>(&shape))
    return sample_shape_surface(rigid::Ellipsoid{Vec3::Constant(s->radius)}, spacing, half, out);
  if (const auto* b = std::get_if<BoxShape>(&shape))
    return sample_shape_surface(rigid::Box{b->half_extents}, spacing, half, out);
  out.points.clear();
  out.areas.clear();
  return false;  // a half-space
}

}  // namespace cosim::coupling
