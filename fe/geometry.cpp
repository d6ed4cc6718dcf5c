#include "fe/geometry.hpp"

#include <algorithm>

namespace cosim::fe {

namespace {
// Parent coordinates of the C3D8 nodes.
constexpr double kXi[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                              {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
}  // namespace

double hex8_volume(const double p[8][3]) {
  const double g = 1.0 / std::sqrt(3.0);
  double volume = 0.0;
  for (int q = 0; q < 8; ++q) {
    const double s[3] = {kXi[q][0] * g, kXi[q][1] * g, kXi[q][2] * g};
    double jac[3][3] = {};
    for (int a = 0; a < 8; ++a) {
      const double n0 = 1 + kXi[a][0] * s[0], n1 = 1 + kXi[a][1] * s[1], n2 = 1 + kXi[a][2] * s[2];
      const double dn[3] = {kXi[a][0] * n1 * n2 / 8, kXi[a][1] * n0 * n2 / 8, kXi[a][2] * n0 * n1 / 8};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) jac[i][j] += p[a][i] * dn[j];
    }
    const double det = jac[0][0] * (jac[1][1] * jac[2][2] - jac[1][2] * jac[2][1]) -
                       jac[0][1] * (jac[1][0] * jac[2][2] - jac[1][2] * jac[2][0]) +
                       jac[0][2] * (jac[1][0] * jac[2][1] - jac[1][1] * jac[2][0]);
    volume += det;  // Gauss weights are 1
  }
  return volume;
}

double tet4_max_face_area(const double p[4][3]) {
  double largest = 0.0;
  for (const auto& f : kTetFaces) largest = std::max(largest, triangle_area(p[f[0]], p[f[1]], p[f[2]]));
  return largest;
}

}  // namespace cosim::fe
