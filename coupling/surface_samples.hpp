#pragma once
// Sample points on a rigid shape's surface, in its body frame, each with the area it
// stands for: the slave side of rigid-rigid penalty contact (coupling/contact.hpp),
// where each point inside the master shape is a Winkler spring k_i = K_f A_i.
//
//   Ellipsoid  per face of the cube [-1, 1]^3, a grid mapped onto the surface by
//              fe::cube_to_ball (the boundary nodes of fe::make_ellipsoid_mesh), with
//              n = ceil(pi s / (2 h)) divisions along an in-face axis of semi-axis s
//              (a cube face spans a quarter of a great circle); a node's area is a
//              quarter of each adjacent grid quad's (0.5 |d1 x d2|, d the diagonals).
//   Box        per face a grid of ceil(2 h_i / h) divisions, trapezoidal weights
//              (a quarter of each adjacent cell).
//   Cylinder   side: ceil(2 pi r / h) (at least 3) columns x ceil(2 h_y / h) rows,
//              trapezoidal in the axial direction, exact cell areas r dtheta dy; caps:
//              a centre point and ceil(r / h) rings of ceil(2 pi rho / h) points, each
//              ring the annulus [rho - d/2, rho + d/2] clipped to [0, r] (areas sum
//              to pi r^2 exactly).
//   Mesh       each triangle split into m^2 congruent ones, m = ceil(longest edge / h),
//              a point at each centroid with area A / m^2 (midpoint rule).
//   Plane      infinite: no samples (sample_shape_surface returns false).
// Points on edges and seams appear once per face, each with that face's share, so
// the areas sum to the surface area (the faceted one for the ellipsoid, O(h^2) less
// than the exact).
//
// Half-symmetric models: with `half` set, only the half axis_value * sign >= 0 of the
// surface is kept; points on the plane (within 1e-9 of the shape's size) keep half
// their area, which makes the grids' trapezoidal rule that of the half surface.
#include <cstddef>
#include <vector>

#include "coupling/rigid_interface.hpp"
#include "rigid/shapes.hpp"

namespace cosim::coupling {

// Upper bound on the number of samples of one body (memory guard).
constexpr std::size_t kMaxSurfaceSamples = 2'000'000;

// SampleHalf and SurfaceSamples are declared in coupling/rigid_interface.hpp.
// Fills `out` (cleared first) with samples about `spacing` (m, > 0) apart. Returns
// false for a shape that cannot be sampled (a plane). Throws InvalidContactParameter
// ("sample_spacing_m") for a non-positive spacing or when more than
// kMaxSurfaceSamples points would be needed.
bool sample_shape_surface(const rigid::Shape& shape, double spacing, const SampleHalf& half, SurfaceSamples& out);

}  // namespace cosim::coupling
