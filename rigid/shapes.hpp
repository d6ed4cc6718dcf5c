#pragma once
// Plain-data rigid shapes in their local frame, with the exact geometry queries the
// contact layer needs per contact node per step: local AABB, volume, mass properties
// and the signed distance of a point (negative inside) with the outward unit normal
// and the closest surface point. All queries are allocation-free; box, cylinder and
// plane are inline here, ellipsoid and triangle mesh in shapes.cpp.
//
//   Box          half extents (hx, hy, hz), centred on the origin.
//   Cylinder     radius r and half height h, axis = local y, centred on the origin.
//   Plane        the plane y = 0 with outward normal +y (solid below), infinite.
//   Ellipsoid    semi-axes (a, b, c) along local x, y, z, centred on the origin.
//   TriangleMesh vertices and triangles (counter-clockwise seen from outside, i.e.
//                right-handed normals point outward); `closed` says whether it bounds
//                a solid (then it has a volume and an inside) or is an open surface.
//
// Degenerate points (on a symmetry axis or plane where several closest points tie)
// get a deterministic choice; the distance is exact either way.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <variant>
#include <vector>

namespace cosim::rigid {

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

// Mass, centre of mass and inertia tensor about the centre, in the shape's local axes.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct SignedDistance {
  double distance = 0.0;                              // < 0 inside, > 0 outside
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // outward unit normal at `closest`
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // closest point on the surface
};

struct Box {
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.5);
};

struct Cylinder {
  double radius = 0.5;
  double half_height = 0.5;
};

struct Plane {};

struct Ellipsoid {
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Constant(0.5);
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  bool closed = true;
};

using Shape = std::variant<Box, Cylinder, Plane, Ellipsoid, TriangleMesh>;

const char* shape_name(const Shape& shape);

// Throws InvalidParameter ("box.half_extents", "cylinder.radius", "mesh.triangles[3]",
// ...) for non-positive sizes, out-of-range indices or zero-area triangles.
void validate(const Shape& shape);

// ---------------------------------------------------------------------------------
// Local AABB (the plane's is unbounded: y <= 0, x and z infinite).
Aabb local_aabb(const Box& s);
Aabb local_aabb(const Cylinder& s);
Aabb local_aabb(const Plane& s);
Aabb local_aabb(const Ellipsoid& s);
Aabb local_aabb(const TriangleMesh& s);
Aabb local_aabb(const Shape& s);

// Volume: box 8 hx hy hz; cylinder 2 pi r^2 h; ellipsoid 4/3 pi a b c; plane infinite;
// closed mesh by the divergence theorem; an open mesh throws.
double volume(const Box& s);
double volume(const Cylinder& s);
double volume(const Plane& s);
double volume(const Ellipsoid& s);
double volume(const TriangleMesh& s);
double volume(const Shape& s);

// Mass properties of the solid of uniform `density` (kg/m^3). A plane (infinite) and an
// open mesh throw InvalidParameter.
//   box (full sides X = 2hx, ...):  Ixx = m (Y^2 + Z^2)/12            (solid cuboid)
//   cylinder (axis y, H = 2h):      Iyy = m r^2/2, Ixx = Izz = m (3 r^2 + H^2)/12
//   ellipsoid:                      Ixx = m (b^2 + c^2)/5, Iyy = m (a^2 + c^2)/5, ...
//   mesh: Eberly, "Polyhedral Mass Properties (Revisited)", Geometric Tools 2002, the
//         divergence-theorem form of Mirtich, "Fast and accurate computation of
//         polyhedral mass properties", J. Graphics Tools 1(2), 1996.
MassProperties mass_properties(const Box& s, double density);
MassProperties mass_properties(const Cylinder& s, double density);
MassProperties mass_properties(const Plane& s, double density);
MassProperties mass_properties(const Ellipsoid& s, double density);
MassProperties mass_properties(const TriangleMesh& s, double density);
MassProperties mass_properties(const Shape& s, double density);
// The same with the total mass given (density = mass / volume).
MassProperties mass_properties_for_mass(const Shape& s, double mass);

// Signed distance of a point given in the shape's local frame.
inline SignedDistance signed_distance(const Box& s, const Eigen::Vector3d& p);
inline SignedDistance signed_distance(const Cylinder& s, const Eigen::Vector3d& p);
inline SignedDistance signed_distance(const Plane& s, const Eigen::Vector3d& p);
// Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid",
// Geometric Tools 2013 (robust bisection on the Lagrange-multiplier root, including
// the points on the coordinate planes and axes where the closest point leaves the
// plane); exact to rounding.
SignedDistance signed_distance(const Ellipsoid& s, const Eigen::Vector3d& p);
// Closest point on each triangle (Ericson, "Real-Time Collision Detection", 2005,
// sec. 5.1.5), brute force over the triangles. Sign: closed meshes by the generalized
// winding number (Jacobson, Kavan, Sorkine-Hornung, SIGGRAPH 2013) with solid angles
// from Van Oosterom & Strackee, IEEE Trans. Biomed. Eng. 30(2), 1983 (inside when
// w > 1/2); open meshes by the side of the closest triangle (positive on the side its
// right-handed normal points to). Normal: the direction between the point and its
// closest point (the distance gradient), or the triangle normal when they coincide.
SignedDistance signed_distance(const TriangleMesh& s, const Eigen::Vector3d& p);
SignedDistance signed_distance(const Shape& s, const Eigen::Vector3d& p);

// Generalized winding number of a closed mesh about p (1 inside, 0 outside).
double winding_number(const TriangleMesh& s, const Eigen::Vector3d& p);

// ---------------------------------------------------------------------------------
// Inline exact queries.

inline SignedDistance signed_distance(const Box& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d& h = s.half_extents;
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  SignedDistance r;
  if (q.maxCoeff() > 0.0) {
    // Outside: the closest point is the clamp of p onto the box.
    r.closest = p.cwiseMax(-h).cwiseMin(h);
    const Eigen::Vector3d d = p - r.closest;
    r.distance = d.norm();
    r.normal = d / r.distance;
    return r;
  }
  // Inside or on the surface: the nearest face is the one with the largest q_i
  // (first on ties); distance = max_i q_i <= 0.
  int k = 0;
  if (q[1] > q[k]) k = 1;
  if (q[2] > q[k]) k = 2;
  const double sign = p[k] < 0.0 ? -1.0 : 1.0;
  r.distance = q[k];
  r.closest = p;
  r.closest[k] = sign * h[k];
  r.normal = Eigen::Vector3d::Zero();
  r.normal[k] = sign;
  return r;
}

inline SignedDistance signed_distance(const Cylinder& s, const Eigen::Vector3d& p) {
  // Reduce to the half plane (rho, y), rho = sqrt(x^2 + z^2).
  const double rho = std::hypot(p.x(), p.z());
  const double qr = rho - s.radius;
  const double qy = std::abs(p.y()) - s.half_height;
  const double ysign = p.y() < 0.0 ? -1.0 : 1.0;
  SignedDistance r;
  if (qr > 0.0 || qy > 0.0) {
    // Outside: clamp rho to [0, r] and y to [-h, h].
    const double scale = qr > 0.0 ? s.radius / rho : 1.0;
    r.closest = Eigen::Vector3d(p.x() * scale, std::clamp(p.y(), -s.half_height, s.half_height), p.z() * scale);
    const Eigen::Vector3d d = p - r.closest;
    r.distance = d.norm();
    r.normal = d / r.distance;
    return r;
  }
  if (qr >= qy) {
    // Inside, side wall nearest (or tied): radial normal; on the axis pick +x.
    const Eigen::Vector3d radial =
        rho > 0.0 ? Eigen::Vector3d(p.x() / rho, 0.0, p.z() / rho) : Eigen::Vector3d::UnitX();
    r.distance = qr;
    r.normal = radial;
    r.closest = Eigen::Vector3d(radial.x() * s.radius, p.y(), radial.z() * s.radius);
    return r;
  }
  // Inside, a cap nearest.
  r.distance = qy;
  r.normal = Eigen::Vector3d(0.0, ysign, 0.0);
  r.closest = Eigen::Vector3d(p.x(), ysign * s.half_height, p.z());
  return r;
}

inline SignedDistance signed_distance(const Plane&, const Eigen::Vector3d& p) {
  SignedDistance r;
  r.distance = p.y();
  r.normal = Eigen::Vector3d::UnitY();
  r.closest = Eigen::Vector3d(p.x(), 0.0, p.z());
  return r;
}

}  // namespace cosim::rigid
