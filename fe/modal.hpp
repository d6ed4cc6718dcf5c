#pragma once
// Modal analysis of an explicit Model about its reference state: the lowest modes of
//   K phi = w^2 M phi
// with the tangent stiffness of fe/stiffness.hpp (exactly the formulation the explicit
// solver integrates, hourglass control included) and the lumped mass the explicit
// solver uses, constrained DOFs (fixed components and prescribed nodes) removed. With
// a diagonal M the problem is the standard symmetric one A y = lambda y,
// A = M^-1/2 K M^-1/2, phi = M^-1/2 y, solved by shift-invert Lanczos (Spectra's
// SymEigsShiftSolver, an implicitly restarted Lanczos method as in ARPACK; Lehoucq,
// Sorensen & Yang, ARPACK Users' Guide, 1998, sec. 3.2) around a shift sigma slightly
// below 0, so that (A - sigma I) is positive definite and factors by LDL^T even for a
// free-free body, and the eigenvalues nearest sigma, the lowest, converge first.
//
// Each mode is classified as bending, torsion or elongation (or rigid) from its shape,
// by slicing the body along its long axis (see classify_mode_shape), like the paper's
// reading of the finger's first ten modes (bending, 5th and 10th torsional, 9th
// elongation).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fe/model.hpp"

namespace cosim::fe {

enum class ModeKind {
  Rigid,       // w below ModalOptions::rigid_tolerance (only with include_rigid_modes)
  Bending,     // slices translate across the axis
  Torsion,     // slices rotate about the axis
  Elongation,  // slices translate along the axis
};
const char* to_string(ModeKind kind);  // "rigid", "bending", "torsion", "elongation"

struct ModalOptions {
  // Keep modes with w < rigid_tolerance * sqrt(mean diagonal of M^-1 K) (rigid-body
  // motions of an under-constrained body) in the result, as kind Rigid. When false
  // they are dropped and `count` elastic modes are returned.
  bool include_rigid_modes = true;
  double rigid_tolerance = 1e-5;  // (-)
  // Shift sigma (1/s^2) of the shift-invert operator; 0 picks
  // -1e-6 * mean diagonal of M^-1 K (see compute_modes in modal.cpp). Must be <= 0
  // (below the spectrum of a positive semi-definite K).
  double shift = 0.0;
  // Long axis of the body for the classification; default: the principal axis of the
  // node cloud of largest extent (long_axis()).
  std::optional<Vec3> axis;
  int length_bins = 0;  // slices along the axis, 0: about one per element length
  // Lanczos controls: subspace size ncv (0: max(2 nev + 1, nev + 20), at most the
  // number of free DOFs), restarts, and Spectra's relative tolerance on the Ritz values.
  int subspace = 0;
  int max_iterations = 1000;
  double tolerance = 1e-10;
};

// How much of a mode shape is of each kind: sums over slices of the slice mass times
// the squared slice measure (m^2 kg per unit modal amplitude), see classify_mode_shape.
struct ModeShapeMeasures {
  double elongation = 0.0;                // mean axial displacement
  double bending = 0.0;                   // mean transverse displacement
  double torsion = 0.0;                   // rotation about the axis times the slice radius of gyration
  ModeKind kind = ModeKind::Bending;      // the largest of the three
  Vec3 bending_direction = Vec3::Zero();  // unit principal direction of the transverse
                                          // motion (bending modes), zero otherwise
};

struct ModalResult {
  std::vector<double> frequencies_hz;       // f = w / (2 pi), ascending (Hz)
  std::vector<double> angular_frequencies;  // w (rad/s), ascending
  // Mode shapes, one column per mode, 3n rows (DOF 3 * node + component), normalised
  // to phi^T M phi = 1 (m per sqrt(kg)), zero at constrained DOFs, signed so that the
  // component of largest magnitude is positive.
  Eigen::MatrixXd shapes;
  std::vector<ModeKind> kinds;
  std::vector<ModeShapeMeasures> measures;
  Vec3 axis = Vec3::UnitX();  // the classification axis used
  int length_bins = 0;        // the slices used
  Index free_dofs = 0;        // DOFs left after removing the constrained ones
  int rigid_modes = 0;        // modes found below the rigid tolerance (kept or dropped)
  double shift = 0.0;         // sigma used (1/s^2); 0 when the dense solver ran
  int iterations = 0;         // Lanczos restarts (0 for the dense solver)
  int operations = 0;         // shift-invert solves
};

// The `count` lowest modes of the model at its reference state. Requires
// model.initialize() (for the lumped mass). Throws InvalidParameter("count", ...) for
// count < 1 or count above the free DOFs (or above the elastic modes when rigid modes
// are dropped), InvalidParameter for bad options, Error when the factorisation fails
// or the Lanczos iteration does not converge. Problems too small for Lanczos
// (count >= free DOFs - 1) are solved densely.
ModalResult compute_modes(const Model& model, int count, ModalOptions options = {});

// Unit principal axis of the node cloud with the largest second moment (the long
// axis of a slender body), signed so that its largest component is positive.
Vec3 long_axis(const Mesh& mesh);

// Classification of one shape (3n, DOF 3 * node + component) of a body with nodal
// masses `nodal_mass` (n): nodes are binned into `bins` slices along the unit `axis`
// e; per slice s with mass M_s, centroid c_s and nodes i,
//   elongation  a_s = ubar_s . e,                 ubar_s = sum m_i u_i / M_s
//   bending     t_s = ubar_s - a_s e
//   torsion     theta_s r_s,  theta_s = sum m_i ((X_i - c_s) x u_i) . e / sum m_i |r_i|^2,
//               r_i the part of X_i - c_s normal to e and r_s = sqrt(sum m_i |r_i|^2 / M_s)
//               the slice radius of gyration,
// i.e. the least-squares rigid motion of each slice; the kind with the largest
// sum_s M_s (measure_s)^2 wins (these are the slices' rigid-body kinetic energies per
// w^2 / 2).
ModeShapeMeasures classify_mode_shape(const Mesh& mesh, const std::vector<double>& nodal_mass,
                                      const Eigen::Ref<const Eigen::VectorXd>& shape, const Vec3& axis, int bins);

}  // namespace cosim::fe
