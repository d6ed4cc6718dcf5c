// Shapes: signed distance against analytic points and brute force, mass properties
// against textbook formulas, triangle-mesh integrals against the box.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "rigid/error.hpp"
#include "rigid/shapes.hpp"

namespace cosim::rigid {
namespace {

// Scientific notation for RecordProperty (std::to_string rounds to 1e-6).
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

constexpr double kPi = 3.14159265358979323846;
using Eigen::Vector3d;

// Generic consistency of a signed-distance answer: unit normal, p = closest + d n
// (closest point, normal and distance agree), closest point on the surface.
template <class S>
void expect_consistent(const S& s, const Vector3d& p, const SignedDistance& r, double tol) {
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12) << p.transpose();
  EXPECT_LE((r.closest + r.distance * r.normal - p).norm(), tol) << p.transpose();
  EXPECT_NEAR(signed_distance(s, r.closest).distance, 0.0, tol) << p.transpose();
}

TEST(Shapes, BoxSignedDistance) {
  const Box b{Vector3d(0.5, 0.4, 0.3)};
  // Inside: nearest face +y.
  auto r = signed_distance(b, Vector3d(0.1, 0.2, 0.05));
  EXPECT_NEAR(r.distance, -0.2, 1e-15);
  EXPECT_EQ(r.normal, Vector3d::UnitY());
  EXPECT_TRUE(r.closest.isApprox(Vector3d(0.1, 0.4, 0.05)));
  // Inside, negative side.
  r = signed_distance(b, Vector3d(-0.45, 0.0, 0.0));
  EXPECT_NEAR(r.distance, -0.05, 1e-15);
  EXPECT_EQ(r.normal, -Vector3d::UnitX());
  // Centre: distance to the nearest face (z).
  r = signed_distance(b, Vector3d::Zero());
  EXPECT_EQ(r.distance, -0.3);
  EXPECT_EQ(r.normal, Vector3d::UnitZ());
  // Outside a face, an edge, a corner.
  r = signed_distance(b, Vector3d(0.0, 0.0, 0.7));
  EXPECT_NEAR(r.distance, 0.4, 1e-15);
  EXPECT_EQ(r.normal, Vector3d::UnitZ());
  r = signed_distance(b, Vector3d(0.8, 0.8, 0.0));
  EXPECT_NEAR(r.distance, 0.5, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d(0.6, 0.8, 0.0)));
  r = signed_distance(b, Vector3d(-0.6, 0.5, -0.4));
  EXPECT_NEAR(r.distance, std::sqrt(0.03), 1e-15);
  EXPECT_TRUE(r.closest.isApprox(Vector3d(-0.5, 0.4, -0.3)));
  // On the surface.
  r = signed_distance(b, Vector3d(0.5, 0.1, 0.1));
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.normal, Vector3d::UnitX());

  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const auto s = signed_distance(b, p);
    expect_consistent(b, p, s, 1e-14);
    const bool inside = (p.cwiseAbs() - b.half_extents).maxCoeff() < 0.0;
    EXPECT_EQ(s.distance < 0.0, inside);
  }
}

TEST(Shapes, CylinderSignedDistance) {
  const Cylinder c{0.2, 0.5};                             // axis y
  auto r = signed_distance(c, Vector3d(0.15, 0.1, 0.0));  // inside, side nearest
  EXPECT_NEAR(r.distance, -0.05, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d::UnitX()));
  r = signed_distance(c, Vector3d(0.0, -0.45, 0.05));  // inside, bottom cap nearest
  EXPECT_NEAR(r.distance, -0.05, 1e-15);
  EXPECT_EQ(r.normal, -Vector3d::UnitY());
  r = signed_distance(c, Vector3d(0.0, 0.0, 0.0));  // on the axis: side (r < h)
  EXPECT_NEAR(r.distance, -0.2, 1e-15);
  EXPECT_EQ(r.normal, Vector3d::UnitX());
  r = signed_distance(c, Vector3d(0.3, 0.0, 0.4));  // outside radially, rho = 0.5
  EXPECT_NEAR(r.distance, 0.3, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d(0.6, 0.0, 0.8)));
  r = signed_distance(c, Vector3d(0.0, 0.9, 0.1));  // above the cap
  EXPECT_NEAR(r.distance, 0.4, 1e-15);
  EXPECT_EQ(r.normal, Vector3d::UnitY());
  r = signed_distance(c, Vector3d(0.5, 0.9, 0.0));  // beyond the rim: (0.3, 0.4) -> 0.5
  EXPECT_NEAR(r.distance, 0.5, 1e-15);
  EXPECT_TRUE(r.closest.isApprox(Vector3d(0.2, 0.5, 0.0)));
  r = signed_distance(c, Vector3d(0.0, 0.2, -0.2));  // on the side wall
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_TRUE(r.normal.isApprox(-Vector3d::UnitZ()));

  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(0.4 * u(rng), u(rng), 0.4 * u(rng));
    const auto s = signed_distance(c, p);
    expect_consistent(c, p, s, 1e-14);
    const bool inside = std::hypot(p.x(), p.z()) < c.radius && std::abs(p.y()) < c.half_height;
    EXPECT_EQ(s.distance < 0.0, inside);
  }
}

TEST(Shapes, PlaneSignedDistance) {
  const Plane pl;
  auto r = signed_distance(pl, Vector3d(3.0, -0.25, -7.0));
  EXPECT_EQ(r.distance, -0.25);
  EXPECT_EQ(r.normal, Vector3d::UnitY());
  EXPECT_EQ(r.closest, Vector3d(3.0, 0.0, -7.0));
  EXPECT_EQ(signed_distance(pl, Vector3d(0, 2, 0)).distance, 2.0);
  EXPECT_TRUE(std::isinf(volume(pl)));
  EXPECT_THROW(mass_properties(Shape(pl), 1000.0), InvalidParameter);
  EXPECT_THROW(mass_properties_for_mass(Shape(pl), 1.0), InvalidParameter);
  EXPECT_EQ(local_aabb(pl).max.y(), 0.0);
}

// Brute-force distance from p to the ellipsoid surface. The surface is sampled through
// the six faces of a cube mapped onto it (x = e * c / |c|, c on a face, no pole
// singularity; faces extended to +-1.2 so that they overlap), then the lowest grid
// local minima are refined by successively zoomed grids.
double brute_force_ellipsoid_distance(const Vector3d& e, const Vector3d& p) {
  const auto dist2 = [&](int face, double u, double v) {
    Vector3d c;
    const int k = face / 2;
    c[k] = (face % 2) ? -1.0 : 1.0;
    c[(k + 1) % 3] = u;
    c[(k + 2) % 3] = v;
    return (e.cwiseProduct(c.normalized()) - p).squaredNorm();
  };
  const int n = 40;
  const double lim = 1.2, h = 2 * lim / n;
  std::vector<std::pair<double, std::array<int, 3>>> minima;
  std::vector<double> g((n + 1) * (n + 1));
  for (int face = 0; face < 6; ++face) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) g[i * (n + 1) + j] = dist2(face, -lim + i * h, -lim + j * h);
    }
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double v = g[i * (n + 1) + j];
        bool local_min = true;
        for (int di = -1; di <= 1 && local_min; ++di) {
          for (int dj = -1; dj <= 1; ++dj) {
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || ii > n || jj < 0 || jj > n || (di == 0 && dj == 0)) continue;
            if (g[ii * (n + 1) + jj] < v) {
              local_min = false;
              break;
            }
          }
        }
        if (local_min) minima.push_back({v, {face, i, j}});
      }
    }
  }
  std::sort(minima.begin(), minima.end());
  if (minima.size() > 8) minima.resize(8);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [v, fij] : minima) {
    double u = -lim + fij[1] * h, w = -lim + fij[2] * h, win = 2 * h, local = v;
    for (int level = 0; level < 30; ++level) {
      double bu = u, bw = w;
      for (int a = -5; a <= 5; ++a) {
        for (int b = -5; b <= 5; ++b) {
          const double u2 = u + win * a / 5.0, w2 = w + win * b / 5.0;
          const double d = dist2(fij[0], u2, w2);
          if (d < local) {
            local = d;
            bu = u2;
            bw = w2;
          }
        }
      }
      u = bu;
      w = bw;
      win /= 2.5;
    }
    best = std::min(best, local);
  }
  return std::sqrt(best);
}

TEST(Shapes, EllipsoidSignedDistanceVsBruteForce) {
  // The paper's football (244 x 132 x 132 mm: a prolate spheroid, two equal axes)
  // and a triaxial ellipsoid.
  const std::vector<Vector3d> axes = {Vector3d(0.122, 0.066, 0.066), Vector3d(0.1, 0.3, 0.2)};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  double worst = 0.0;
  for (const Vector3d& e : axes) {
    const Ellipsoid el{e};
    std::vector<Vector3d> points;
    for (int i = 0; i < 24; ++i) points.push_back(Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(e));
    // On and near the axes and coordinate planes, inside and outside, and the centre:
    // where the closest point leaves the axis (inside) and naive methods fail.
    for (double f : {0.0, 0.05, 0.3, 0.7, 0.99, 1.01, 1.5}) {
      for (int k = 0; k < 3; ++k) {
        Vector3d q = Vector3d::Zero();
        q[k] = f * e[k];
        points.push_back(q);
        q[(k + 1) % 3] = 1e-9;  // just off the axis
        points.push_back(q);
        q[(k + 2) % 3] = -0.2 * e[(k + 2) % 3];  // on a coordinate plane
        points.push_back(q);
      }
    }
    for (const Vector3d& p : points) {
      const SignedDistance r = signed_distance(el, p);
      const double brute = brute_force_ellipsoid_distance(e, p);
      worst = std::max(worst, std::abs(std::abs(r.distance) - brute) / (brute + 1e-300));
      EXPECT_NEAR(std::abs(r.distance), brute, 1e-6 * brute + 1e-12)
          << "axes " << e.transpose() << " p " << p.transpose();
      const double level = p.cwiseQuotient(e).squaredNorm();
      if (level != 1.0) {
        EXPECT_EQ(r.distance < 0.0, level < 1.0) << p.transpose();
      }
      // Closest point on the surface, normal = normalised gradient there, and the
      // point lies on the normal line (p = closest + d n).
      EXPECT_NEAR(r.closest.cwiseQuotient(e).squaredNorm(), 1.0, 1e-13) << p.transpose();
      const Vector3d grad = r.closest.cwiseQuotient(e.cwiseProduct(e)).normalized();
      EXPECT_LE((r.normal - grad).norm(), 1e-12) << p.transpose();
      EXPECT_LE((r.closest + r.distance * r.normal - p).norm(), 1e-13) << p.transpose();
    }
  }
  std::printf("[ info ] ellipsoid |distance| vs brute force: max relative difference %.2e\n", worst);
  RecordProperty("ellipsoid_vs_brute_force_max_rel", sci(worst));
}

TEST(Shapes, EllipsoidAnalyticPoints) {
  const Ellipsoid el{Vector3d(0.3, 0.2, 0.1)};
  // Outside on the x axis: vertex.
  auto r = signed_distance(el, Vector3d(0.5, 0.0, 0.0));
  EXPECT_NEAR(r.distance, 0.2, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d::UnitX()));
  // Centre: nearest is the minor-axis vertex.
  r = signed_distance(el, Vector3d::Zero());
  EXPECT_NEAR(r.distance, -0.1, 1e-15);
  EXPECT_NEAR(std::abs(r.normal.z()), 1.0, 1e-15);
  // Inside on the major axis near the centre: the closest point leaves the axis; in the
  // x-z ellipse x* = a^2 y0 / (a^2 - c^2), distance^2 = c^2 (1 - y0^2 / (a^2 - c^2)).
  const double y0 = 0.05, a2 = 0.09, c2 = 0.01;
  r = signed_distance(el, Vector3d(y0, 0.0, 0.0));
  EXPECT_NEAR(r.distance, -std::sqrt(c2 * (1.0 - y0 * y0 / (a2 - c2))), 1e-15);
  EXPECT_NEAR(r.closest.x(), a2 * y0 / (a2 - c2), 1e-15);
  // A sphere: distance = |p| - R.
  const Ellipsoid sphere{Vector3d::Constant(0.5)};
  r = signed_distance(sphere, Vector3d(0.1, 0.2, -0.3));
  EXPECT_NEAR(r.distance, std::sqrt(0.14) - 0.5, 1e-15);
}

TEST(Shapes, EllipsoidSpeed) {
  const Ellipsoid el{Vector3d(0.122, 0.066, 0.066)};
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back(Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(el.semi_axes));
  double sink = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const Vector3d& p : pts) sink += signed_distance(el, p).distance;
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / pts.size();
  RecordProperty("ellipsoid_signed_distance_ns", sci(ns));
  std::printf("[ info ] ellipsoid signed_distance: %.0f ns per query (sink %g)\n", ns, sink);
  EXPECT_LT(ns, 20000.0);  // generous: a few hundred ns expected in Release
}

TEST(Shapes, MassPropertiesFormulas) {
  // Football: ellipsoid 244 x 132 x 132 mm, 0.425 kg (Table 8).
  const Ellipsoid ball{Vector3d(0.122, 0.066, 0.066)};
  const MassProperties mb = mass_properties_for_mass(Shape(ball), 0.425);
  EXPECT_NEAR(volume(ball), 4.0 / 3.0 * kPi * 0.122 * 0.066 * 0.066, 1e-18);
  EXPECT_NEAR(mb.mass, 0.425, 1e-15);
  EXPECT_NEAR(mb.inertia(0, 0), 0.425 * (0.066 * 0.066 * 2) / 5.0, 1e-16);
  EXPECT_NEAR(mb.inertia(1, 1), 0.425 * (0.122 * 0.122 + 0.066 * 0.066) / 5.0, 1e-16);
  EXPECT_NEAR(mb.inertia(2, 2), mb.inertia(1, 1), 1e-18);
  EXPECT_EQ(mb.centre, Vector3d::Zero());

  const Box box{Vector3d(0.1, 0.025, 0.005)};  // pallet-like 200 x 50 x 10 mm
  const MassProperties mx = mass_properties(Shape(box), 7700.0);
  const double m = 7700.0 * 0.2 * 0.05 * 0.01;
  EXPECT_NEAR(mx.mass, m, 1e-15);
  EXPECT_NEAR(mx.inertia(0, 0), m * (0.05 * 0.05 + 0.01 * 0.01) / 12.0, 1e-18);
  EXPECT_NEAR(mx.inertia(1, 1), m * (0.2 * 0.2 + 0.01 * 0.01) / 12.0, 1e-18);
  EXPECT_NEAR(mx.inertia(2, 2), m * (0.2 * 0.2 + 0.05 * 0.05) / 12.0, 1e-18);

  const Cylinder cyl{0.083, 0.05};  // drum-like r = 83 mm, H = 100 mm
  const MassProperties mc = mass_properties(Shape(cyl), 2700.0);
  const double mcy = 2700.0 * kPi * 0.083 * 0.083 * 0.1;
  EXPECT_NEAR(mc.mass, mcy, 1e-13);
  EXPECT_NEAR(mc.inertia(1, 1), 0.5 * mcy * 0.083 * 0.083, 1e-15);
  EXPECT_NEAR(mc.inertia(0, 0), mcy * (3 * 0.083 * 0.083 + 0.1 * 0.1) / 12.0, 1e-15);
  EXPECT_NEAR(mc.inertia(2, 2), mc.inertia(0, 0), 1e-18);
  EXPECT_EQ((mc.inertia - Eigen::Matrix3d(mc.inertia.diagonal().asDiagonal())).norm(), 0.0);
}

TriangleMesh box_mesh(const Vector3d& h, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity(),
                      const Vector3d& t = Vector3d::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Vector3d v((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    m.vertices.push_back(R * v + t);
  }
  // Counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // -z, +z
                 {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // -y, +y
                 {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // -x, +x
  return m;
}

TEST(Shapes, TriangleMeshCubeEqualsBox) {
  const Vector3d h(0.3, 0.2, 0.1);
  const TriangleMesh mesh = box_mesh(h);
  ASSERT_NO_THROW(validate(Shape(mesh)));
  const MassProperties mm = mass_properties(Shape(mesh), 1200.0);
  const MassProperties mb = mass_properties(Shape(Box{h}), 1200.0);
  EXPECT_NEAR(volume(mesh), volume(Box{h}), 1e-15);
  EXPECT_NEAR(mm.mass, mb.mass, 1e-12 * mb.mass);
  EXPECT_LE(mm.centre.norm(), 1e-15);
  EXPECT_LE((mm.inertia - mb.inertia).norm(), 1e-12 * mb.inertia.norm());

  // Rotated and translated: centre moves, inertia rotates as R I R^T.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d t(1.5, -2.0, 0.25);
  const MassProperties mr = mass_properties(Shape(box_mesh(h, R, t)), 1200.0);
  EXPECT_NEAR(mr.mass, mb.mass, 1e-12 * mb.mass);
  EXPECT_LE((mr.centre - t).norm(), 1e-14);
  EXPECT_LE((mr.inertia - R * mb.inertia * R.transpose()).norm(), 1e-12 * mb.inertia.norm());

  // Signed distance equals the exact box's (both exact) for points around.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int i = 0; i < 300; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const auto a = signed_distance(mesh, p);
    const auto b = signed_distance(Box{h}, p);
    EXPECT_NEAR(a.distance, b.distance, 1e-14) << p.transpose();
    EXPECT_LE((a.closest - b.closest).norm(), 1e-14) << p.transpose();
    EXPECT_NEAR(a.normal.norm(), 1.0, 1e-12);
    if (b.distance > 0.0) {
      EXPECT_LE((a.normal - b.normal).norm(), 1e-12) << p.transpose();
    }
    EXPECT_NEAR(winding_number(mesh, p), b.distance < 0.0 ? 1.0 : 0.0, 1e-12);
  }
  // Inverted orientation is caught.
  TriangleMesh inverted = mesh;
  for (auto& tri : inverted.triangles) std::swap(tri[1], tri[2]);
  EXPECT_THROW(mass_properties(Shape(inverted), 1.0), InvalidParameter);
}

TEST(Shapes, TriangleMeshTetrahedronAndOpenSurface) {
  // Unit right tetrahedron (density 1): V = 1/6, centroid (1/4, 1/4, 1/4), and the
  // integrals int x^2 dV = 1/60, int xy dV = 1/120, so about the centroid
  // Ixx = 2/60 - V (1/16 + 1/16) = 1/80 and Ixy = -(1/120 - V/16) = 1/480.
  TriangleMesh tet;
  tet.vertices = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const MassProperties mt = mass_properties(Shape(tet), 1.0);
  EXPECT_NEAR(mt.mass, 1.0 / 6.0, 1e-15);
  EXPECT_LE((mt.centre - Vector3d::Constant(0.25)).norm(), 1e-15);
  EXPECT_NEAR(mt.inertia(0, 0), 1.0 / 80.0, 1e-15);
  EXPECT_NEAR(mt.inertia(0, 1), 1.0 / 480.0, 1e-15);
  EXPECT_NEAR(mt.inertia(1, 2), 1.0 / 480.0, 1e-15);

  // Open square in the plane y = 0, normal +y.
  TriangleMesh sq;
  sq.closed = false;
  sq.vertices = {Vector3d(-1, 0, -1), Vector3d(1, 0, -1), Vector3d(1, 0, 1), Vector3d(-1, 0, 1)};
  sq.triangles = {{0, 3, 2}, {0, 2, 1}};
  auto r = signed_distance(sq, Vector3d(0.2, 0.5, 0.3));
  EXPECT_NEAR(r.distance, 0.5, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d::UnitY()));
  r = signed_distance(sq, Vector3d(0.2, -0.5, 0.3));
  EXPECT_NEAR(r.distance, -0.5, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vector3d::UnitY()));
  r = signed_distance(sq, Vector3d(2.0, 1.0, 0.0));  // beyond an edge
  EXPECT_NEAR(r.distance, std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(r.closest.isApprox(Vector3d(1, 0, 0)));
  EXPECT_THROW(volume(sq), InvalidParameter);
  EXPECT_THROW(mass_properties(Shape(sq), 1.0), InvalidParameter);
}

TEST(Shapes, AabbAndValidation) {
  EXPECT_EQ(local_aabb(Shape(Cylinder{0.2, 0.5})).max, Vector3d(0.2, 0.5, 0.2));
  EXPECT_EQ(local_aabb(Shape(Ellipsoid{Vector3d(1, 2, 3)})).min, Vector3d(-1, -2, -3));
  EXPECT_EQ(local_aabb(Shape(box_mesh(Vector3d(1, 2, 3)))).max, Vector3d(1, 2, 3));
  const auto field = [](const Shape& s) {
    try {
      validate(s);
    } catch (const InvalidParameter& e) {
      return e.parameter();
    }
    return std::string("<ok>");
  };
  EXPECT_EQ(field(Box{Vector3d(1, 0, 1)}), "box.half_extents");
  EXPECT_EQ(field(Cylinder{-1.0, 1.0}), "cylinder.radius");
  EXPECT_EQ(field(Cylinder{1.0, 0.0}), "cylinder.half_height");
  EXPECT_EQ(field(Ellipsoid{Vector3d(1, 1, std::nan(""))}), "ellipsoid.semi_axes");
  TriangleMesh bad = box_mesh(Vector3d(1, 1, 1));
  bad.triangles[3] = {0, 1, 9};
  EXPECT_EQ(field(bad), "mesh.triangles[3]");
  bad.triangles[3] = {0, 1, 1};
  EXPECT_EQ(field(bad), "mesh.triangles[3]");
  EXPECT_EQ(field(Plane{}), "<ok>");
  EXPECT_STREQ(shape_name(Shape(Ellipsoid{})), "ellipsoid");
}

}  // namespace
}  // namespace cosim::rigid
