#pragma once
// Rig boundary conditions beside the fixed constraint (fe::Model uses them):
//
// Released supports. Nodes held in place (velocity zero) until `start`, then let go
// over `duration` T: the support's reaction r_0 at the start (per node) fades to zero
// as s(t) r_0 with the half-cosine
//   s(t) = 1 (t < start),  (1 + cos(pi tau / T)) / 2 (tau = t - start in [0, T]),  0 after;
// T = 0 lets go at once at `start` (then the node steps exactly as a free one).
//
// Elastic supports. A node set's mean motion tied to the ground through springs and
// dashpots, as a distributing coupling (the RBE3 / *CONSTRAINED_INTERPOLATION form):
// with weights w_i, W = sum w_i, r_i the reference position from the weighted
// centroid and u_i the displacement,
//   u     = sum w_i u_i / W                        (the set's translation)
//   theta = J^-1 sum w_i r_i x u_i,  J = sum w_i (|r_i|^2 I - r_i r_i^T)   (small rotation)
// (theta is the weighted least-squares fit of u_i = u + theta x r_i), reaction
//   F = -k u - c u_dot,  M = -k_rot theta - c_rot theta_dot,
// distributed back as f_i = w_i / W F + w_i (J^-1 M) x r_i (which sums to F and whose
// moment about the centroid is M). Small rotation: r_i are reference positions.
// Stiffnesses and dampings are isotropic (one scalar each). A set whose nodes lie in
// one line has a singular J about that line: its rotational coupling is left out in
// that direction (pseudo-inverse).
// Anchored to a moving frame (a rigid body's, SupportAnchor): the springs tie the set
// to its reference carried by the frame's motion x -> R X + T. The displacements and
// velocities are taken relative to it in the frame's axes,
//   d_i = R^T (x_i - (R X_i + T)),  d_i' = R^T (v_i - v_frame(x_i)),
// the same law gives the local forces, and they act as R f_i (so a rotation of the
// frame by any angle turns the support with it; the set's rotation relative to the
// frame stays small). The frame takes the opposite forces (resultant()).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fe/mesh.hpp"

namespace cosim::fe {

using Vec3 = Eigen::Vector3d;

// s(t) of a release (see above), in [0, 1].
double release_hold_fraction(double start, double duration, double t);

struct ElasticSupportParameters {
  double stiffness = 0.0;             // k (N/m), >= 0
  double rotational_stiffness = 0.0;  // k_rot (N m/rad), >= 0
  double damping = 0.0;               // c (N s/m), >= 0
  double rotational_damping = 0.0;    // c_rot (N m s/rad), >= 0
};

// Weights of a distributing coupling over `nodes`: each node's share of the area of
// the boundary faces that lie wholly in the set (a clamp face: its tributary area),
// or equal weights (1) when the set holds no whole boundary face.
std::vector<double> support_weights(const Mesh& mesh, const std::vector<Index>& nodes);

// The frame an elastic support is tied to, now: reference positions X go to
// rotation X + translation; velocity field linear + angular x (x - centre).
struct SupportAnchor {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 linear = Vec3::Zero(), angular = Vec3::Zero(), centre = Vec3::Zero();
};

// The support's forces on its set summed: force (N) and moment about the world
// origin (N m); the frame takes the opposite.
struct SupportResultant {
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
};

class ElasticSupport {
 public:
  // Throws InvalidParameter(name, ...) for an empty set, a negative or non-finite
  // parameter, or weights that do not match the nodes or sum to 0.
  ElasticSupport(const Mesh& mesh, std::vector<Index> nodes, std::vector<double> weights,
                 ElasticSupportParameters parameters, const std::string& name);

  const std::vector<Index>& nodes() const { return nodes_; }
  const ElasticSupportParameters& parameters() const { return parameters_; }

  // Adds the springs' forces (at displacements x - X) into `spring` and the dashpots'
  // (at velocities v) into `damper` on the set's nodes; returns the springs' stored
  // energy 1/2 k |u|^2 + 1/2 k_rot |theta|^2 (J). No allocation.
  double add_forces(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                    const std::array<std::vector<double>, 3>& v, std::array<std::vector<double>, 3>& spring,
                    std::array<std::vector<double>, 3>& damper) const;
  // The same, tied to a moving frame (see above).
  double add_forces(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                    const std::array<std::vector<double>, 3>& v, const SupportAnchor& anchor,
                    std::array<std::vector<double>, 3>& spring, std::array<std::vector<double>, 3>& damper) const;
  // The resultant of the springs' and dashpots' forces on the set at (x, v), tied to
  // `anchor`, without distributing them (what the frame must take, reversed). No
  // allocation.
  SupportResultant resultant(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                             const std::array<std::vector<double>, 3>& v, const SupportAnchor& anchor) const;

  // The support's effective highest angular frequency (rad/s) for the stable step: the
  // coupling adds K_s = B^T diag(k, k_rot) B to the stiffness (B maps the nodal
  // displacements to (u, theta)), whose largest eigenvalue against the lumped mass is
  // that of the 6 x 6 diag(k)^1/2 B M^-1 B^T diag(k)^1/2 (w_s^2), and likewise the
  // dashpots' w_c = lambda_max(diag(c)^1/2 B M^-1 B^T diag(c)^1/2). As for a damped
  // SDOF (Belytschko, Liu & Moran 2000, eq. 6.2.29) the critical step is
  // 2 / w_s (sqrt(1 + zeta^2) - zeta) with zeta w_s = w_c / 2, i.e. 2 / w_eff with
  //   w_eff = sqrt(w_s^2 + (w_c / 2)^2) + w_c / 2
  // (a dashpot alone: dt < 2 m / c).
  double effective_frequency(const std::vector<double>& nodal_mass) const;

 private:
  // (u, theta) of nodal vectors q (displacements or velocities) of the set.
  void set_motion(const std::array<std::vector<double>, 3>& q, bool relative_to_reference, const Mesh& mesh, Vec3& u,
                  Vec3& theta) const;
  void distribute(const Vec3& force, const Vec3& moment, std::array<std::vector<double>, 3>& f) const;
  // Anchored: (u, theta) of the displacements relative to the frame and of the
  // relative velocities, in the frame's axes.
  void anchored_motion(const Mesh& mesh, const std::array<std::vector<double>, 3>& x,
                       const std::array<std::vector<double>, 3>& v, const SupportAnchor& anchor, Vec3& u, Vec3& theta,
                       Vec3& u_dot, Vec3& theta_dot) const;
  // Node k's share of a local (force, moment) pair: w_k / W F + w_k (J^-1 M) x r_k.
  Vec3 share(std::size_t k, const Vec3& force, const Vec3& spin) const {
    return weights_[k] / weight_sum_ * force + weights_[k] * spin.cross(arms_[k]);
  }

  std::vector<Index> nodes_;
  std::vector<double> weights_;
  std::vector<Vec3> arms_;  // r_i from the weighted centroid (reference)
  double weight_sum_ = 0.0;
  Eigen::Matrix3d inverse_polar_ = Eigen::Matrix3d::Zero();  // J^-1 (pseudo-inverse)
  ElasticSupportParameters parameters_;
};

}  // namespace cosim::fe
