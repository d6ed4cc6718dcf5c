#pragma once
// Shared set-ups for the coupling tests: blocks, materials, centroid measures and a
// least-squares fit of a constant acceleration.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "coupling/cosimulation.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "tests/coupling/simple_rigid.hpp"

namespace cosim::coupling::testing {

inline fe::MaterialParameters material(fe::MaterialModel model, double E, double nu, double rho) {
  fe::MaterialParameters m;
  m.model = model;
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  m.density = rho;
  return m;
}

// Rubber of the paper (Table 8): E 6.1 MPa, nu 0.49, rho 1000, Neo-Hookean.
inline fe::MaterialParameters rubber() { return material(fe::MaterialModel::NeoHookean, 6.1e6, 0.49, 1000.0); }

inline fe::Mesh block_mesh(double lx, double ly, double lz, int nx, int ny, int nz,
                           const std::array<double, 3>& origin = {0.0, 0.0, 0.0}) {
  fe::BoxMeshSpec spec;
  spec.lx = lx;
  spec.ly = ly;
  spec.lz = lz;
  spec.nx = nx;
  spec.ny = ny;
  spec.nz = nz;
  spec.origin = origin;
  return fe::make_box_mesh(spec);
}

// Mass-weighted centroid position and velocity of an FE body.
inline Vec3 centroid(const fe::Model& m) {
  Vec3 c = Vec3::Zero();
  double mass = 0.0;
  for (fe::Index i = 0; i < m.num_nodes(); ++i) {
    c += m.nodal_mass()[i] * m.position(i);
    mass += m.nodal_mass()[i];
  }
  return c / mass;
}
inline Vec3 centroid_velocity(const fe::Model& m) {
  Vec3 v = Vec3::Zero();
  double mass = 0.0;
  for (fe::Index i = 0; i < m.num_nodes(); ++i) {
    v += m.nodal_mass()[i] * m.velocity(i);
    mass += m.nodal_mass()[i];
  }
  return v / mass;
}
inline Vec3 momentum(const fe::Model& m) {
  Vec3 p = Vec3::Zero();
  for (fe::Index i = 0; i < m.num_nodes(); ++i) p += m.nodal_mass()[i] * m.velocity(i);
  return p;
}

// A value in scientific notation for RecordProperty (std::to_string prints %f).
inline std::string sci(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", v);
  return buffer;
}

// Least-squares fit of s(t) = s0 + v0 t + a t^2 / 2; returns a.
inline double fit_acceleration(const std::vector<double>& t, const std::vector<double>& s) {
  Eigen::MatrixXd A(t.size(), 3);
  Eigen::VectorXd b(t.size());
  const double t0 = t.front();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tau = t[i] - t0;
    A(i, 0) = 1.0;
    A(i, 1) = tau;
    A(i, 2) = 0.5 * tau * tau;
    b(i) = s[i];
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  return x(2);
}

}  // namespace cosim::coupling::testing
