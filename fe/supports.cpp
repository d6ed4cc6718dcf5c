#include "fe/supports.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <string>

#include "fe/error.hpp"

namespace cosim::fe {

double release_hold_fraction(double start, double duration, double t) {
  const double tau = t - start;
  if (tau < 0.0) return 1.0;
  if (!(duration > 0.0) || tau >= duration) return 0.0;
  return 0.5 * (1.0 + std::cos(std::numbers::pi * tau / duration));
}

std::vector<double> support_weights(const Mesh& mesh, const std::vector<Index>& nodes) {
  std::vector<double> weights(nodes.size(), 0.0);
  std::vector<int> slot(static_cast<std::size_t>(mesh.num_nodes()), -1);
  for (std::size_t k = 0; k < nodes.size(); ++k) slot[static_cast<std::size_t>(nodes[k])] = static_cast<int>(k);
  const BoundarySurface surface = extract_boundary(mesh);
  double total = 0.0;
  for (const BoundaryFace& face : surface.faces) {
    bool inside = true;
    for (int a = 0; a < face.num_nodes; ++a) inside = inside && slot[static_cast<std::size_t>(face.nodes[a])] >= 0;
    if (!inside) continue;
    auto p = [&](int a) {
      const Index i = face.nodes[static_cast<std::size_t>(a)];
      return Vec3(mesh.x[i], mesh.y[i], mesh.z[i]);
    };
    // Area of a (possibly warped) quad as two triangles over its 0-2 diagonal.
    double area = 0.5 * (p(1) - p(0)).cross(p(2) - p(0)).norm();
    if (face.num_nodes == 4) area += 0.5 * (p(2) - p(0)).cross(p(3) - p(0)).norm();
    for (int a = 0; a < face.num_nodes; ++a)
      weights[static_cast<std::size_t>(slot[static_cast<std::size_t>(face.nodes[a])])] += area / face.num_nodes;
    total += area;
  }
  if (!(total > 0.0)) std::fill(weights.begin(), weights.end(), 1.0);
  return weights;
}

ElasticSupport::ElasticSupport(const Mesh& mesh, std::vector<Index> nodes, std::vector<double> weights,
                               ElasticSupportParameters parameters, const std::string& name)
    : nodes_(std::move(nodes)), weights_(std::move(weights)), parameters_(parameters) {
  if (nodes_.empty()) throw InvalidParameter(name + ".node_set", "selects no node");
  if (weights_.size() != nodes_.size())
    throw InvalidParameter(
        name, std::to_string(weights_.size()) + " weights for " + std::to_string(nodes_.size()) + " nodes");
  const std::pair<const char*, double> values[] = {{"k_N_m", parameters_.stiffness},
                                                   {"k_rot_N_m_rad", parameters_.rotational_stiffness},
                                                   {"c_N_s_m", parameters_.damping},
                                                   {"c_rot_N_m_s_rad", parameters_.rotational_damping}};
  for (const auto& [key, value] : values)
    if (!(value >= 0.0 && std::isfinite(value)))
      throw InvalidParameter(name + "." + key, "must be finite and >= 0, got " + std::to_string(value));
  Vec3 centroid = Vec3::Zero();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Index i = nodes_[k];
    if (i < 0 || i >= mesh.num_nodes()) throw InvalidParameter(name, "node " + std::to_string(i) + " out of range");
    if (!(weights_[k] >= 0.0 && std::isfinite(weights_[k])))
      throw InvalidParameter(name, "weights must be finite and >= 0");
    weight_sum_ += weights_[k];
    centroid += weights_[k] * Vec3(mesh.x[i], mesh.y[i], mesh.z[i]);
  }
  if (!(weight_sum_ > 0.0)) throw InvalidParameter(name, "the weights sum to 0");
  centroid /= weight_sum_;
  Eigen::Matrix3d polar = Eigen::Matrix3d::Zero();
  arms_.resize(nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Index i = nodes_[k];
    arms_[k] = Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) - centroid;
    const Vec3& r = arms_[k];
    polar += weights_[k] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  // Pseudo-inverse: a set on one line (or one node) has no stiffness about it.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(polar);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int d = 0; d < 3; ++d) {
    const double lambda = eig.eigenvalues()[d];
    if (lambda > 1e-12 * largest && largest > 0.0)
      inverse_polar_ += eig.eigenvectors().col(d) * eig.eigenvectors().col(d).transpose() / lambda;
  }
}

void ElasticSupport::set_motion(const std::array<std::vector<double>, 3>& q, bool relative_to_reference,
                                const Mesh& mesh, Vec3& u, Vec3& theta) const {
  u.setZero();
  Vec3 moment = Vec3::Zero();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Index i = nodes_[k];
    Vec3 qi(q[0][i], q[1][i], q[2][i]);
    if (relative_to_reference) qi -= Vec3(mesh.x[i], mesh.y[i], mesh.z[i]);
    u += weights_[k] * qi;
    moment += weights_[k] * arms_[k].cross(qi);
  }
  u /= weight_sum_;
  theta = inverse_polar_ * moment;
}

void ElasticSupport::distribute(const Vec3& force, const Vec3& moment, std::array<std::vector<double>, 3>& f) const {
  const Vec3 spin = inverse_polar_ * moment;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Vec3 fi = weights_[k] / weight_sum_ * force + weights_[k] * spin.cross(arms_[k]);
    for (int c = 0; c < 3; ++c) f[c][nodes_[k]] += fi[c];
  }
}

double ElasticSupport::add_forces(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                                  const std::array<std::vector<double>, 3>& v,
                                  std::array<std::vector<double>, 3>& spring,
                                  std::array<std::vector<double>, 3>& damper) const {
  const ElasticSupportParameters& p = parameters_;
  Vec3 u, theta;
  set_motion(x, true, mesh, u, theta);
  distribute(-p.stiffness * u, -p.rotational_stiffness * theta, spring);
  if (p.damping > 0.0 || p.rotational_damping > 0.0) {
    Vec3 u_dot, theta_dot;
    set_motion(v, false, mesh, u_dot, theta_dot);
    distribute(-p.damping * u_dot, -p.rotational_damping * theta_dot, damper);
  }
  return 0.5 * p.stiffness * u.squaredNorm() + 0.5 * p.rotational_stiffness * theta.squaredNorm();
}

void ElasticSupport::anchored_motion(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                                     const std::array<std::vector<double>, 3>& v, const SupportAnchor& anchor, Vec3& u,
                                     Vec3& theta, Vec3& u_dot, Vec3& theta_dot) const {
  u.setZero();
  u_dot.setZero();
  Vec3 moment = Vec3::Zero(), moment_dot = Vec3::Zero();
  const Eigen::Matrix3d rt = anchor.rotation.transpose();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Index i = nodes_[k];
    const Vec3 xi(x[0][i], x[1][i], x[2][i]), reference(mesh.x[i], mesh.y[i], mesh.z[i]);
    const Vec3 d = rt * (xi - anchor.translation) - reference;  // R^T (x - (R X + T))
    const Vec3 frame_velocity = anchor.linear + anchor.angular.cross(xi - anchor.centre);
    const Vec3 d_dot = rt * (Vec3(v[0][i], v[1][i], v[2][i]) - frame_velocity);
    u += weights_[k] * d;
    u_dot += weights_[k] * d_dot;
    moment += weights_[k] * arms_[k].cross(d);
    moment_dot += weights_[k] * arms_[k].cross(d_dot);
  }
  u /= weight_sum_;
  u_dot /= weight_sum_;
  theta = inverse_polar_ * moment;
  theta_dot = inverse_polar_ * moment_dot;
}

double ElasticSupport::add_forces(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                                  const std::array<std::vector<double>, 3>& v, const SupportAnchor& anchor,
                                  std::array<std::vector<double>, 3>& spring,
                                  std::array<std::vector<double>, 3>& damper) const {
  const ElasticSupportParameters& p = parameters_;
  Vec3 u, theta, u_dot, theta_dot;
  anchored_motion(mesh, x, v, anchor, u, theta, u_dot, theta_dot);
  const Vec3 f_spring = -p.stiffness * u, spin_spring = inverse_polar_ * (-p.rotational_stiffness * theta);
  const Vec3 f_damper = -p.damping * u_dot, spin_damper = inverse_polar_ * (-p.rotational_damping * theta_dot);
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Vec3 fs = anchor.rotation * share(k, f_spring, spin_spring);
    const Vec3 fd = anchor.rotation * share(k, f_damper, spin_damper);
    for (int c = 0; c < 3; ++c) {
      spring[c][nodes_[k]] += fs[c];
      damper[c][nodes_[k]] += fd[c];
    }
  }
  return 0.5 * p.stiffness * u.squaredNorm() + 0.5 * p.rotational_stiffness * theta.squaredNorm();
}

SupportResultant ElasticSupport::resultant(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                                           const std::array<std::vector<double>, 3>& v,
                                           const SupportAnchor& anchor) const {
  const ElasticSupportParameters& p = parameters_;
  Vec3 u, theta, u_dot, theta_dot;
  anchored_motion(mesh, x, v, anchor, u, theta, u_dot, theta_dot);
  const Vec3 force = -p.stiffness * u - p.damping * u_dot;
  const Vec3 spin = inverse_polar_ * (-p.rotational_stiffness * theta - p.rotational_damping * theta_dot);
  SupportResultant out;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Index i = nodes_[k];
    const Vec3 f = anchor.rotation * share(k, force, spin);
    out.force += f;
    out.moment += Vec3(x[0][i], x[1][i], x[2][i]).cross(f);
  }
  return out;
}

double ElasticSupport::effective_frequency(const std::vector<double>& nodal_mass) const {
  // G = B M^-1 B^T with B_i = [w_i / W I; w_i J^-1 [r_i]x] (6 x 3 per node).
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Vec3& r = arms_[k];
    Eigen::Matrix3d cross;
    cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    Eigen::Matrix<double, 6, 3> B;
    B.topRows<3>() = weights_[k] / weight_sum_ * Eigen::Matrix3d::Identity();
    B.bottomRows<3>() = weights_[k] * inverse_polar_ * cross;
    G += B * B.transpose() / nodal_mass[static_cast<std::size_t>(nodes_[k])];
  }
  auto largest = [&G](double translational, double rotational) {
    Eigen::Matrix<double, 6, 1> root;
    root << Vec3::Constant(std::sqrt(translational)), Vec3::Constant(std::sqrt(rotational));
    const Eigen::Matrix<double, 6, 6> A = root.asDiagonal() * G * root.asDiagonal();
    return std::max(
        0.0,
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
  };
  const ElasticSupportParameters& p = parameters_;
  const double w_s = std::sqrt(largest(p.stiffness, p.rotational_stiffness));
  const double w_c = largest(p.damping, p.rotational_damping);
  return std::sqrt(w_s * w_s + 0.25 * w_c * w_c) + 0.5 * w_c;
}

}  // namespace cosim::fe
