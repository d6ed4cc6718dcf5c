#include "rigid/shapes.hpp"

#include <cmath>
#include <string>

#include "rigid/error.hpp"

namespace cosim::rigid {

namespace {

constexpr double kPi = 3.14159265358979323846;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// ---- Eberly 2013, "Distance from a Point to an Ellipse, an Ellipsoid, or a
// Hyperellipsoid". With e_0 >= ... >= e_{n-1}, z_i = y_i / e_i, r_i = (e_i/e_{n-1})^2,
// the closest point is x_i = r_i y_i / (s + r_i) where s is the root of
// F(s) = sum_i (r_i z_i / (s + r_i))^2 - 1 in [z_{n-1} - 1, |r z| - 1] (upper end 0 when
// the point is inside). We solve for u = s + 1 instead, with d_i = r_i - 1 formed as
// (e_i - e_{n-1})(e_i + e_{n-1}) / e_{n-1}^2: for points close to an axis u is tiny and
// s = u - 1 would lose its relative precision (Eberly's s-form then leaves the
// "closest point" up to 1e-8 off the surface for a point 1e-9 off the major axis),
// while u is found to full relative precision. The root is bracketed by
// [z_{n-1}, |r z|] (or [z_{n-1}, 1] inside) and found by Newton's method safeguarded
// by bisection (Press et al., Numerical Recipes, 3rd ed. 2007, sec. 9.4 "rtsafe"):
// G(u) is decreasing and convex on the bracket, so this converges in a handful of
// steps instead of Eberly's ~60 plain bisections.
// Bound on the root iterations: enough for plain bisection down to the smallest
// subnormal spacing (digits - min_exponent = 1074, Eberly's maxIterations); Newton
// steps make the usual count 5 to 30.
constexpr int kMaxRootIterations = std::numeric_limits<double>::digits - std::numeric_limits<double>::min_exponent + 8;

template <int M>
double ellipsoid_root(const double (&n)[M], const double (&d)[M], double z_last, double g) {
  const auto eval = [&](double u, double& f, double& df) {
    const double q = z_last / u;
    f = q * q - 1.0;
    df = -2.0 * q * q / u;
    for (int i = 0; i < M; ++i) {
      const double w = 1.0 / (u + d[i]);
      const double t = n[i] * w;
      f += t * t;
      df -= 2.0 * t * t * w;
    }
  };
  double lo = z_last, hi;
  if (g < 0.0) {
    hi = 1.0;
  } else {
    double m = z_last;
    for (int i = 0; i < M; ++i) m = std::max(m, std::abs(n[i]));
    double sum = (z_last / m) * (z_last / m);
    for (int i = 0; i < M; ++i) sum += (n[i] / m) * (n[i] / m);
    hi = m * std::sqrt(sum);
  }
  double u = 0.5 * (lo + hi), dx_old = hi - lo, dx = dx_old, f, df;
  eval(u, f, df);
  for (int it = 0; it < kMaxRootIterations; ++it) {
    if (f == 0.0) break;
    if (f > 0.0) {
      lo = u;
    } else {
      hi = u;
    }
    const bool newton_outside = ((u - hi) * df - f) * ((u - lo) * df - f) > 0.0;
    const bool newton_slow = std::abs(2.0 * f) > std::abs(dx_old * df);
    dx_old = dx;
    if (newton_outside || newton_slow) {
      dx = 0.5 * (hi - lo);
      const double next = lo + dx;
      if (next == lo || next == hi) break;  // bracket down to adjacent doubles
      u = next;
    } else {
      dx = f / df;
      const double next = u - dx;
      if (next == u) break;
      u = next;
    }
    if (std::abs(dx) <= 2.0 * std::numeric_limits<double>::epsilon() * u) break;
    eval(u, f, df);
  }
  return u;
}

// (e_i^2 - e_j^2) / e_j^2 without cancellation.
double ratio_minus_one(double ei, double ej) { return (ei - ej) * (ei + ej) / (ej * ej); }

// Closest point (x0, x1) on the ellipse with e0 >= e1 > 0 to (y0, y1), y0, y1 >= 0.
void closest_point_ellipse(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0.0) {
        const double r0 = (e0 / e1) * (e0 / e1);
        const double n[1] = {r0 * z0}, d[1] = {ratio_minus_one(e0, e1)};
        const double u = ellipsoid_root(n, d, z1, g);
        x0 = r0 * y0 / (u + d[0]);
        x1 = y1 / u;
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {  // y0 == 0: the minor-axis vertex
      x0 = 0.0;
      x1 = e1;
    }
  } else {  // y1 == 0
    const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
    if (numer0 < denom0) {
      // Inside, near the centre on the major axis: the closest point leaves the axis.
      const double xde0 = numer0 / denom0;
      x0 = e0 * xde0;
      x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
    } else {
      x0 = e0;
      x1 = 0.0;
    }
  }
}

// Closest point on the ellipsoid with e0 >= e1 >= e2 > 0 to y (all y_i >= 0).
void closest_point_ellipsoid(const double e[3], const double y[3], double x[3]) {
  if (y[2] > 0.0) {
    if (y[1] > 0.0) {
      if (y[0] > 0.0) {
        const double z0 = y[0] / e[0], z1 = y[1] / e[1], z2 = y[2] / e[2];
        const double g = z0 * z0 + z1 * z1 + z2 * z2 - 1.0;
        if (g != 0.0) {
          const double r0 = (e[0] / e[2]) * (e[0] / e[2]);
          const double r1 = (e[1] / e[2]) * (e[1] / e[2]);
          const double n[2] = {r0 * z0, r1 * z1};
          const double d[2] = {ratio_minus_one(e[0], e[2]), ratio_minus_one(e[1], e[2])};
          const double u = ellipsoid_root(n, d, z2, g);
          x[0] = r0 * y[0] / (u + d[0]);
          x[1] = r1 * y[1] / (u + d[1]);
          x[2] = y[2] / u;
        } else {
          x[0] = y[0];
          x[1] = y[1];
          x[2] = y[2];
        }
      } else {  // y0 == 0
        x[0] = 0.0;
        closest_point_ellipse(e[1], e[2], y[1], y[2], x[1], x[2]);
      }
    } else {  // y1 == 0
      x[1] = 0.0;
      if (y[0] > 0.0) {
        closest_point_ellipse(e[0], e[2], y[0], y[2], x[0], x[2]);
      } else {  // on the minor axis: its vertex
        x[0] = 0.0;
        x[2] = e[2];
      }
    }
  } else {  // y2 == 0
    const double denom0 = e[0] * e[0] - e[2] * e[2];
    const double denom1 = e[1] * e[1] - e[2] * e[2];
    const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
    if (numer0 < denom0 && numer1 < denom1) {
      // Inside near the plane of the two largest axes: the closest point may leave it.
      const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
      const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
      if (discr > 0.0) {
        x[0] = e[0] * xde0;
        x[1] = e[1] * xde1;
        x[2] = e[2] * std::sqrt(discr);
        return;
      }
    }
    x[2] = 0.0;
    closest_point_ellipse(e[0], e[1], y[0], y[1], x[0], x[1]);
  }
}

// ---- Ericson 2005, sec. 5.1.5: closest point on triangle abc to p. `face` is true
// when it lies in the triangle's interior region.
Eigen::Vector3d closest_point_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c, bool& face) {
  face = false;
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  face = true;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

const char* shape_name(const Shape& shape) {
  return std::visit(Overloaded{[](const Box&) { return "box"; }, [](const Cylinder&) { return "cylinder"; },
                               [](const Plane&) { return "plane"; }, [](const Ellipsoid&) { return "ellipsoid"; },
                               [](const TriangleMesh&) { return "mesh"; }},
                    shape);
}

void validate(const Shape& shape) {
  std::visit(Overloaded{[](const Box& s) {
                          if (!(positive_finite(s.half_extents.x()) && positive_finite(s.half_extents.y()) &&
                                positive_finite(s.half_extents.z()))) {
                            throw InvalidParameter("box.half_extents", "must be finite and > 0");
                          }
                        },
                        [](const Cylinder& s) {
                          if (!positive_finite(s.radius)) {
                            throw InvalidParameter("cylinder.radius", "must be finite and > 0");
                          }
                          if (!positive_finite(s.half_height)) {
                            throw InvalidParameter("cylinder.half_height", "must be finite and > 0");
                          }
                        },
                        [](const Plane&) {},
                        [](const Ellipsoid& s) {
                          if (!(positive_finite(s.semi_axes.x()) && positive_finite(s.semi_axes.y()) &&
                                positive_finite(s.semi_axes.z()))) {
                            throw InvalidParameter("ellipsoid.semi_axes", "must be finite and > 0");
                          }
                        },
                        [](const TriangleMesh& s) {
                          if (s.vertices.empty()) throw InvalidParameter("mesh.vertices", "empty");
                          if (s.triangles.empty()) throw InvalidParameter("mesh.triangles", "empty");
                          for (std::size_t i = 0; i < s.vertices.size(); ++i) {
                            if (!s.vertices[i].allFinite()) {
                              throw InvalidParameter("mesh.vertices[" + std::to_string(i) + "]", "must be finite");
                            }
                          }
                          const int n = static_cast<int>(s.vertices.size());
                          for (std::size_t i = 0; i < s.triangles.size(); ++i) {
                            const auto& t = s.triangles[i];
                            const std::string name = "mesh.triangles[" + std::to_string(i) + "]";
                            for (int v : t) {
                              if (v < 0 || v >= n) {
                                throw InvalidParameter(name, "vertex index " + std::to_string(v) + " outside [0, " +
                                                                 std::to_string(n) + ")");
                              }
                            }
                            const Eigen::Vector3d cr =
                                (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
                            if (!(cr.squaredNorm() > 0.0)) throw InvalidParameter(name, "zero area");
                          }
                        }},
             shape);
}

// ---- AABB -------------------------------------------------------------------------
Aabb local_aabb(const Box& s) { return {-s.half_extents, s.half_extents}; }
Aabb local_aabb(const Cylinder& s) {
  const Eigen::Vector3d h(s.radius, s.half_height, s.radius);
  return {-h, h};
}
Aabb local_aabb(const Plane&) {
  const double inf = std::numeric_limits<double>::infinity();
  return {Eigen::Vector3d(-inf, -inf, -inf), Eigen::Vector3d(inf, 0.0, inf)};
}
Aabb local_aabb(const Ellipsoid& s) { return {-s.semi_axes, s.semi_axes}; }
Aabb local_aabb(const TriangleMesh& s) {
  Aabb box;
  if (s.vertices.empty()) return box;
  box.min = box.max = s.vertices.front();
  for (const Eigen::Vector3d& v : s.vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}
Aabb local_aabb(const Shape& s) {
  return std::visit([](const auto& x) { return local_aabb(x); }, s);
}

// ---- Mass properties --------------------------------------------------------------
MassProperties mass_properties(const Box& s, double density) {
  // Solid cuboid with sides X, Y, Z: Ixx = m (Y^2 + Z^2) / 12 = m (hy^2 + hz^2) / 3.
  const Eigen::Vector3d& h = s.half_extents;
  MassProperties mp;
  mp.mass = density * volume(s);
  mp.inertia.diagonal() << mp.mass * (h.y() * h.y() + h.z() * h.z()) / 3.0,
      mp.mass * (h.x() * h.x() + h.z() * h.z()) / 3.0, mp.mass * (h.x() * h.x() + h.y() * h.y()) / 3.0;
  return mp;
}

MassProperties mass_properties(const Cylinder& s, double density) {
  // Solid cylinder, axis y, height H = 2h: Iyy = m r^2 / 2, Ixx = Izz = m (3 r^2 + H^2) / 12.
  const double r2 = s.radius * s.radius, H = 2.0 * s.half_height;
  MassProperties mp;
  mp.mass = density * volume(s);
  const double transverse = mp.mass * (3.0 * r2 + H * H) / 12.0;
  mp.inertia.diagonal() << transverse, 0.5 * mp.mass * r2, transverse;
  return mp;
}

MassProperties mass_properties(const Plane&, double) {
  throw InvalidParameter("shape", "a plane has infinite volume and mass: it can only be static");
}

MassProperties mass_properties(const Ellipsoid& s, double density) {
  // Solid ellipsoid: V = 4/3 pi a b c, Ixx = m (b^2 + c^2) / 5 (and cyclic).
  const Eigen::Vector3d e2 = s.semi_axes.cwiseProduct(s.semi_axes);
  MassProperties mp;
  mp.mass = density * volume(s);
  mp.inertia.diagonal() << mp.mass * (e2.y() + e2.z()) / 5.0, mp.mass * (e2.x() + e2.z()) / 5.0,
      mp.mass * (e2.x() + e2.y()) / 5.0;
  return mp;
}

namespace {
// Eberly 2002, "Polyhedral Mass Properties (Revisited)": the integrals of
// 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the solid, from surface integrals
// of the outward-oriented triangles (divergence theorem). Coordinates are taken
// relative to `origin` to limit cancellation.
void polyhedral_integrals(const TriangleMesh& s, const Eigen::Vector3d& origin, double out[10]) {
  const auto subexpressions = [](double w0, double w1, double w2, double& f1, double& f2, double& f3, double& g0,
                                 double& g1, double& g2) {
    const double temp0 = w0 + w1;
    f1 = temp0 + w2;
    const double temp1 = w0 * w0;
    const double temp2 = temp1 + w1 * temp0;
    f2 = temp2 + w2 * f1;
    f3 = w0 * temp1 + w1 * temp2 + w2 * f2;
    g0 = f2 + w0 * (f1 + w0);
    g1 = f2 + w1 * (f1 + w1);
    g2 = f2 + w2 * (f1 + w2);
  };
  double integral[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d p0 = s.vertices[t[0]] - origin;
    const Eigen::Vector3d p1 = s.vertices[t[1]] - origin;
    const Eigen::Vector3d p2 = s.vertices[t[2]] - origin;
    const double x0 = p0.x(), y0 = p0.y(), z0 = p0.z();
    const double x1 = p1.x(), y1 = p1.y(), z1 = p1.z();
    const double x2 = p2.x(), y2 = p2.y(), z2 = p2.z();
    const double a1 = x1 - x0, b1 = y1 - y0, c1 = z1 - z0;
    const double a2 = x2 - x0, b2 = y2 - y0, c2 = z2 - z0;
    const double d0 = b1 * c2 - b2 * c1, d1 = a2 * c1 - a1 * c2, d2 = a1 * b2 - a2 * b1;
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    subexpressions(x0, x1, x2, f1x, f2x, f3x, g0x, g1x, g2x);
    subexpressions(y0, y1, y2, f1y, f2y, f3y, g0y, g1y, g2y);
    subexpressions(z0, z1, z2, f1z, f2z, f3z, g0z, g1z, g2z);
    integral[0] += d0 * f1x;
    integral[1] += d0 * f2x;
    integral[2] += d1 * f2y;
    integral[3] += d2 * f2z;
    integral[4] += d0 * f3x;
    integral[5] += d1 * f3y;
    integral[6] += d2 * f3z;
    integral[7] += d0 * (y0 * g0x + y1 * g1x + y2 * g2x);
    integral[8] += d1 * (z0 * g0y + z1 * g1y + z2 * g2y);
    integral[9] += d2 * (x0 * g0z + x1 * g1z + x2 * g2z);
  }
  constexpr double mult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                               1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int i = 0; i < 10; ++i) out[i] = integral[i] * mult[i];
}

Eigen::Vector3d mesh_reference_point(const TriangleMesh& s) {
  const Aabb box = local_aabb(s);
  return 0.5 * (box.min + box.max);
}

void require_closed(const TriangleMesh& s) {
  if (!s.closed) {
    throw InvalidParameter("mesh.closed", "an open triangle mesh bounds no volume");
  }
}
}  // namespace

MassProperties mass_properties(const TriangleMesh& s, double density) {
  require_closed(s);
  const Eigen::Vector3d origin = mesh_reference_point(s);
  double in[10];
  polyhedral_integrals(s, origin, in);
  if (!(in[0] > 0.0)) {
    throw InvalidParameter("mesh.triangles",
                           "closed mesh has a non-positive volume (triangles must be "
                           "counter-clockwise seen from outside)");
  }
  // Eberly 2002: centre = (int x, int y, int z) / V; inertia about the centre from the
  // second moments minus the parallel-axis terms.
  const double V = in[0];
  const Eigen::Vector3d c(in[1] / V, in[2] / V, in[3] / V);
  Eigen::Matrix3d J;
  J(0, 0) = in[5] + in[6] - V * (c.y() * c.y() + c.z() * c.z());
  J(1, 1) = in[4] + in[6] - V * (c.z() * c.z() + c.x() * c.x());
  J(2, 2) = in[4] + in[5] - V * (c.x() * c.x() + c.y() * c.y());
  J(0, 1) = J(1, 0) = -(in[7] - V * c.x() * c.y());
  J(1, 2) = J(2, 1) = -(in[8] - V * c.y() * c.z());
  J(0, 2) = J(2, 0) = -(in[9] - V * c.z() * c.x());
  MassProperties mp;
  mp.mass = density * V;
  mp.centre = c + origin;
  mp.inertia = density * J;
  return mp;
}

MassProperties mass_properties(const Shape& s, double density) {
  if (!positive_finite(density)) throw InvalidParameter("density", "must be finite and > 0");
  return std::visit([density](const auto& x) { return mass_properties(x, density); }, s);
}

MassProperties mass_properties_for_mass(const Shape& s, double mass) {
  if (!positive_finite(mass)) throw InvalidParameter("mass", "must be finite and > 0");
  const double v = volume(s);
  if (!std::isfinite(v)) {
    throw InvalidParameter("shape", std::string("a ") + shape_name(s) + " has infinite volume: it can only be static");
  }
  return mass_properties(s, mass / v);
}

// ---- Volume -----------------------------------------------------------------------
double volume(const Box& s) { return 8.0 * s.half_extents.x() * s.half_extents.y() * s.half_extents.z(); }
double volume(const Cylinder& s) { return 2.0 * kPi * s.radius * s.radius * s.half_height; }
double volume(const Plane&) { return std::numeric_limits<double>::infinity(); }
double volume(const Ellipsoid& s) { return 4.0 / 3.0 * kPi * s.semi_axes.x() * s.semi_axes.y() * s.semi_axes.z(); }
double volume(const TriangleMesh& s) {
  require_closed(s);
  double in[10];
  polyhedral_integrals(s, mesh_reference_point(s), in);
  return in[0];
}
double volume(const Shape& s) {
  return std::visit([](const auto& x) { return volume(x); }, s);
}

// ---- Signed distance --------------------------------------------------------------
SignedDistance signed_distance(const Ellipsoid& s, const Eigen::Vector3d& p) {
  // Sort the axes descending (stable: ties keep x, y, z order), reflect into the
  // first octant, solve there (Eberly 2013), map back.
  int order[3] = {0, 1, 2};
  const Eigen::Vector3d& a = s.semi_axes;
  if (a[order[0]] < a[order[1]]) std::swap(order[0], order[1]);
  if (a[order[1]] < a[order[2]]) std::swap(order[1], order[2]);
  if (a[order[0]] < a[order[1]]) std::swap(order[0], order[1]);
  double e[3], y[3], x[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = a[order[i]];
    y[i] = std::abs(p[order[i]]);
  }
  closest_point_ellipsoid(e, y, x);

  SignedDistance r;
  double dist2 = 0.0, inside = 0.0;
  Eigen::Vector3d grad;
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    const double sign = p[k] < 0.0 ? -1.0 : 1.0;
    r.closest[k] = sign * x[i];
    grad[k] = sign * x[i] / (e[i] * e[i]);  // outward normal direction at the closest point
    dist2 += (x[i] - y[i]) * (x[i] - y[i]);
    inside += (y[i] / e[i]) * (y[i] / e[i]);
  }
  r.normal = grad.normalized();
  const double d = std::sqrt(dist2);
  r.distance = inside < 1.0 ? -d : d;
  return r;
}

SignedDistance signed_distance(const TriangleMesh& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_tri = 0;
  bool best_face = false;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const auto& t = s.triangles[i];
    bool face = false;
    const Eigen::Vector3d q = closest_point_triangle(p, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]], face);
    const double d2 = (p - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      best_tri = i;
      best_face = face;
      best_point = q;
    }
  }
  const auto& t = s.triangles[best_tri];
  const Eigen::Vector3d face_normal =
      (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]).normalized();
  const Eigen::Vector3d delta = p - best_point;
  const double d = std::sqrt(best);
  bool inside;
  if (s.closed) {
    inside = winding_number(s, p) > 0.5;
  } else {
    inside = delta.dot(face_normal) < 0.0;
  }
  SignedDistance r;
  r.closest = best_point;
  r.distance = inside ? -d : d;
  // The distance gradient (p - closest)/d, flipped inside; in a face region or when the
  // point is on the surface it is the face normal.
  if (best_face || !(d > 0.0)) {
    r.normal = face_normal;
  } else {
    r.normal = (inside ? -delta : delta) / d;
  }
  return r;
}

double winding_number(const TriangleMesh& s, const Eigen::Vector3d& p) {
  // w(p) = sum over triangles of the signed solid angle / 4 pi; the solid angle of
  // triangle (a, b, c) seen from the origin is
  // 2 atan2(a . (b x c), |a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|) (Van Oosterom &
  // Strackee 1983).
  double sum = 0.0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d a = s.vertices[t[0]] - p;
    const Eigen::Vector3d b = s.vertices[t[1]] - p;
    const Eigen::Vector3d c = s.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * kPi);
}

SignedDistance signed_distance(const Shape& s, const Eigen::Vector3d& p) {
  return std::visit([&p](const auto& x) { return signed_distance(x, p); }, s);
}

}  // namespace cosim::rigid
