#include "fe/rigid_cluster.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "state/state_archive.hpp"

namespace cosim::fe {

namespace {

// Inertia of a point mass m at r about the origin: m (|r|^2 I - r r^T).
Eigen::Matrix3d point_inertia(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

// exp([w]x) for the rotation vector w (Rodrigues' formula).
Eigen::Matrix3d rotation_of(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

void RigidCluster::initialize(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                              const std::array<std::vector<double>, 3>& v) {
  auto at = [](const std::array<std::vector<double>, 3>& a, Index i) {
    return Eigen::Vector3d(a[0][i], a[1][i], a[2][i]);
  };
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Index i : nodes_) centroid += at(x, i);
  centroid /= static_cast<double>(nodes_.size());
  const Eigen::Vector3d point = centroid + point_.offset;
  double m_nodes = 0.0;
  Eigen::Vector3d first_moment = point_.mass * point, momentum = Eigen::Vector3d::Zero();
  for (const Index i : nodes_) {
    m_nodes += mass[i];
    first_moment += mass[i] * at(x, i);
    momentum += mass[i] * at(v, i);
  }
  total_mass_ = m_nodes + point_.mass;
  centre_ = first_moment / total_mass_;
  const Eigen::Vector3d node_centre = (first_moment - point_.mass * point) / m_nodes;
  reference_.clear();
  Eigen::Matrix3d node_inertia = Eigen::Matrix3d::Zero();
  for (const Index i : nodes_) {
    reference_.push_back(at(x, i) - centre_);
    node_inertia += point_inertia(mass[i], reference_.back());
  }
  reference_point_ = point - centre_;
  inertia0_ = node_inertia + point_inertia(point_.mass, reference_point_) + point_.inertia;
  rotation_ = Eigen::Matrix3d::Identity();
  fit_motion(x, mass, v, node_centre, momentum / m_nodes);
}

void RigidCluster::restart_motion(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                                  const std::array<std::vector<double>, 3>& v) {
  double m_nodes = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero(), momentum = Eigen::Vector3d::Zero();
  for (const Index i : nodes_) {
    m_nodes += mass[i];
    first_moment += mass[i] * Eigen::Vector3d(x[0][i], x[1][i], x[2][i]);
    momentum += mass[i] * Eigen::Vector3d(v[0][i], v[1][i], v[2][i]);
  }
  fit_motion(x, mass, v, first_moment / m_nodes, momentum / m_nodes);
}

void RigidCluster::fit_motion(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                              const std::array<std::vector<double>, 3>& v, const Eigen::Vector3d& node_centre,
                              const Eigen::Vector3d& node_velocity) {
  // The rigid motion nearest the nodes' velocities (least squares, mass-weighted):
  // their mean velocity at their centre and w = I^-1 L about it; the point mass moves
  // with that field.
  Eigen::Matrix3d fit_inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d fit_momentum = Eigen::Vector3d::Zero();
  for (const Index i : nodes_) {
    const Eigen::Vector3d r = Eigen::Vector3d(x[0][i], x[1][i], x[2][i]) - node_centre;
    fit_inertia += point_inertia(mass[i], r);
    fit_momentum += mass[i] * r.cross(Eigen::Vector3d(v[0][i], v[1][i], v[2][i]) - node_velocity);
  }
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fit_inertia);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k) {
    const double lambda = eig.eigenvalues()[k];
    if (lambda > 1e-12 * largest)
      w += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(fit_momentum) / lambda);
  }
  velocity_ = node_velocity + w.cross(centre_ - node_centre);
  angular_velocity_ = w;
  // L = I_n w with I_n = R I_0 R^T (R is the identity at initialize()).
  angular_momentum_ = rotation_ * inertia0_ * rotation_.transpose() * w;
}

Eigen::Vector3d RigidCluster::solve_angular_velocity(const Eigen::Vector3d& L) const {
  // I_n = R I_0 R^T, so w = R I_0^-1 R^T L; directions without inertia (a line of nodes
  // and a point mass on it, turning about the line) take no angular velocity.
  const Eigen::Vector3d body = rotation_.transpose() * L;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia0_);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k) {
    const double lambda = eig.eigenvalues()[k];
    if (lambda > 1e-12 * largest) w += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(body) / lambda);
  }
  return rotation_ * w;
}

RigidCluster::StepEnergy RigidCluster::advance(const Eigen::Vector3d& F, const Eigen::Vector3d& M,
                                               const Eigen::Vector3d& gravity, double alpha, double dt_avg, double dt,
                                               std::vector<double>& target) {
  StepEnergy e;
  const double damp_minus = 1.0 - 0.5 * alpha * dt_avg, inv_damp_plus = 1.0 / (1.0 + 0.5 * alpha * dt_avg);
  // The point mass's velocity and own spin before the update (n-1/2).
  const Eigen::Vector3d r_point = rotation_ * reference_point_;
  const Eigen::Vector3d v_point_old = velocity_ + angular_velocity_.cross(r_point);
  const Eigen::Vector3d w_old = angular_velocity_;
  const Eigen::Vector3d v_old = velocity_;

  velocity_ = (damp_minus * velocity_ + dt_avg * F / total_mass_) * inv_damp_plus;
  angular_momentum_ = (damp_minus * angular_momentum_ + dt_avg * M) * inv_damp_plus;
  angular_velocity_ = solve_angular_velocity(angular_momentum_);

  const Eigen::Vector3d v_point_new = velocity_ + angular_velocity_.cross(r_point);
  const Eigen::Matrix3d own_inertia = rotation_ * point_.inertia * rotation_.transpose();
  e.point_kinetic = 0.5 * point_.mass * v_point_old.dot(v_point_new) + 0.5 * w_old.dot(own_inertia * angular_velocity_);
  e.gravity_work = point_.mass * gravity.dot(0.5 * (v_point_old + v_point_new)) * dt_avg;
  // alpha's work on the rigid motion: alpha m v_mid^2 + alpha w_mid . L_mid, over dt_avg.
  const Eigen::Vector3d v_mid = 0.5 * (v_old + velocity_), w_mid = 0.5 * (w_old + angular_velocity_);
  const Eigen::Matrix3d inertia_now = rotation_ * inertia0_ * rotation_.transpose();
  e.alpha_work = alpha * (total_mass_ * v_mid.squaredNorm() + w_mid.dot(inertia_now * w_mid)) * dt_avg;

  centre_ += dt * velocity_;
  rotation_ = rotation_of(dt * angular_velocity_) * rotation_;
  target.resize(3 * nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Eigen::Vector3d x = centre_ + rotation_ * reference_[k];
    for (int c = 0; c < 3; ++c) target[3 * k + static_cast<std::size_t>(c)] = x[c];
  }
  return e;
}

double RigidCluster::point_kinetic_energy() const {
  const Eigen::Vector3d v = velocity_ + angular_velocity_.cross(rotation_ * reference_point_);
  const Eigen::Matrix3d own_inertia = rotation_ * point_.inertia * rotation_.transpose();
  return 0.5 * point_.mass * v.squaredNorm() + 0.5 * angular_velocity_.dot(own_inertia * angular_velocity_);
}

void RigidCluster::visit_state(state::StateArchive& a) {
  a.dense("centre", centre_);
  a.dense("velocity", velocity_);
  a.dense("rotation", rotation_);
  a.dense("angular_momentum", angular_momentum_);
  a.dense("angular_velocity", angular_velocity_);
}

}  // namespace cosim::fe
