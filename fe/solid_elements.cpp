#include "fe/solid_elements.hpp"

#include <Eigen/SVD>
#include <cstring>
#include <string>

#include "fe/error.hpp"

namespace cosim::fe {

Hex8Reference make_hex8_reference(const double X[8][3]) {
  Hex8Reference ref{};
  // b_a = (1/V0) int dN_a/dX dV = (1/V0) sum_q dN_a/dX(xi_q) det J(xi_q): the
  // integrand is a cofactor polynomial of degree <= 2 per parent coordinate, so the
  // 2x2x2 Gauss rule (weights 1) integrates it exactly.
  const double g = 1.0 / std::sqrt(3.0);
  for (int qp = 0; qp < 8; ++qp) {
    const double s[3] = {kHexParent[qp][0] * g, kHexParent[qp][1] * g, kHexParent[qp][2] * g};
    double dn[8][3];
    Mat3 jac = Mat3::Zero();  // dX/dxi
    for (int a = 0; a < 8; ++a) {
      const double* c = kHexParent[a];
      const double n0 = 1 + c[0] * s[0], n1 = 1 + c[1] * s[1], n2 = 1 + c[2] * s[2];
      dn[a][0] = c[0] * n1 * n2 / 8.0;
      dn[a][1] = c[1] * n0 * n2 / 8.0;
      dn[a][2] = c[2] * n0 * n1 / 8.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) jac(i, j) += X[a][i] * dn[a][j];
    }
    const double det = jac.determinant();
    ref.volume += det;
    if (det == 0.0) continue;
    const Mat3 inv = jac.inverse();  // dxi/dX
    for (int a = 0; a < 8; ++a)
      for (int j = 0; j < 3; ++j) {
        double dndx = 0.0;
        for (int m = 0; m < 3; ++m) dndx += dn[a][m] * inv(m, j);
        ref.grad[a][j] += dndx * det;
      }
  }
  if (!(ref.volume > 0.0)) return ref;
  ref.sum_grad_sq = 0.0;
  for (int a = 0; a < 8; ++a)
    for (int j = 0; j < 3; ++j) {
      ref.grad[a][j] /= ref.volume;
      ref.sum_grad_sq += ref.grad[a][j] * ref.grad[a][j];
    }
  // FB hourglass vectors: gamma_a = Gamma_a - (sum_b Gamma_b X_b) . b_a.
  for (int m = 0; m < 4; ++m) {
    double h[3] = {0, 0, 0};
    for (int b = 0; b < 8; ++b)
      for (int i = 0; i < 3; ++i) h[i] += kHourglassBase[m][b] * X[b][i];
    for (int a = 0; a < 8; ++a)
      ref.gamma[m][a] = kHourglassBase[m][a] - (h[0] * ref.grad[a][0] + h[1] * ref.grad[a][1] + h[2] * ref.grad[a][2]);
  }
  for (int a = 0; a < 8; ++a) {
    for (int j = 0; j < 3; ++j) ref.grad4[a][j] = ref.grad[a][j];
    ref.grad4[a][3] = 0.0;
    for (int m = 0; m < 4; ++m) ref.gamma_t[a][m] = ref.gamma[m][a];
  }
  // Local axes and half-lengths of the assumed-strain form: J0 = dX/dxi at xi = 0,
  // J0 = sum_a X_a (x) xi_a / 8; axes = U V^T of its SVD (the rotation of J0 = R S).
  Mat3 j0 = Mat3::Zero();
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) j0(i, j) += X[a][i] * kHexParent[a][j] / 8.0;
  const Eigen::JacobiSVD<Mat3> svd(j0, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3 rotation = svd.matrixU() * svd.matrixV().transpose();
  for (int i = 0; i < 3; ++i) {
    ref.half_length[i] = j0.col(i).norm();
    for (int c = 0; c < 3; ++c) ref.axes[i][c] = rotation(c, i);
  }
  return ref;
}

const char* to_string(HourglassForm form) {
  return form == HourglassForm::AssumedStrain ? "assumed-strain" : "flanagan-belytschko";
}

HourglassForm parse_hourglass_form(const char* name) {
  if (std::strcmp(name, "assumed-strain") == 0) return HourglassForm::AssumedStrain;
  if (std::strcmp(name, "flanagan-belytschko") == 0) return HourglassForm::FlanaganBelytschko;
  throw InvalidParameter("hourglass.form",
                         std::string("unknown form '") + name + "' (expected assumed-strain or flanagan-belytschko)");
}

Tet4Reference make_tet4_reference(const double X[4][3]) {
  Tet4Reference ref{};
  Mat3 edges;  // columns X1-X0, X2-X0, X3-X0
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) edges(i, j) = X[j + 1][i] - X[0][i];
  ref.volume = edges.determinant() / 6.0;
  if (!(ref.volume > 0.0)) return ref;
  // grad N_{1..3} are the rows of edges^-1; grad N_0 = -(sum of the others).
  const Mat3 inv = edges.inverse();
  for (int j = 0; j < 3; ++j) {
    ref.grad[0][j] = -(inv(0, j) + inv(1, j) + inv(2, j));
    for (int a = 1; a < 4; ++a) ref.grad[a][j] = inv(a - 1, j);
    for (int a = 0; a < 4; ++a) ref.grad_t[j][a] = ref.grad[a][j];
  }
  return ref;
}

}  // namespace cosim::fe
