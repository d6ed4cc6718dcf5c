#include "coupling/surface_samples.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>

#include "coupling/contact.hpp"
#include "fe/mesh_generators.hpp"

namespace cosim::coupling {

namespace {

constexpr double kPi = 3.14159265358979323846;

void too_many(double spacing) {
  throw InvalidContactParameter("sample_spacing_m", "a spacing of " + std::to_string(spacing) + " m needs more than " +
                                                        std::to_string(kMaxSurfaceSamples) +
                                                        " sample points; use a larger spacing");
}

// ceil(length / spacing), at least 1 (a length within 1e-9 of a multiple of the
// spacing does not get an extra division).
int divisions(double length, double spacing) {
  const double n = std::ceil(length / spacing - 1e-9);
  if (!(n <= static_cast<double>(kMaxSurfaceSamples))) too_many(spacing);
  return std::max(1, static_cast<int>(n));
}

// Adds points, applying the half-space rule of the header.
class Collector {
 public:
  Collector(const SampleHalf& half, double size, double spacing, SurfaceSamples& out)
      : half_(half), tolerance_(1e-9 * size), spacing_(spacing), out_(out) {}
  double spacing() const { return spacing_; }
  void add(const Vec3& p, double area) {
    if (!(area > 0.0)) return;
    if (half_.axis >= 0) {
      const double side = half_.positive ? p[half_.axis] : -p[half_.axis];
      if (side < -tolerance_) return;
      if (side <= tolerance_) area *= 0.5;
    }
    if (out_.points.size() >= kMaxSurfaceSamples) too_many(spacing_);
    out_.points.push_back(p);
    out_.areas.push_back(area);
  }

 private:
  SampleHalf half_;
  double tolerance_, spacing_;
  SurfaceSamples& out_;
};

// A grid of (nu + 1) x (nv + 1) nodes at map(i / nu, j / nv); each node carries a
// quarter of the area 0.5 |d1 x d2| (d the diagonals) of each adjacent grid quad.
template <class Map>
void add_grid(int nu, int nv, const Map& map, Collector& out) {
  if (static_cast<double>(nu + 1) * (nv + 1) > static_cast<double>(kMaxSurfaceSamples)) too_many(out.spacing());
  const int row = nu + 1;
  std::vector<Vec3> x(static_cast<std::size_t>(row) * (nv + 1));
  std::vector<double> area(x.size(), 0.0);
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) x[i + row * j] = map(static_cast<double>(i) / nu, static_cast<double>(j) / nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = i + row * j, b = a + 1, c = a + row + 1, d = a + row;
      const double quarter = 0.125 * (x[c] - x[a]).cross(x[d] - x[b]).norm();
      for (int k : {a, b, c, d}) area[k] += quarter;
    }
  for (std::size_t k = 0; k < x.size(); ++k) out.add(x[k], area[k]);
}

void sample(const rigid::Ellipsoid& s, double h, Collector& out) {
  const Vec3& e = s.semi_axes;
  for (int k = 0; k < 3; ++k)
    for (double sign : {-1.0, 1.0}) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      // A cube face spans a quarter of a great circle: pi s / 2 along an axis of semi-axis s.
      const int ni = divisions(0.5 * kPi * e[i], h), nj = divisions(0.5 * kPi * e[j], h);
      add_grid(
          ni, nj,
          [&](double u, double v) {
            double c[3];
            c[k] = sign;
            c[i] = 2.0 * u - 1.0;
            c[j] = 2.0 * v - 1.0;
            const auto b = fe::cube_to_ball(c[0], c[1], c[2]);
            return Vec3(e[0] * b[0], e[1] * b[1], e[2] * b[2]);
          },
          out);
    }
}

void sample(const rigid::Box& s, double h, Collector& out) {
  const Vec3& e = s.half_extents;
  for (int k = 0; k < 3; ++k)
    for (double sign : {-1.0, 1.0}) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      add_grid(
          divisions(2.0 * e[i], h), divisions(2.0 * e[j], h),
          [&](double u, double v) {
            Vec3 p;
            p[k] = sign * e[k];
            p[i] = (2.0 * u - 1.0) * e[i];
            p[j] = (2.0 * v - 1.0) * e[j];
            return p;
          },
          out);
    }
}

void sample(const rigid::Cylinder& s, double h, Collector& out) {
  const double r = s.radius, hh = s.half_height;
  // Side (axis y): columns at theta_k, rows at y_q, exact cell areas r dtheta dy.
  const int nt = std::max(3, divisions(2.0 * kPi * r, h)), ny = divisions(2.0 * hh, h);
  const double cell = r * (2.0 * kPi / nt) * (2.0 * hh / ny);
  for (int q = 0; q <= ny; ++q) {
    const double y = -hh + 2.0 * hh * q / ny;
    const double a = (q == 0 || q == ny) ? 0.5 * cell : cell;
    for (int k = 0; k < nt; ++k) {
      const double t = 2.0 * kPi * k / nt;
      out.add(Vec3(r * std::cos(t), y, r * std::sin(t)), a);
    }
  }
  // Caps: centre and rings at rho_k = k d, each the annulus [rho - d/2, rho + d/2] n [0, r].
  const int nr = divisions(r, h);
  const double d = r / nr;
  for (double y : {-hh, hh}) {
    out.add(Vec3(0.0, y, 0.0), kPi * 0.25 * d * d);
    for (int k = 1; k <= nr; ++k) {
      const double rho = k * d, inner = rho - 0.5 * d, outer = std::min(rho + 0.5 * d, r);
      const int m = std::max(3, divisions(2.0 * kPi * rho, h));
      const double a = kPi * (outer * outer - inner * inner) / m;
      for (int n = 0; n < m; ++n) {
        const double t = 2.0 * kPi * n / m;
        out.add(Vec3(rho * std::cos(t), y, rho * std::sin(t)), a);
      }
    }
  }
}

void sample(const rigid::TriangleMesh& s, double h, Collector& out) {
  for (const auto& t : s.triangles) {
    const Vec3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int m = divisions(longest, h);
    const double area = 0.5 * (b - a).cross(c - a).norm() / (static_cast<double>(m) * m);
    // Upward sub-triangles (i, j), (i+1, j), (i, j+1) and downward ones (i+1, j),
    // (i+1, j+1), (i, j+1); their centroids in units of 1/(3m).
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        out.add(a + (3 * i + 1) / (3.0 * m) * (b - a) + (3 * j + 1) / (3.0 * m) * (c - a), area);
        if (i + j + 2 <= m) out.add(a + (3 * i + 2) / (3.0 * m) * (b - a) + (3 * j + 2) / (3.0 * m) * (c - a), area);
      }
  }
}

}  // namespace

bool sample_shape_surface(const rigid::Shape& shape, double spacing, const SampleHalf& half, SurfaceSamples& out) {
  if (!(std::isfinite(spacing) && spacing > 0.0))
    throw InvalidContactParameter("sample_spacing_m", "must be > 0 m, got " + std::to_string(spacing));
  if (half.axis < -1 || half.axis > 2)
    throw InvalidContactParameter("sample_half", "axis must be -1, 0, 1 or 2, got " + std::to_string(half.axis));
  out.points.clear();
  out.areas.clear();
  if (std::holds_alternative<rigid::Plane>(shape)) return false;
  rigid::validate(shape);
  const rigid::Aabb box = rigid::local_aabb(shape);
  Collector collect(half, (box.max - box.min).maxCoeff(), spacing, out);
  std::visit(
      [&](const auto& s) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(s)>, rigid::Plane>) sample(s, spacing, collect);
      },
      shape);
  return true;
}

}  // namespace cosim::coupling
