#include "coupling/convex_contact.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>

#include "coupling/contact_error.hpp"

namespace cosim::coupling {

namespace {

constexpr int kMaxFeature = 16;  // support-feature vertices kept per body
constexpr int kCapSides = 12;    // a cylinder cap as a regular polygon
constexpr int kMaxClip = 48;
// GJK/EPA stop when the distance changes by less than this fraction of the larger
// body's size (FCL's default is 1e-6 absolute).
constexpr double kDistanceTolerance = 1e-8;  // clipped polygon capacity (incident + one per side plane)

// FCL's cylinder has its axis along local z, rigid/shapes.hpp's along y: the FCL frame
// is the shape frame turned by -90 degrees about x (FCL z -> shape y).
Mat3 fcl_cylinder_frame() {
  Mat3 r;
  r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return r;
}

double local_size(const rigid::Shape& shape) {
  if (std::holds_alternative<rigid::Plane>(shape)) return 0.0;
  const rigid::Aabb box = rigid::local_aabb(shape);
  return (box.max - box.min).norm();
}

std::shared_ptr<fcl::CollisionGeometry<double>> make_fcl_geometry(const rigid::Shape& shape) {
  if (const auto* b = std::get_if<rigid::Box>(&shape))
    return std::make_shared<fcl::Box<double>>(2.0 * b->half_extents);  // FCL takes side lengths
  if (const auto* c = std::get_if<rigid::Cylinder>(&shape))
    return std::make_shared<fcl::Cylinder<double>>(c->radius, 2.0 * c->half_height);
  if (const auto* e = std::get_if<rigid::Ellipsoid>(&shape)) {
    const Vec3& s = e->semi_axes;
    if (s.x() == s.y() && s.y() == s.z()) return std::make_shared<fcl::Sphere<double>>(s.x());
    return std::make_shared<fcl::Ellipsoid<double>>(s);
  }
  if (const auto* m = std::get_if<rigid::TriangleMesh>(&shape)) {
    auto vertices = std::make_shared<std::vector<Vec3>>(m->vertices);
    auto faces = std::make_shared<std::vector<int>>();
    faces->reserve(4 * m->triangles.size());
    for (const auto& t : m->triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    return std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(m->triangles.size()), faces);
  }
  return nullptr;  // a plane: by support points
}

fcl::Transform3<double> fcl_transform(const Pose& pose, const rigid::Shape& shape) {
  fcl::Transform3<double> t = fcl::Transform3<double>::Identity();
  t.linear() =
      std::holds_alternative<rigid::Cylinder>(shape) ? Mat3(pose.rotation * fcl_cylinder_frame()) : pose.rotation;
  t.translation() = pose.translation;
  return t;
}

// The vertices of a shape's support feature towards world direction d (unit): see the
// header. Ordered around their centroid when there are three or more.
struct Feature {
  std::array<Vec3, kMaxFeature> p{};
  int count = 0;
  void add(const Vec3& x) {
    if (count < kMaxFeature) p[count++] = x;
  }
};

// Support point of one shape in its local frame (Ericson sec. 3.8): the ellipsoid
// x = A^2 d / |A d|, A = diag(a, b, c).
Vec3 ellipsoid_support(const Vec3& semi_axes, const Vec3& d) {
  const Vec3 ad = semi_axes.cwiseProduct(d);
  return semi_axes.cwiseProduct(ad) / ad.norm();
}

template <class Vertices>
void polytope_feature(const Vertices& vertices, int n, const Pose& pose, const Vec3& dl, double tolerance, Feature& f) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) best = std::max(best, dl.dot(vertices(i)));
  for (int i = 0; i < n; ++i)
    if (dl.dot(vertices(i)) >= best - tolerance) f.add(pose.to_world(vertices(i)));
}

void support_feature(const rigid::Shape& shape, const Pose& pose, double size, const Vec3& d, Feature& f) {
  f.count = 0;
  const Vec3 dl = pose.rotation.transpose() * d;
  const double tolerance = kFeatureSlope * size;
  if (const auto* b = std::get_if<rigid::Box>(&shape)) {
    const Vec3& h = b->half_extents;
    polytope_feature(
        [&](int i) { return Vec3((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z()); }, 8,
        pose, dl, tolerance, f);
  } else if (const auto* m = std::get_if<rigid::TriangleMesh>(&shape)) {
    polytope_feature([&](int i) { return m->vertices[static_cast<std::size_t>(i)]; },
                     static_cast<int>(m->vertices.size()), pose, dl, tolerance, f);
  } else if (const auto* c = std::get_if<rigid::Cylinder>(&shape)) {
    const double radial = std::hypot(dl.x(), dl.z());
    const double y = (dl.y() < 0.0 ? -1.0 : 1.0) * c->half_height;
    const Vec3 u = radial > 0.0 ? Vec3(dl.x() / radial, 0.0, dl.z() / radial) : Vec3::UnitX();
    if (radial <= kFeatureSlope) {  // the cap: a polygon from the rim's support point on
      const double start = std::atan2(u.z(), u.x());
      for (int k = 0; k < kCapSides; ++k) {
        const double angle = start + 2.0 * std::numbers::pi * k / kCapSides;
        f.add(pose.to_world(Vec3(c->radius * std::cos(angle), y, c->radius * std::sin(angle))));
      }
    } else if (std::abs(dl.y()) <= kFeatureSlope) {  // a side line
      f.add(pose.to_world(Vec3(c->radius * u.x(), -c->half_height, c->radius * u.z())));
      f.add(pose.to_world(Vec3(c->radius * u.x(), c->half_height, c->radius * u.z())));
    } else {
      f.add(pose.to_world(Vec3(c->radius * u.x(), y, c->radius * u.z())));
    }
  } else if (const auto* e = std::get_if<rigid::Ellipsoid>(&shape)) {
    f.add(pose.to_world(ellipsoid_support(e->semi_axes, dl)));
  }
  if (f.count < 3) return;
  // Order the polygon around its centroid in the plane normal to d.
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < f.count; ++i) centre += f.p[i];
  centre /= f.count;
  const Vec3 t1 = (std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(d).normalized();
  const Vec3 t2 = d.cross(t1);
  std::sort(f.p.begin(), f.p.begin() + f.count, [&](const Vec3& x, const Vec3& y) {
    return std::atan2((x - centre).dot(t2), (x - centre).dot(t1)) <
           std::atan2((y - centre).dot(t2), (y - centre).dot(t1));
  });
}

// Unit normal of an ordered polygon by Newell's method, turned to point along d; zero
// when it is degenerate (collinear points).
Vec3 polygon_normal(const Feature& f, const Vec3& d) {
  Vec3 n = Vec3::Zero();
  for (int i = 0; i < f.count; ++i) n += f.p[i].cross(f.p[(i + 1) % f.count]);
  const double norm = n.norm();
  if (!(norm > 0.0)) return Vec3::Zero();
  n /= norm;
  return n.dot(d) < 0.0 ? Vec3(-n) : n;
}

// Sutherland-Hodgman (Ericson sec. 8.3.4): keeps the part of `in` (a closed polygon, or
// an open polyline of two points) on the side s . (x - q) >= 0.
int clip(const Vec3* in, int n, bool closed, const Vec3& s, const Vec3& q, Vec3* out) {
  int m = 0;
  auto side = [&](const Vec3& x) { return s.dot(x - q); };
  if (!closed) {
    const double d0 = side(in[0]), d1 = side(in[1]);
    if (d0 < 0.0 && d1 < 0.0) return 0;
    Vec3 p0 = in[0], p1 = in[1];
    if (d0 < 0.0) p0 = in[0] + (d0 / (d0 - d1)) * (in[1] - in[0]);
    if (d1 < 0.0) p1 = in[0] + (d0 / (d0 - d1)) * (in[1] - in[0]);
    out[0] = p0;
    out[1] = p1;
    return 2;
  }
  for (int i = 0; i < n && m < kMaxClip; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % n];
    const double da = side(a), db = side(b);
    if (da >= 0.0) out[m++] = a;
    if ((da >= 0.0) != (db >= 0.0) && m < kMaxClip) out[m++] = a + (da / (da - db)) * (b - a);
  }
  return m;
}

void add_point(ContactManifold& out, const Vec3& point, double gap) {
  if (out.count >= ContactManifold::kMaxPoints) return;
  out.points[out.count] = point;
  out.gaps[out.count] = gap;
  ++out.count;
}

// The incident feature clipped against the reference polygon `ref` (outward normal
// n_ref, towards the incident body): the points below its plane (see the header).
void clip_against_reference(const Feature& ref, const Vec3& n_ref, const Feature& incident, double thickness,
                            ContactManifold& out) {
  std::array<Vec3, kMaxClip> buffer_a, buffer_b;
  int n = std::min(incident.count, kMaxClip);
  std::copy(incident.p.begin(), incident.p.begin() + n, buffer_a.begin());
  const bool closed = incident.count >= 3;
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < ref.count; ++i) centre += ref.p[i];
  centre /= ref.count;
  Vec3* in = buffer_a.data();
  Vec3* result = buffer_b.data();
  for (int i = 0; i < ref.count && n > 0; ++i) {
    const Vec3& a = ref.p[i];
    const Vec3& b = ref.p[(i + 1) % ref.count];
    Vec3 s = n_ref.cross(b - a);
    if (s.dot(centre - a) < 0.0) s = -s;  // inward side normal
    n = clip(in, n, closed, s, a, result);
    std::swap(in, result);
  }
  for (int i = 0; i < n; ++i) {
    const double height = n_ref.dot(in[i] - ref.p[0]);
    const double gap = height - thickness;
    if (gap < 0.0) add_point(out, in[i] - 0.5 * height * n_ref, gap);
  }
}

}  // namespace

bool is_convex(const rigid::Shape& shape) {
  const auto* m = std::get_if<rigid::TriangleMesh>(&shape);
  if (!m) return true;
  if (!m->closed || m->triangles.empty()) return false;
  const double tolerance = 1e-9 * local_size(shape);
  for (const auto& t : m->triangles) {
    const Vec3& a = m->vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n =
        (m->vertices[static_cast<std::size_t>(t[1])] - a).cross(m->vertices[static_cast<std::size_t>(t[2])] - a);
    const double norm = n.norm();
    if (!(norm > 0.0)) return false;
    for (const Vec3& v : m->vertices)
      if (n.dot(v - a) / norm > tolerance) return false;
  }
  return true;
}

ConvexPairQuery::ConvexPairQuery(const rigid::Shape& a, const rigid::Shape& b)
    : a_(&a), b_(&b), size_a_(local_size(a)), size_b_(local_size(b)) {
  for (const rigid::Shape* s : {a_, b_})
    if (!is_convex(*s))
      throw InvalidContactParameter("rigid_method", std::string("narrow_phase needs convex shapes; the ") +
                                                        rigid::shape_name(*s) + " is not (use sampled)");
  if (std::holds_alternative<rigid::Plane>(a) && std::holds_alternative<rigid::Plane>(b))
    throw InvalidContactParameter("rigid_method", "narrow_phase cannot put two planes in contact");
  fcl_a_ = make_fcl_geometry(a);
  fcl_b_ = make_fcl_geometry(b);
}

ConvexPairQuery::~ConvexPairQuery() = default;

void ConvexPairQuery::deepest_point(const Pose& pose_a, const Pose& pose_b, ContactManifold& out) const {
  // A plane (normal n_p = R e_y through its origin): the other body's support point.
  auto against_plane = [](const rigid::Shape& body, const Pose& body_pose, const Pose& plane, Vec3& body_point,
                          Vec3& plane_point) {
    const Vec3 n = plane.rotation.col(1);
    Feature f;
    const Vec3 dl = body_pose.rotation.transpose() * (-n);
    if (const auto* e = std::get_if<rigid::Ellipsoid>(&body)) {
      body_point = body_pose.to_world(ellipsoid_support(e->semi_axes, dl));
    } else {
      support_feature(body, body_pose, 0.0, -n, f);  // zero tolerance: the support point(s)
      body_point = f.p[0];
      for (int i = 1; i < f.count; ++i)
        if (n.dot(f.p[i]) < n.dot(body_point)) body_point = f.p[i];
    }
    const double distance = n.dot(body_point - plane.translation);
    plane_point = body_point - distance * n;
    return distance;
  };
  if (std::holds_alternative<rigid::Plane>(*b_)) {
    out.distance = against_plane(*a_, pose_a, pose_b, out.witness_a, out.witness_b);
    out.normal = pose_b.rotation.col(1);
    return;
  }
  if (std::holds_alternative<rigid::Plane>(*a_)) {
    out.distance = against_plane(*b_, pose_b, pose_a, out.witness_b, out.witness_a);
    out.normal = -pose_a.rotation.col(1);
    return;
  }
  const fcl::Transform3<double> ta = fcl_transform(pose_a, *a_), tb = fcl_transform(pose_b, *b_);
  const double size = std::max(size_a_, size_b_);
  try {
    fcl::DistanceRequest<double> request(true, true);
    request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResult<double> result;
    fcl::distance(fcl_a_.get(), ta, fcl_b_.get(), tb, request, result);
    const Vec3 wa = result.nearest_points[0], wb = result.nearest_points[1];
    const Vec3 diff = wa - wb;
    const double length = diff.norm();
    if (length > 1e-12 * size && std::isfinite(result.min_distance)) {
      out.distance = result.min_distance;
      out.witness_a = wa;
      out.witness_b = wb;
      out.normal = result.min_distance >= 0.0 ? Vec3(diff / length) : Vec3(-diff / length);
      return;
    }
  } catch (const std::exception&) {
    // FCL's EPA throws on degenerate simplices (touching shapes): MPR below.
  }
  fcl::CollisionRequest<double> request(1, true);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResult<double> result;
  fcl::collide(fcl_a_.get(), ta, fcl_b_.get(), tb, request, result);
  if (result.numContacts() > 0) {
    const fcl::Contact<double>& c = result.getContact(0);
    out.distance = -c.penetration_depth;
    out.normal = -c.normal.normalized();  // FCL's normal points from a (o1) to b (o2)
    out.witness_a = c.pos;
    out.witness_b = c.pos;
  } else {
    // Touching within FCL's tolerance: separated by zero along the centre line.
    out.distance = 0.0;
    const Vec3 line = pose_a.translation - pose_b.translation;
    out.normal = line.norm() > 0.0 ? Vec3(line.normalized()) : Vec3::UnitY();
    out.witness_a = out.witness_b = 0.5 * (pose_a.translation + pose_b.translation);
  }
}

bool ConvexPairQuery::manifold(const Pose& pose_a, const Pose& pose_b, double thickness, ContactManifold& out) const {
  out.count = 0;
  out.reference_on_a = false;
  deepest_point(pose_a, pose_b, out);
  if (!(out.distance < thickness)) return false;
  const Vec3 n = out.normal;
  Feature fa, fb;
  if (std::holds_alternative<rigid::Plane>(*b_) || std::holds_alternative<rigid::Plane>(*a_)) {
    // The plane is the reference face; every incident feature point below it counts.
    const bool plane_b = std::holds_alternative<rigid::Plane>(*b_);
    const Pose& plane = plane_b ? pose_b : pose_a;
    const Vec3 n_plane = plane.rotation.col(1);
    Feature& f = plane_b ? fa : fb;
    support_feature(plane_b ? *a_ : *b_, plane_b ? pose_a : pose_b, plane_b ? size_a_ : size_b_, -n_plane, f);
    if (f.count == 1) f.p[0] = plane_b ? out.witness_a : out.witness_b;
    out.reference_on_a = !plane_b;
    for (int i = 0; i < f.count; ++i) {
      const double height = n_plane.dot(f.p[i] - plane.translation);
      if (height - thickness < 0.0) add_point(out, f.p[i] - 0.5 * height * n_plane, height - thickness);
    }
  } else {
    support_feature(*a_, pose_a, size_a_, -n, fa);
    support_feature(*b_, pose_b, size_b_, n, fb);
    const Vec3 na = fa.count >= 3 ? polygon_normal(fa, -n) : Vec3(Vec3::Zero());
    const Vec3 nb = fb.count >= 3 ? polygon_normal(fb, n) : Vec3(Vec3::Zero());
    const bool face_a = na.squaredNorm() > 0.0 && fb.count >= 2;
    const bool face_b = nb.squaredNorm() > 0.0 && fa.count >= 2;
    if (face_b && (!face_a || nb.dot(n) >= na.dot(-n))) {
      clip_against_reference(fb, nb, fa, thickness, out);
      if (out.count > 0) out.normal = nb;
    } else if (face_a) {
      clip_against_reference(fa, na, fb, thickness, out);
      if (out.count > 0) {
        out.normal = -na;
        out.reference_on_a = true;
      }
    }
  }
  if (out.count == 0) add_point(out, 0.5 * (out.witness_a + out.witness_b), out.distance - thickness);
  return out.gaps[0] < 0.0;
}

}  // namespace cosim::coupling
