#include "coupling/world_rigid_system.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coupling/surface_samples.hpp"

namespace cosim::coupling {

namespace {
Pose convert(const rigid::Pose& p) { return {p.rotation, p.translation}; }
}  // namespace

WorldRigidSystem::WorldRigidSystem(rigid::World& world, WorldRigidSystemOptions options)
    : world_(world), options_(options) {
  if (!(options_.unbounded_extent > 0.0))
    throw std::invalid_argument("WorldRigidSystem: unbounded_extent must be > 0 m");
}

rigid::BodyId WorldRigidSystem::id(std::size_t body) const {
  if (body >= num_bodies())
    throw std::out_of_range("rigid body " + std::to_string(body) + " of " + std::to_string(num_bodies()));
  return rigid::BodyId{static_cast<int>(body)};
}

std::string WorldRigidSystem::body_name(std::size_t body) const {
  return std::string(rigid::shape_name(world_.shape(id(body)))) + "#" + std::to_string(body);
}

RigidMotion WorldRigidSystem::motion(std::size_t body) const {
  switch (world_.kind(id(body))) {
    case rigid::BodyKind::Static: return RigidMotion::Static;
    case rigid::BodyKind::Kinematic: return RigidMotion::Kinematic;
    case rigid::BodyKind::Dynamic: return RigidMotion::Dynamic;
  }
  return RigidMotion::Static;
}

Pose WorldRigidSystem::pose(std::size_t body) const { return convert(world_.pose(id(body))); }

Vec3 WorldRigidSystem::point_velocity(std::size_t body, const Vec3& world_point) const {
  if (held_) return Vec3::Zero();
  return world_.point_velocity(id(body), world_point);
}

Pose WorldRigidSystem::pose_at(std::size_t body, double time) const {
  if (motion(body) == RigidMotion::Dynamic)
    throw std::logic_error("pose_at: body " + body_name(body) + " is dynamic; its future pose is not prescribed");
  return convert(world_.pose_at(id(body), time));
}

SurfacePoint WorldRigidSystem::signed_distance(std::size_t body, const Vec3& world_point) const {
  const rigid::BodyId b = id(body);
  const rigid::Pose& p = world_.pose(b);
  const rigid::SignedDistance d = rigid::signed_distance(world_.shape(b), p.apply_inverse(world_point));
  SurfacePoint out;
  out.distance = d.distance;
  out.normal = p.rotation * d.normal;
  out.closest = p.apply(d.closest);
  return out;
}

double WorldRigidSystem::mass(std::size_t body) const {
  return motion(body) == RigidMotion::Dynamic ? world_.mass(id(body)) : 0.0;
}

bool WorldRigidSystem::sample_surface(std::size_t body, double spacing, const SampleHalf& half,
                                      SurfaceSamples& out) const {
  return sample_shape_surface(world_.shape(id(body)), spacing, half, out);
}

Aabb WorldRigidSystem::world_aabb(std::size_t body) const {
  const rigid::BodyId b = id(body);
  const rigid::Aabb local = rigid::local_aabb(world_.shape(b));
  const double e = options_.unbounded_extent;
  const Vec3 lo = local.min.cwiseMax(Vec3::Constant(-e)), hi = local.max.cwiseMin(Vec3::Constant(e));
  // Arvo's transformed box: centre through the pose, half extents through |R|.
  const rigid::Pose& p = world_.pose(b);
  const Vec3 centre = p.apply(0.5 * (lo + hi));
  const Vec3 half = p.rotation.cwiseAbs() * (0.5 * (hi - lo));
  Aabb out;
  out.lower = centre - half;
  out.upper = centre + half;
  return out;
}

void WorldRigidSystem::add_force_at_point(std::size_t body, const Vec3& force, const Vec3& world_point) {
  if (held_) return;  // held at rest: the hold takes the force
  world_.add_force_at_point(id(body), force, world_point);
}

void WorldRigidSystem::set_kinematics(double time) {
  // The world keeps its own (compensated) clock; the co-simulation's must agree.
  if (std::abs(world_.time() - time) > 1e-9 * std::max(1.0, std::abs(time)))
    throw std::logic_error("WorldRigidSystem: the rigid world is at t = " + std::to_string(world_.time()) +
                           " s, the co-simulation at t = " + std::to_string(time) +
                           " s (step the world only through the co-simulation)");
}

double WorldRigidSystem::mechanical_energy() const { return world_.energy().kinetic; }
double WorldRigidSystem::external_work() const { return world_.energy().gravity_work; }

}  // namespace cosim::coupling
