#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fe/error.hpp"
#include "fe/geometry.hpp"
#include "fe/mesh.hpp"
#include "fe/mesh_generators.hpp"

using namespace cosim::fe;

namespace {

void point(const Mesh& mesh, Index n, double* p) {
  p[0] = mesh.x[n];
  p[1] = mesh.y[n];
  p[2] = mesh.z[n];
}

double face_area(const Mesh& mesh, const BoundaryFace& face) {
  double p[4][3];
  for (int a = 0; a < face.num_nodes; ++a) point(mesh, face.nodes[a], p[a]);
  return face.num_nodes == 4 ? quad_area(p[0], p[1], p[2], p[3]) : triangle_area(p[0], p[1], p[2]);
}

double total_area(const Mesh& mesh, const BoundarySurface& surface) {
  double area = 0.0;
  for (const auto& face : surface.faces) area += face_area(mesh, face);
  return area;
}

// Volume enclosed by the boundary from the divergence theorem, V = 1/3 sum over
// triangles of (centroid . area vector); quads are split into (0,1,2) + (0,2,3). Exact
// for the tet boundary, and for planar quads; positive only if every normal points out.
double enclosed_volume(const Mesh& mesh, const BoundarySurface& surface) {
  double volume = 0.0;
  for (const auto& face : surface.faces) {
    for (int t = 0; t + 2 < face.num_nodes; ++t) {
      double p0[3], p1[3], p2[3], e1[3], e2[3], n[3];
      point(mesh, face.nodes[0], p0);
      point(mesh, face.nodes[t + 1], p1);
      point(mesh, face.nodes[t + 2], p2);
      sub3(p1, p0, e1);
      sub3(p2, p0, e2);
      cross3(e1, e2, n);  // twice the area vector
      const double centroid[3] = {(p0[0] + p1[0] + p2[0]) / 3, (p0[1] + p1[1] + p2[1]) / 3,
                                  (p0[2] + p1[2] + p2[2]) / 3};
      volume += dot3(centroid, n) / 6.0;
    }
  }
  return volume;
}

}  // namespace

TEST(Boundary, SingleHexHasSixOutwardFaces) {
  const Mesh mesh = make_box_mesh({.origin = {1, 2, 3}, .lx = 2, .ly = 3, .lz = 4});
  const BoundarySurface surface = extract_boundary(mesh);
  ASSERT_EQ(surface.faces.size(), 6u);
  EXPECT_EQ(surface.nodes, (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7}));
  for (std::size_t f = 0; f < 6; ++f) {
    EXPECT_EQ(surface.faces[f].num_nodes, 4);
    EXPECT_EQ(surface.faces[f].element, 0);
    // Local face order and node order of kHexFaces are kept.
    for (int a = 0; a < 4; ++a) EXPECT_EQ(surface.faces[f].nodes[a], mesh.blocks[0].connectivity[kHexFaces[f][a]]);
  }
  EXPECT_NEAR(total_area(mesh, surface), 2 * (2 * 3 + 3 * 4 + 2 * 4), 1e-12);
  EXPECT_NEAR(enclosed_volume(mesh, surface), 24.0, 1e-12);
}

TEST(Boundary, BoxFacesCountAreaAndOrientation) {
  const int nx = 3, ny = 2, nz = 4;
  const double lx = 0.3, ly = 0.2, lz = 0.5;
  const Mesh mesh = make_box_mesh({.lx = lx, .ly = ly, .lz = lz, .nx = nx, .ny = ny, .nz = nz});
  const BoundarySurface surface = extract_boundary(mesh);
  EXPECT_EQ(surface.faces.size(), static_cast<std::size_t>(2 * (nx * ny + ny * nz + nx * nz)));
  EXPECT_EQ(surface.nodes.size(),
            static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1)));
  EXPECT_TRUE(std::is_sorted(surface.nodes.begin(), surface.nodes.end()));
  EXPECT_NEAR(total_area(mesh, surface), 2 * (lx * ly + ly * lz + lx * lz), 1e-12);
  // All normals outward: the divergence theorem gives back +volume (a flipped face
  // would change it by twice its contribution).
  EXPECT_NEAR(enclosed_volume(mesh, surface), lx * ly * lz, 1e-12);
  // Each face's normal points away from its element's centre.
  for (const auto& face : surface.faces) {
    double p0[3], p1[3], p2[3], e1[3], e2[3], n[3], centre[3] = {0, 0, 0};
    point(mesh, face.nodes[0], p0);
    point(mesh, face.nodes[1], p1);
    point(mesh, face.nodes[2], p2);
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(e1, e2, n);
    const Index* element = mesh.blocks[0].element_nodes(face.element);
    for (int a = 0; a < 8; ++a) {
      double p[3];
      point(mesh, element[a], p);
      for (int c = 0; c < 3; ++c) centre[c] += p[c] / 8;
    }
    double outward[3];
    sub3(p0, centre, outward);
    EXPECT_GT(dot3(n, outward), 0.0);
  }
}

TEST(Boundary, OrderIsByElementThenLocalFaceAndDeterministic) {
  const Mesh mesh = make_ellipsoid_mesh({1, 2, 3}, 4);
  const BoundarySurface a = extract_boundary(mesh), b = extract_boundary(mesh);
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (std::size_t f = 0; f < a.faces.size(); ++f) {
    EXPECT_EQ(a.faces[f].nodes, b.faces[f].nodes);
    EXPECT_EQ(a.faces[f].element, b.faces[f].element);
    if (f > 0) {
      EXPECT_LE(a.faces[f - 1].element, a.faces[f].element);
    }
  }
  // The boundary of the ellipsoid is exactly its "surface" node set.
  EXPECT_EQ(a.nodes, mesh.node_sets.at("surface"));
  EXPECT_EQ(a.faces.size(), 6u * 4 * 4);
}

TEST(Boundary, TwoTetsSharingAFace) {
  Mesh mesh;
  mesh.add_node(0, 0, 0);
  mesh.add_node(1, 0, 0);
  mesh.add_node(0, 1, 0);
  mesh.add_node(0, 0, 1);
  mesh.add_node(0, 0, -1);
  ElementBlock tets;
  tets.name = "tets";
  tets.type = ElementType::Tet4;
  tets.connectivity = {0, 1, 2, 3, 0, 2, 1, 4};  // share triangle 0-1-2
  mesh.blocks.push_back(tets);
  mesh.validate();
  const BoundarySurface surface = extract_boundary(mesh);
  ASSERT_EQ(surface.faces.size(), 6u);
  for (const auto& face : surface.faces) {
    EXPECT_EQ(face.num_nodes, 3);
    EXPECT_EQ(face.nodes[3], -1);
  }
  EXPECT_EQ(surface.nodes, (std::vector<Index>{0, 1, 2, 3, 4}));
  EXPECT_NEAR(enclosed_volume(mesh, surface), 2.0 / 6.0, 1e-15);
}

TEST(Boundary, HexQuadNeverMatchesTetTriangle) {
  // A tet standing on three nodes of the hex's top face: the triangle lies inside the
  // quad but is not the same face, so both stay on the boundary (6 + 4 faces).
  Mesh mesh = make_box_mesh({});
  const Index apex = mesh.add_node(0.5, 0.5, 2.0);
  ElementBlock tet;
  tet.name = "tet";
  tet.type = ElementType::Tet4;
  tet.connectivity = {4, 5, 6, apex};
  mesh.blocks.push_back(tet);
  mesh.validate();
  const BoundarySurface surface = extract_boundary(mesh);
  ASSERT_EQ(surface.faces.size(), 10u);
  int quads = 0, triangles = 0;
  for (const auto& face : surface.faces) (face.num_nodes == 4 ? quads : triangles)++;
  EXPECT_EQ(quads, 6);
  EXPECT_EQ(triangles, 4);
  EXPECT_EQ(surface.faces.back().element, 1);
}

TEST(Boundary, SplitBoxIsConformingWithTriangleBoundary) {
  const int nx = 3, ny = 4, nz = 2;
  const Mesh hexes = make_box_mesh({.lx = 0.03, .ly = 0.04, .lz = 0.01, .nx = nx, .ny = ny, .nz = nz});
  const Mesh tets = split_hex_to_tets(hexes);
  tets.validate();
  const BoundarySurface hex_surface = extract_boundary(hexes);
  const BoundarySurface tet_surface = extract_boundary(tets);
  // Conforming split: every interior triangle is matched, so each boundary quad gives
  // exactly two boundary triangles and nothing else is left unmatched.
  EXPECT_EQ(tet_surface.faces.size(), 2 * hex_surface.faces.size());
  for (const auto& face : tet_surface.faces) EXPECT_EQ(face.num_nodes, 3);
  EXPECT_NEAR(total_area(tets, tet_surface), 2 * (0.03 * 0.04 + 0.04 * 0.01 + 0.03 * 0.01), 1e-15);
  EXPECT_EQ(tet_surface.nodes, hex_surface.nodes);
  EXPECT_NEAR(enclosed_volume(tets, tet_surface), 0.03 * 0.04 * 0.01, 1e-18);
}

TEST(Boundary, CurvedMeshesAreClosedAndOutward) {
  // Finger and split ellipsoid: the boundary encloses the mesh volume (exactly for
  // tets, to the flatness of the bilinear quads for hexes).
  const Mesh finger = make_finger_mesh({.length = 0.1,
                                        .semi_axis_y = 0.01,
                                        .semi_axis_z = 0.008,
                                        .divisions_section = 5,
                                        .divisions_length = 29,
                                        .rib_count = 3,
                                        .rib_height = 0.002,
                                        .rib_width = 0.008});
  const BoundarySurface finger_surface = extract_boundary(finger);
  EXPECT_EQ(finger_surface.faces.size(), static_cast<std::size_t>(2 * 25 + 4 * 5 * 29));
  EXPECT_NEAR(enclosed_volume(finger, finger_surface) / mesh_volume(finger), 1.0, 1e-3);

  const Mesh ellipsoid = split_hex_to_tets(make_ellipsoid_mesh({0.02, 0.01, 0.015}, 6, {1, 2, 3}));
  const BoundarySurface ellipsoid_surface = extract_boundary(ellipsoid);
  EXPECT_EQ(ellipsoid_surface.faces.size(), 2u * 6 * 36);
  // The enclosed-volume formula depends on the origin only through round-off when the
  // surface is closed; the centre (1, 2, 3) far from the body checks closedness too.
  EXPECT_NEAR(enclosed_volume(ellipsoid, ellipsoid_surface) / mesh_volume(ellipsoid), 1.0, 1e-9);
}

TEST(Boundary, EmptyMeshHasEmptyBoundary) {
  const BoundarySurface surface = extract_boundary(Mesh{});
  EXPECT_TRUE(surface.faces.empty());
  EXPECT_TRUE(surface.nodes.empty());
}
