#pragma once
// Small geometric helpers on fixed-size node arrays p[n][3] (m). Free functions, no
// mesh knowledge, so element kernels and the time-step study share them.
#include <cmath>

namespace cosim::fe {

inline void sub3(const double* a, const double* b, double* out) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
inline void cross3(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm3(const double* a) { return std::sqrt(dot3(a, a)); }

// Area of the (possibly non-planar) quad p0 p1 p2 p3: half the norm of the cross
// product of its diagonals, exact for planar quads.
inline double quad_area(const double* p0, const double* p1, const double* p2, const double* p3) {
  double d1[3], d2[3], n[3];
  sub3(p2, p0, d1);
  sub3(p3, p1, d2);
  cross3(d1, d2, n);
  return 0.5 * norm3(n);
}
inline double triangle_area(const double* p0, const double* p1, const double* p2) {
  double e1[3], e2[3], n[3];
  sub3(p1, p0, e1);
  sub3(p2, p0, e2);
  cross3(e1, e2, n);
  return 0.5 * norm3(n);
}

// Signed volume of the tetrahedron p0..p3 (positive for the C3D4 node order).
inline double tet4_volume(const double p[4][3]) {
  double a[3], b[3], c[3], n[3];
  sub3(p[1], p[0], a);
  sub3(p[2], p[0], b);
  sub3(p[3], p[0], c);
  cross3(a, b, n);
  return dot3(n, c) / 6.0;
}

// Faces of the hex in C3D8 order, each listed with outward right-hand normal.
inline constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                        {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
// Faces of the tet in C3D4 order, outward normals.
inline constexpr int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};

// Volume of the trilinear hex p0..p7 (C3D8 order). det J of the trilinear map has
// degree <= 2 in each parent coordinate, so 2x2x2 Gauss quadrature is exact.
double hex8_volume(const double p[8][3]);

// Largest face area of a hex (C3D8 order). Inline: it is on the hot path of the
// stable time step. Compares squared areas (|d1 x d2|^2 / 4), one square root.
inline double hex8_max_face_area(const double p[8][3]) {
  double largest = 0.0;
  for (const auto& f : kHexFaces) {
    double d1[3], d2[3], n[3];
    sub3(p[f[2]], p[f[0]], d1);
    sub3(p[f[3]], p[f[1]], d2);
    cross3(d1, d2, n);
    const double a2 = dot3(n, n);
    largest = a2 > largest ? a2 : largest;
  }
  return 0.5 * std::sqrt(largest);
}
// Largest face area of a tet.
double tet4_max_face_area(const double p[4][3]);

// Component-major variants (x[c][a], component c of node a) for the element kernels.
[[gnu::always_inline]] inline double hex8_max_face_area(const double x[3][8]) {
  double largest = 0.0;
  for (const auto& f : kHexFaces) {
    double d1[3], d2[3], n[3];
    for (int c = 0; c < 3; ++c) {
      d1[c] = x[c][f[2]] - x[c][f[0]];
      d2[c] = x[c][f[3]] - x[c][f[1]];
    }
    cross3(d1, d2, n);
    const double a2 = dot3(n, n);
    largest = a2 > largest ? a2 : largest;
  }
  return 0.5 * std::sqrt(largest);
}
inline double tet4_max_face_area(const double x[3][4]) {
  double largest = 0.0;
  for (const auto& f : kTetFaces) {
    double e1[3], e2[3], n[3];
    for (int c = 0; c < 3; ++c) {
      e1[c] = x[c][f[1]] - x[c][f[0]];
      e2[c] = x[c][f[2]] - x[c][f[0]];
    }
    cross3(e1, e2, n);
    const double a2 = dot3(n, n);
    largest = a2 > largest ? a2 : largest;
  }
  return 0.5 * std::sqrt(largest);
}

}  // namespace cosim::fe
