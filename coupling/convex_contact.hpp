#pragma once
// Rigid-rigid contact of two convex shapes through FCL's narrow phase, with a contact
// manifold: the alternative to the sampled Winkler springs of coupling/contact.hpp
// (rigid_method narrow_phase).
//
// Deepest point. Convex pairs (box, cylinder, ellipsoid, convex mesh): fcl::distance
// with signed distance and nearest points, GJK/EPA by the libccd solver
// (GST_LIBCCD; G. van den Bergen, "Collision Detection in Interactive 3D
// Environments", 2004, ch. 4 GJK and 4.3.8 EPA). It gives the signed distance d (< 0
// penetrating), the witness points w_a on a and w_b on b, and the normal
//   n = (w_a - w_b) / |w_a - w_b| when separated, (w_b - w_a) / |.| when penetrating,
// the outward normal of the master b at the contact, towards a. FCL's tolerance (1e-6 m)
// is kept: tighter ones trip an assertion in FCL 0.7's EPA (ComputeVisiblePatch) on an
// ellipsoid against a box. EPA's polytope converges slowly on curved surfaces: two
// spheres of 0.3 and 0.5 m come out within 6e-6 m in distance, 1e-4 m in the witnesses
// and 1.4e-3 rad in the normal; a face of a box or plane is exact. A pair FCL's EPA
// cannot resolve (touching, degenerate simplex) falls back to fcl::collide with a
// contact request (libccd MPR) for depth, normal and point. Planes (infinite,
// rigid/shapes.hpp: y = 0, solid below) go by support points, exactly: with the plane's
// normal n_p and a point p_0 on it, the other body's support point s(-n_p) gives
// d = n_p . (s - p_0).
//
// Manifold (face contact must not rock on one point). The support feature of each body
// towards the other is collected: the vertices within kFeatureSlope x size of the
// support plane (box, convex mesh), a cylinder's cap (a 12-gon starting at the support
// point, so that the deepest rim point is exact), side segment or rim point, and an
// ellipsoid's single support point (Ericson, "Real-Time Collision Detection", 2005,
// sec. 3.8 support mapping; D. Gregorius, "Robust Contact Creation for Physics
// Simulations", GDC 2015: reference and incident face, clipping). If one feature is a
// polygon (>= 3 points) and the other at least a segment, the better-aligned polygon
// (the larger n . n_face) is the reference face: the incident feature is clipped
// against the reference face's side planes (Sutherland-Hodgman; Ericson sec. 8.3.4) and
// every clipped point p below the reference plane is a manifold point,
//   g_i = n_ref . (p - r_0) - t   (< 0, t the pair's contact thickness),
// placed midway between p and its projection on the reference plane. A plane is always
// the reference face and clips nothing. Otherwise (point features, edge on edge) the
// manifold is the single deepest point, g = d - t at the witnesses' midpoint.
#include <array>
#include <memory>

#include "coupling/rigid_interface.hpp"
#include "rigid/shapes.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace cosim::coupling {

// Vertices within kFeatureSlope x (body size) of the support plane belong to the
// support feature (about 3 degrees of tilt of a face across the body).
constexpr double kFeatureSlope = 0.05;

// True for the shapes the narrow phase takes: plane, box, cylinder, ellipsoid and a
// closed triangle mesh that is convex (every vertex behind every triangle's plane
// within 1e-9 of its size).
bool is_convex(const rigid::Shape& shape);

// Up to kMaxPoints contact points of one pair; normal = the master's (b's) outward
// normal, towards a; force on a = N normal.
struct ContactManifold {
  static constexpr int kMaxPoints = 24;
  Vec3 normal = Vec3::UnitY();
  std::array<Vec3, kMaxPoints> points{};
  std::array<double, kMaxPoints> gaps{};  // g_i < 0 (m)
  int count = 0;
  // Deepest-point query: signed distance (m, < 0 penetrating) and witness points.
  double distance = 0.0;
  Vec3 witness_a = Vec3::Zero(), witness_b = Vec3::Zero();
  bool reference_on_a = false;  // the clipping reference face is a's (else b's, or none)
};

// The FCL geometries of one pair, built once (InvalidContactParameter "rigid_method"
// for a shape is_convex rejects or two planes).
class ConvexPairQuery {
 public:
  ConvexPairQuery(const rigid::Shape& a, const rigid::Shape& b);
  ~ConvexPairQuery();
  ConvexPairQuery(const ConvexPairQuery&) = delete;
  ConvexPairQuery& operator=(const ConvexPairQuery&) = delete;

  // Signed distance, normal and witness points of the pair at the given world poses of
  // the shapes' frames (the manifold is not built).
  void deepest_point(const Pose& pose_a, const Pose& pose_b, ContactManifold& out) const;
  // The manifold of the pair within contact thickness t (m, >= 0); false (count 0)
  // when the bodies are farther apart than t.
  bool manifold(const Pose& pose_a, const Pose& pose_b, double thickness, ContactManifold& out) const;

 private:
  const rigid::Shape* a_;
  const rigid::Shape* b_;
  std::shared_ptr<fcl::CollisionGeometry<double>> fcl_a_, fcl_b_;
  double size_a_, size_b_;  // diameters of the local boxes (a plane: 0)
};

}  // namespace cosim::coupling
