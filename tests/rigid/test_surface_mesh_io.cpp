// OBJ and STL readers for rigid surface meshes: a cube and a tetrahedron read from
// every supported form give the exact volume and inside/outside answers; malformed
// files name the file and the line.
#include "rigid/surface_mesh_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>  // getpid
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace cosim::rigid;

namespace {

// A file in the test's temporary directory, removed at the end of the test.
struct TempFile {
  std::filesystem::path path;
  TempFile(const std::string& name, const std::string& content) {
    path = std::filesystem::temp_directory_path() / ("cosim_surface_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path, std::ios::binary) << content;
  }
  ~TempFile() { std::filesystem::remove(path); }
};

// The cube [-1, 1]^3 as six outward quads (fanned into 12 triangles), with the
// "i/t/n" and negative-index forms and records the reader skips.
const char* kCubeObj = R"(# cube
mtllib cube.mtl
o cube
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
vn 0 0 1
vt 0 0
s off
f 1 4 3 2
f 5/1/1 6/1/1 7/1/1 8/1/1
f 1//1 2//1 6//1 5//1
f -5 -1 -2 -6
f 1 5 8 4
f 2 3 7 6
)";

// The unit corner tetrahedron (volume 1/6), outward facets.
const double kTet[4][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
                              {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                              {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                              {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

std::string ascii_tet_stl() {
  std::ostringstream s;
  s << "solid tet\n";
  for (const auto& f : kTet) {
    s << "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : f) s << "      vertex " << v[0] << " " << v[1] << " " << v[2] << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid tet\n";
  return s.str();
}

std::string binary_tet_stl() {
  std::string data(80, ' ');
  const std::uint32_t n = 4;
  data.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : kTet) {
    const float normal[3] = {0, 0, 0};
    data.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& v : f) {
      const float c[3] = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
      data.append(reinterpret_cast<const char*>(c), 12);
    }
    data.append(2, '\0');
  }
  return data;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const SurfaceMeshError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

// Cube: 8 vertices, 12 triangles, volume 8 (divergence theorem, exact), the centre
// inside and a point beyond a face outside (winding number 1 / 0).
TEST(SurfaceMeshIo, ObjCubeWithAllIndexFormsIsClosedAndExact) {
  const TempFile file("cube.obj", kCubeObj);
  const TriangleMesh mesh = read_surface_mesh(file.path.string());
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(volume(mesh), 8.0, 1e-12);
  EXPECT_NEAR(winding_number(mesh, Eigen::Vector3d(0.1, 0.2, -0.3)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(mesh, Eigen::Vector3d(1.5, 0.0, 0.0)), 0.0, 1e-9);
}

// Tetrahedron, ASCII and binary STL: volume 1/6 (to float rounding for the binary
// one), 4 triangles with their own vertices.
TEST(SurfaceMeshIo, StlTetrahedronAsciiAndBinary) {
  const TempFile ascii("tet_ascii.stl", ascii_tet_stl()), binary("tet_binary.STL", binary_tet_stl());
  for (const TempFile* f : {&ascii, &binary}) {
    const TriangleMesh mesh = read_surface_mesh(f->path.string());
    EXPECT_EQ(mesh.triangles.size(), 4u);
    EXPECT_EQ(mesh.vertices.size(), 12u);
    EXPECT_NEAR(volume(mesh), 1.0 / 6.0, 1e-7) << f->path;
  }
}

// Errors name the file and the line: an index past the vertex count, a zero index, a
// two-vertex face, a bad coordinate, a four-vertex STL facet, a truncated binary STL,
// an unknown extension and a missing file.
TEST(SurfaceMeshIo, MalformedFilesNameFileAndLine) {
  std::istringstream past("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_NE(error_of([&] { read_obj(past, "a.obj"); }).find("a.obj:4: face index 4 refers to no vertex"),
            std::string::npos);
  std::istringstream zero("v 0 0 0\nf 0 1 2\n");
  EXPECT_NE(error_of([&] { read_obj(zero, "z.obj"); }).find("z.obj:2: bad face index"), std::string::npos);
  std::istringstream two("v 0 0 0\nv 1 0 0\nf 1 2\n");
  EXPECT_NE(error_of([&] { read_obj(two, "t.obj"); }).find("t.obj:3: face with fewer than 3"), std::string::npos);
  std::istringstream coordinate("v 0 0 x\n");
  EXPECT_NE(error_of([&] { read_obj(coordinate, "c.obj"); }).find("c.obj:1: vertex needs three"), std::string::npos);
  std::string four = ascii_tet_stl();
  four.insert(four.find("    endloop"), "      vertex 1 1 1\n");
  EXPECT_NE(error_of([&] { read_stl_data(four, "f.stl"); }).find("f.stl:7: more than 3 vertices"), std::string::npos);
  const std::string truncated = binary_tet_stl().substr(0, 84 + 50 * 3);
  EXPECT_NE(error_of([&] { read_stl_data(truncated, "b.stl"); }).find("b.stl: neither ASCII STL"), std::string::npos);
  EXPECT_NE(error_of([&] { read_surface_mesh("shape.ply"); }).find("unsupported extension"), std::string::npos);
  EXPECT_NE(error_of([&] { read_surface_mesh("/nonexistent/shape.stl"); }).find("/nonexistent/shape.stl: cannot open"),
            std::string::npos);
}
