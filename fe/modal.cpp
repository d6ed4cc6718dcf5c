#include "fe/modal.hpp"

#include <Spectra/SymEigsShiftSolver.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fe/error.hpp"
#include "fe/stiffness.hpp"

namespace cosim::fe {

const char* to_string(ModeKind kind) {
  switch (kind) {
    case ModeKind::Rigid: return "rigid";
    case ModeKind::Bending: return "bending";
    case ModeKind::Torsion: return "torsion";
    case ModeKind::Elongation: return "elongation";
  }
  return "";
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Eigen::VectorXd;

// y = (A - sigma I)^-1 x by a sparse LDL^T factorisation of A - sigma I (Eigen's
// SimplicialLDLT, AMD ordering): the operator interface Spectra's SymEigsShiftSolver
// expects (rows, cols, set_shift, perform_op; Spectra docs, SymEigsShiftSolver). A
// Cholesky-type factor without pivoting is enough: for sigma < 0 and A positive
// semi-definite, A - sigma I is positive definite.
class LdltShiftInvert {
 public:
  using Scalar = double;
  explicit LdltShiftInvert(const SparseMatrix& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix shifted = a_;
    for (Eigen::Index k = 0; k < shifted.rows(); ++k) shifted.coeffRef(k, k) -= sigma;
    ldlt_.compute(shifted);
    if (ldlt_.info() != Eigen::Success)
      throw Error("modal: the LDL^T factorisation of M^-1/2 K M^-1/2 - sigma I failed (sigma = " +
                  std::to_string(sigma) + " 1/s^2): zero pivot");
    // A negative pivot means K has a negative eigenvalue below sigma (it should be
    // positive semi-definite at the reference state): the lowest modes would be wrong.
    const double d_min = ldlt_.vectorD().minCoeff();
    if (!(d_min > 0.0))
      throw Error("modal: M^-1/2 K M^-1/2 - sigma I is not positive definite (smallest LDL^T pivot " +
                  std::to_string(d_min) + ", sigma = " + std::to_string(sigma) +
                  " 1/s^2): the stiffness is indefinite or singular beyond its rigid modes");
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const VectorXd> x(x_in, a_.rows());
    Eigen::Map<VectorXd> y(y_out, a_.rows());
    y.noalias() = ldlt_.solve(x);
  }

 private:
  const SparseMatrix& a_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt_;
};

struct EigenPairs {
  VectorXd values;          // ascending
  Eigen::MatrixXd vectors;  // orthonormal columns
  double shift = 0.0;
  int iterations = 0, operations = 0;
};

EigenPairs solve_dense(const SparseMatrix& a) {
  const Eigen::MatrixXd dense = a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(dense);
  if (solver.info() != Eigen::Success) throw Error("modal: dense symmetric eigensolver did not converge");
  return {solver.eigenvalues(), solver.eigenvectors(), 0.0, 0, 0};
}

EigenPairs solve_lanczos(const SparseMatrix& a, int nev, double sigma, const ModalOptions& options) {
  const Eigen::Index n = a.rows();
  Eigen::Index ncv = options.subspace > 0 ? options.subspace : std::max(2 * nev + 1, nev + 20);
  ncv = std::min<Eigen::Index>(std::max<Eigen::Index>(ncv, nev + 1), n);
  LdltShiftInvert op(a);
  Spectra::SymEigsShiftSolver<LdltShiftInvert> eigs(op, nev, ncv, sigma);  // factors here
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
               Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw Error("modal: shift-invert Lanczos did not converge to " + std::to_string(nev) + " modes in " +
                std::to_string(options.max_iterations) + " restarts (subspace " + std::to_string(ncv) +
                "); raise ModalOptions::max_iterations or subspace");
  return {eigs.eigenvalues(), eigs.eigenvectors(), sigma, static_cast<int>(eigs.num_iterations()),
          static_cast<int>(eigs.num_operations())};
}

// v / |v| with its largest component positive; components below 1e-9 (rounding of
// an exact zero) are set to +0 so that printed directions read (0, 1, 0).
Vec3 signed_unit(Vec3 v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (v[k] < 0.0) v = -v;
  v.normalize();
  for (int i = 0; i < 3; ++i)
    if (std::abs(v[i]) < 1e-9) v[i] = 0.0;
  return v.normalized();
}

// Rigid-motion fit per slice (see classify_mode_shape): mass, mean displacement and
// the rotation about the axis through the slice centroid.
struct SliceFit {
  std::vector<double> mass, inertia;  // M_s, sum m_i |r_i|^2
  std::vector<Vec3> mean;             // ubar_s
  std::vector<double> rotation;       // theta_s
};

// Slice index per node: slices are centred at s_min + k (s_max - s_min) / bins,
// k = 0..bins, so that the node planes of a structured mesh with `bins` layers fall
// each in its own slice however the coordinates round.
std::vector<int> slice_of_nodes(const Mesh& mesh, const Vec3& e, int bins, int& slices) {
  const Index n = mesh.num_nodes();
  std::vector<double> s(n);
  double lo = 0.0, hi = 0.0;
  for (Index i = 0; i < n; ++i) {
    s[i] = e.dot(Vec3(mesh.x[i], mesh.y[i], mesh.z[i]));
    lo = i == 0 ? s[i] : std::min(lo, s[i]);
    hi = i == 0 ? s[i] : std::max(hi, s[i]);
  }
  const double width = (hi - lo) / bins;
  slices = bins + 1;
  std::vector<int> out(n, 0);
  if (!(width > 0.0)) return out;
  for (Index i = 0; i < n; ++i) out[i] = std::clamp(static_cast<int>(std::lround((s[i] - lo) / width)), 0, bins);
  return out;
}

SliceFit fit_slices(const Mesh& mesh, const std::vector<double>& m, const Eigen::Ref<const VectorXd>& u, const Vec3& e,
                    const std::vector<int>& slice, int slices) {
  SliceFit f;
  f.mass.assign(slices, 0.0);
  f.inertia.assign(slices, 0.0);
  f.mean.assign(slices, Vec3::Zero());
  f.rotation.assign(slices, 0.0);
  std::vector<Vec3> centroid(slices, Vec3::Zero());
  std::vector<double> moment(slices, 0.0);
  const Index n = mesh.num_nodes();
  for (Index i = 0; i < n; ++i) {
    const int k = slice[i];
    f.mass[k] += m[i];
    centroid[k] += m[i] * Vec3(mesh.x[i], mesh.y[i], mesh.z[i]);
    f.mean[k] += m[i] * u.segment<3>(3 * i);
  }
  for (int k = 0; k < slices; ++k)
    if (f.mass[k] > 0.0) {
      centroid[k] /= f.mass[k];
      f.mean[k] /= f.mass[k];
    }
  for (Index i = 0; i < n; ++i) {
    const int k = slice[i];
    Vec3 r = Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) - centroid[k];
    r -= r.dot(e) * e;
    f.inertia[k] += m[i] * r.squaredNorm();
    // sum m r x u = sum m r x (u - ubar): the slice's translation adds nothing.
    moment[k] += m[i] * r.cross(Vec3(u.segment<3>(3 * i))).dot(e);
  }
  for (int k = 0; k < slices; ++k)
    if (f.inertia[k] > 0.0) f.rotation[k] = moment[k] / f.inertia[k];
  return f;
}

ModeShapeMeasures measures_from_fit(const SliceFit& f, const Vec3& e) {
  ModeShapeMeasures out;
  Eigen::Matrix3d transverse = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < f.mass.size(); ++k) {
    const double axial = f.mean[k].dot(e);
    const Vec3 t = f.mean[k] - axial * e;
    out.elongation += f.mass[k] * axial * axial;
    out.bending += f.mass[k] * t.squaredNorm();
    // M_s (theta_s r_s)^2 = theta_s^2 sum m_i |r_i|^2.
    out.torsion += f.rotation[k] * f.rotation[k] * f.inertia[k];
    transverse += f.mass[k] * t * t.transpose();
  }
  if (out.bending >= out.torsion && out.bending >= out.elongation) {
    out.kind = ModeKind::Bending;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(transverse);
    out.bending_direction = signed_unit(eig.eigenvectors().col(2));
  } else {
    out.kind = out.torsion >= out.elongation ? ModeKind::Torsion : ModeKind::Elongation;
  }
  return out;
}

void make_sign_unique(Eigen::Ref<VectorXd> phi) {
  Eigen::Index k = 0;
  phi.cwiseAbs().maxCoeff(&k);
  if (phi[k] < 0.0) phi = -phi;
}

// The global coordinate axis most normal to e (the first of x, y, z among ties), made
// exactly normal to e: the reference direction degenerate bending pairs are aligned with.
Vec3 reference_transverse_direction(const Vec3& e) {
  const Vec3 a = e.cwiseAbs();
  const double smallest = a.minCoeff();
  int pick = 0;
  while (a[pick] > smallest + 1e-6) ++pick;
  Vec3 d = Vec3::Unit(pick);
  d -= d.dot(e) * e;
  return d.normalized();
}

}  // namespace

Vec3 long_axis(const Mesh& mesh) {
  const Index n = mesh.num_nodes();
  if (n == 0) throw InvalidParameter("mesh", "has no nodes");
  Vec3 mean = Vec3::Zero();
  for (Index i = 0; i < n; ++i) mean += Vec3(mesh.x[i], mesh.y[i], mesh.z[i]);
  mean /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Index i = 0; i < n; ++i) {
    const Vec3 d = Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  return signed_unit(eig.eigenvectors().col(2));
}

ModeShapeMeasures classify_mode_shape(const Mesh& mesh, const std::vector<double>& nodal_mass,
                                      const Eigen::Ref<const VectorXd>& shape, const Vec3& axis, int bins) {
  const Index n = mesh.num_nodes();
  if (static_cast<Index>(nodal_mass.size()) != n || shape.size() != 3 * static_cast<Eigen::Index>(n))
    throw InvalidParameter(
        "shape", "expected " + std::to_string(n) + " nodal masses and " + std::to_string(3 * n) + " shape entries");
  if (bins < 1) throw InvalidParameter("length_bins", "must be >= 1, got " + std::to_string(bins));
  if (!(axis.norm() > 0.0) || !axis.allFinite()) throw InvalidParameter("axis", "must be a finite non-zero vector");
  const Vec3 e = axis.normalized();
  int slices = 0;
  const std::vector<int> slice = slice_of_nodes(mesh, e, bins, slices);
  return measures_from_fit(fit_slices(mesh, nodal_mass, shape, e, slice, slices), e);
}

ModalResult compute_modes(const Model& model, int count, ModalOptions options) {
  if (count < 1) throw InvalidParameter("count", "number of modes must be >= 1, got " + std::to_string(count));
  if (!(options.rigid_tolerance >= 0.0) || !std::isfinite(options.rigid_tolerance))
    throw InvalidParameter("rigid_tolerance", "must be finite and >= 0");
  if (!(options.shift <= 0.0) || !std::isfinite(options.shift))
    throw InvalidParameter("shift",
                           "must be finite and <= 0 1/s^2 (below the spectrum), got " + std::to_string(options.shift));
  if (options.length_bins < 0) throw InvalidParameter("length_bins", "must be >= 0 (0: automatic)");
  if (options.max_iterations < 1) throw InvalidParameter("max_iterations", "must be >= 1");
  if (!(options.tolerance > 0.0)) throw InvalidParameter("tolerance", "must be > 0");

  const Mesh& mesh = model.mesh();
  const Index n = mesh.num_nodes();
  const std::vector<double> mass = lumped_mass_vector(model);  // throws before initialize()
  const SparseMatrix K = assemble_reference_stiffness(model);

  // Free DOFs: neither a fixed component nor a prescribed (rigidly driven) node.
  const std::vector<unsigned char>& fixed = model.fixed_mask();
  std::vector<Eigen::Index> free_index(3 * static_cast<std::size_t>(n), -1), dof_of_free;
  for (Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if (!model.is_prescribed(i) && !(fixed[i] >> c & 1u)) {
        free_index[3 * i + c] = static_cast<Eigen::Index>(dof_of_free.size());
        dof_of_free.push_back(3 * static_cast<Eigen::Index>(i) + c);
      }
  const Eigen::Index nf = static_cast<Eigen::Index>(dof_of_free.size());
  if (count > nf)
    throw InvalidParameter("count", "asked for " + std::to_string(count) + " modes but the model has only " +
                                        std::to_string(nf) + " free DOFs");

  // A = M^-1/2 K M^-1/2 on the free DOFs (M diagonal, so K phi = w^2 M phi becomes
  // A y = w^2 y with y = M^1/2 phi).
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(K.nonZeros());
  for (Eigen::Index j = 0; j < K.outerSize(); ++j) {
    const Eigen::Index fj = free_index[j];
    if (fj < 0) continue;
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const Eigen::Index fi = free_index[it.row()];
      if (fi >= 0) triplets.emplace_back(fi, fj, it.value() / std::sqrt(mass[it.row()] * mass[j]));
    }
  }
  SparseMatrix A(nf, nf);
  A.setFromTriplets(triplets.begin(), triplets.end());
  A.makeCompressed();
  const double mean_diagonal = A.diagonal().mean();
  if (!(mean_diagonal > 0.0) || !std::isfinite(mean_diagonal))
    throw Error("modal: the stiffness has no positive diagonal on the free DOFs");
  // Rigid modes: w below rigid_tolerance times the scale of the spectrum.
  const double rigid_lambda = std::pow(options.rigid_tolerance, 2) * mean_diagonal;
  // The shift: slightly below the spectrum's bottom (0 for a free-free body). The
  // pivots of A - sigma I for the rigid directions are ~|sigma| against a rounding of
  // ~1e-16 mean diagonal, so any |sigma| >~ 1e-12 mean diagonal factors stably;
  // -1e-6 mean diagonal is of the order of the lowest elastic eigenvalue of slender
  // rubber meshes (1.4 lambda_1 for the 40 x 4 x 4 cantilever of the tests), which keeps
  // the wanted shift-inverted values 1 / (lambda - sigma) well apart: 33 solves for 12
  // modes there, against 46 at -1e-3 mean diagonal, with the same frequencies to 1e-10.
  const double sigma = options.shift != 0.0 ? options.shift : -1e-6 * mean_diagonal;

  EigenPairs pairs;
  std::vector<int> keep;  // indices into pairs of the returned modes
  int rigid_found = 0;
  for (int extra = options.include_rigid_modes ? 0 : 6;; extra += 6) {
    const Eigen::Index wanted = count + extra;
    const bool dense = wanted >= nf - 1;  // Spectra needs nev < ncv <= n
    pairs = dense ? solve_dense(A) : solve_lanczos(A, static_cast<int>(wanted), sigma, options);
    keep.clear();
    rigid_found = 0;
    for (Eigen::Index k = 0; k < pairs.values.size(); ++k) {
      const bool rigid = pairs.values[k] < rigid_lambda;
      rigid_found += rigid;
      if ((options.include_rigid_modes || !rigid) && static_cast<int>(keep.size()) < count)
        keep.push_back(static_cast<int>(k));
    }
    if (static_cast<int>(keep.size()) == count) break;
    if (dense)
      throw InvalidParameter("count", "asked for " + std::to_string(count) + " elastic modes but the model has " +
                                          std::to_string(pairs.values.size() - rigid_found) + " (" +
                                          std::to_string(rigid_found) + " rigid modes of " + std::to_string(nf) +
                                          " free DOFs)");
  }

  ModalResult result;
  result.free_dofs = nf;
  result.rigid_modes = rigid_found;
  result.shift = pairs.shift;
  result.iterations = pairs.iterations;
  result.operations = pairs.operations;
  result.axis = options.axis ? *options.axis : long_axis(mesh);
  if (!(result.axis.norm() > 0.0) || !result.axis.allFinite())
    throw InvalidParameter("axis", "must be a finite non-zero vector");
  result.axis.normalize();
  if (options.length_bins > 0) {
    result.length_bins = options.length_bins;
  } else {
    // About one slice per element length: h = (V / n_elements)^(1/3).
    double volume = 0.0;
    for (const Model::BlockData& b : model.block_data()) {
      for (const Hex8Reference& r : b.hex) volume += r.volume;
      for (const Tet4Reference& r : b.tet) volume += r.volume;
    }
    const double h = std::cbrt(volume / mesh.num_elements());
    double lo = 0.0, hi = 0.0;
    for (Index i = 0; i < n; ++i) {
      const double s = result.axis.dot(Vec3(mesh.x[i], mesh.y[i], mesh.z[i]));
      lo = i == 0 ? s : std::min(lo, s);
      hi = i == 0 ? s : std::max(hi, s);
    }
    result.length_bins = std::clamp(static_cast<int>(std::lround((hi - lo) / h)), 1, 100000);
  }

  const int m = count;
  result.shapes.setZero(3 * static_cast<Eigen::Index>(n), m);
  for (int k = 0; k < m; ++k) {
    const double lambda = pairs.values[keep[k]];
    const double w = std::sqrt(std::max(lambda, 0.0));
    result.angular_frequencies.push_back(w);
    result.frequencies_hz.push_back(w / (2.0 * std::numbers::pi));
    // phi = M^-1/2 y: phi^T M phi = y^T y = 1.
    for (Eigen::Index f = 0; f < nf; ++f)
      result.shapes(dof_of_free[f], k) = pairs.vectors(f, keep[k]) / std::sqrt(mass[dof_of_free[f]]);
    make_sign_unique(result.shapes.col(k));
  }

  const std::vector<double>& nodal_mass = model.nodal_mass();
  int slices = 0;
  const std::vector<int> slice = slice_of_nodes(mesh, result.axis, result.length_bins, slices);
  auto classify = [&](int k) {
    ModeShapeMeasures c =
        measures_from_fit(fit_slices(mesh, nodal_mass, result.shapes.col(k), result.axis, slice, slices), result.axis);
    if (pairs.values[keep[k]] < rigid_lambda) {
      c.kind = ModeKind::Rigid;
      c.bending_direction.setZero();
    }
    return c;
  };
  result.measures.resize(m);
  for (int k = 0; k < m; ++k) result.measures[k] = classify(k);

  // Degenerate bending pairs (a section with two equal principal stiffnesses, e.g. a
  // square): any rotation within the pair is an eigenbasis, and the solver returns an
  // arbitrary one. Rotate it so that the first bends along the coordinate axis most
  // normal to the long axis: maximise sum_s M_s (ubar_s . d)^2 over unit combinations,
  // a 2 x 2 eigenproblem; the rotation keeps the pair M-orthonormal.
  const Vec3 d = reference_transverse_direction(result.axis);
  for (int k = 0; k + 1 < m; ++k) {
    const double l0 = pairs.values[keep[k]], l1 = pairs.values[keep[k + 1]];
    if (result.measures[k].kind != ModeKind::Bending || result.measures[k + 1].kind != ModeKind::Bending ||
        std::abs(l1 - l0) > 1e-6 * std::max(std::abs(l0), rigid_lambda))
      continue;
    const SliceFit f0 = fit_slices(mesh, nodal_mass, result.shapes.col(k), result.axis, slice, slices);
    const SliceFit f1 = fit_slices(mesh, nodal_mass, result.shapes.col(k + 1), result.axis, slice, slices);
    Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
    for (int s = 0; s < slices; ++s) {
      const Eigen::Vector2d p(f0.mean[s].dot(d), f1.mean[s].dot(d));
      G += f0.mass[s] * p * p.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(G);
    const Eigen::Vector2d c = eig.eigenvectors().col(1);
    const VectorXd a = result.shapes.col(k), b = result.shapes.col(k + 1);
    result.shapes.col(k) = c[0] * a + c[1] * b;
    result.shapes.col(k + 1) = -c[1] * a + c[0] * b;
    for (int j : {k, k + 1}) {
      make_sign_unique(result.shapes.col(j));
      result.measures[j] = classify(j);
    }
    ++k;
  }
  for (const ModeShapeMeasures& c : result.measures) result.kinds.push_back(c.kind);
  return result;
}

}  // namespace cosim::fe
