#pragma once
// A set of nodes that moves as one rigid body together with a concentrated mass that
// has an offset and a rotary inertia of its own: a weight clamped to a beam's end, a
// sensor housing (LS-DYNA *CONSTRAINED_NODAL_RIGID_BODY with *ELEMENT_INERTIA).
//
// Each step (fe/model.hpp's central difference, same dt_avg and alpha form):
//   F_n = sum_i f_i + m_p g,   M_n = sum_i (x_i - x_c) x f_i + (x_p - x_c) x m_p g
// (f_i = f_ext - f_int of node i, gravity on the nodes included), then
//   v_c,n+1/2 = ((1 - alpha dt_avg / 2) v_c,n-1/2 + dt_avg F_n / m) / (1 + alpha dt_avg / 2)
//   L_n+1/2   = ((1 - alpha dt_avg / 2) L_n-1/2 + dt_avg M_n) / (1 + alpha dt_avg / 2)
//   w_n+1/2   = I_n^-1 L_n+1/2,   I_n = R_n I_0 R_n^T
//   x_c,n+1 = x_c,n + dt v_c,n+1/2,   R_n+1 = exp(dt [w_n+1/2]x) R_n   (Rodrigues)
// with m the nodes' lumped masses plus m_p, I_0 the inertia about the cluster's centre
// of mass at t = 0 (nodes as point masses, the point mass by the parallel-axis theorem,
// plus its own rotary inertia). The nodes are then put at x_c + R r_i: they move
// rigidly, so the cluster adds no stiffness and the stable step stays the elements'.
// Without moments L is constant to rounding (the free rigid body's angular momentum).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fe/mesh.hpp"

namespace cosim::state {
class StateArchive;
}

namespace cosim::fe {

// The concentrated mass of a cluster, in the world frame at t = 0.
struct ClusterMass {
  double mass = 0.0;                                  // kg
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();   // centre relative to the nodes' centroid (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about its own centre (kg m^2)
};

class RigidCluster {
 public:
  RigidCluster(std::vector<Index> nodes, ClusterMass mass) : nodes_(std::move(nodes)), point_(mass) {}
  const std::vector<Index>& nodes() const { return nodes_; }
  const ClusterMass& point_mass() const { return point_; }

  // From the nodes' positions, lumped masses and velocities at t = 0: the centre of
  // mass, the inertia, and the rigid motion that fits the velocities best (the
  // centre's velocity and w = I^-1 L, so momentum and angular momentum are kept).
  void initialize(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                  const std::array<std::vector<double>, 3>& v);
  // A new start from the current pose (after an equilibrium stage): keeps the centre,
  // orientation and inertia, and takes the rigid motion that fits the nodes'
  // velocities best, as initialize() does.
  void restart_motion(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                      const std::array<std::vector<double>, 3>& v);

  // Multiplies the rigid motion (velocity, angular momentum and velocity) by `factor`:
  // a relaxation's velocity scaling (Model::scale_velocities).
  void scale_motion(double factor) {
    velocity_ *= factor;
    angular_momentum_ *= factor;
    angular_velocity_ *= factor;
  }

  // One step: `force(i, c)` gives f_ext - f_int of node nodes()[k] component c at t_n;
  // writes the nodes' positions at t_n+1 into `target` (3 per node). Returns the point
  // mass's contributions over the step: its kinetic energy (1/2 m v- . v+ form, like
  // the nodes), the work of its gravity and of alpha on the whole cluster.
  struct StepEnergy {
    double point_kinetic = 0.0, gravity_work = 0.0, alpha_work = 0.0;
  };
  template <typename Force>
  StepEnergy step(const Force& force, const Eigen::Vector3d& gravity, double alpha, double dt_avg, double dt,
                  std::vector<double>& target) {
    Eigen::Vector3d F = point_.mass * gravity, M = (position_point() - centre_).cross(point_.mass * gravity);
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const Eigen::Vector3d f(force(k, 0), force(k, 1), force(k, 2));
      F += f;
      M += (rotation_ * reference_[k]).cross(f);
    }
    return advance(F, M, gravity, alpha, dt_avg, dt, target);
  }

  // Kinetic energy of the point mass alone (translation and own rotation), at v_n-1/2.
  double point_kinetic_energy() const;
  // Angular momentum about the centre of mass (world, at n-1/2) and the centre.
  const Eigen::Vector3d& angular_momentum() const { return angular_momentum_; }
  const Eigen::Vector3d& centre() const { return centre_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& angular_velocity() const { return angular_velocity_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }
  double total_mass() const { return total_mass_; }

  void visit_state(state::StateArchive& archive);

 private:
  StepEnergy advance(const Eigen::Vector3d& F, const Eigen::Vector3d& M, const Eigen::Vector3d& gravity, double alpha,
                     double dt_avg, double dt, std::vector<double>& target);
  Eigen::Vector3d position_point() const { return centre_ + rotation_ * reference_point_; }
  Eigen::Vector3d solve_angular_velocity(const Eigen::Vector3d& L) const;
  void fit_motion(const std::array<std::vector<double>, 3>& x, const std::vector<double>& mass,
                  const std::array<std::vector<double>, 3>& v, const Eigen::Vector3d& node_centre,
                  const Eigen::Vector3d& node_velocity);

  std::vector<Index> nodes_;
  ClusterMass point_;
  std::vector<Eigen::Vector3d> reference_;  // node positions about the centre at t = 0
  Eigen::Vector3d reference_point_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia0_ = Eigen::Matrix3d::Zero();  // about the centre, t = 0 axes
  double total_mass_ = 0.0;
  // State: centre (t_n), its velocity (n-1/2), orientation (t_n), angular momentum and
  // velocity (n-1/2).
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero(), velocity_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angular_momentum_ = Eigen::Vector3d::Zero(), angular_velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace cosim::fe
