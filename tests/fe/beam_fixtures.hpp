#pragma once
// Shared set-ups for verification tests on slender bars and cantilevers, with the
// analytic references they are checked against.
#include <cmath>
#include <numbers>
#include <vector>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"

namespace cosim::fe::testing {

// A square-section cantilever along +x, clamped at x = 0 (all components fixed).
struct Cantilever {
  double length = 0.1, side = 0.01;  // m
  int n_section = 4, n_length = 40;
  MaterialParameters material{};  // rubber by default (E 6.1 MPa, nu 0.49, rho 1000)

  Mesh mesh() const {
    BoxMeshSpec spec;
    spec.lx = length;
    spec.ly = side;
    spec.lz = side;
    spec.origin = {0.0, -side / 2, -side / 2};
    spec.nx = n_length;
    spec.ny = n_section;
    spec.nz = n_section;
    return make_box_mesh(spec);
  }
  double second_moment() const { return std::pow(side, 4) / 12.0; }
  double area() const { return side * side; }
  // Euler-Bernoulli: f_n = (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)).
  double euler_bernoulli_frequency(int mode = 1) const {
    const double beta_L = mode == 1 ? 1.87510407 : 4.69409113;
    return beta_L * beta_L / (2 * std::numbers::pi * length * length) *
           std::sqrt(material.youngs_modulus * second_moment() / (material.density * area()));
  }
  // Tip deflection under an end load P: P L^3 / (3 E I).
  double euler_bernoulli_tip_deflection(double load) const {
    return load * std::pow(length, 3) / (3 * material.youngs_modulus * second_moment());
  }
  // First cantilever mode shape (Euler-Bernoulli) at x, normalised to 2 at the tip.
  double mode_shape(double x) const {
    const double b = 1.87510407 / length,
                 s = (std::cosh(1.87510407) + std::cos(1.87510407)) / (std::sinh(1.87510407) + std::sin(1.87510407));
    return std::cosh(b * x) - std::cos(b * x) - s * (std::sinh(b * x) - std::sin(b * x));
  }
};

// Nodes of a mesh whose coordinate `axis` is within tol of value.
inline std::vector<Index> nodes_at(const Mesh& mesh, int axis, double value, double tol = 1e-9) {
  std::vector<Index> out;
  const std::vector<double>& c = axis == 0 ? mesh.x : axis == 1 ? mesh.y : mesh.z;
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    if (std::abs(c[i] - value) <= tol) out.push_back(i);
  return out;
}

// Times of successive local maxima of a sampled signal (parabolic refinement).
inline std::vector<std::pair<double, double>> local_maxima(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<std::pair<double, double>> peaks;
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    if (y[i] > y[i - 1] && y[i] >= y[i + 1]) {
      const double d = y[i - 1] - 2 * y[i] + y[i + 1];
      const double shift = d != 0 ? 0.5 * (y[i - 1] - y[i + 1]) / d : 0.0;
      const double dt = 0.5 * (t[i + 1] - t[i - 1]);
      peaks.emplace_back(t[i] + shift * dt, y[i] - 0.25 * (y[i - 1] - y[i + 1]) * shift);
    }
  return peaks;
}

}  // namespace cosim::fe::testing
