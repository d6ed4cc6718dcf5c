// FE meshes as a scene builds them (src/model/fe_mesh_builder.cpp): the memory limit
// refuses a mesh before it is generated, and check_fe_meshes reports each body's
// mesh quality and refuses an inverted mesh file.
#include "src/model/fe_mesh_builder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "fe/mesh_generators.hpp"
#include "fe/mesh_quality.hpp"
#include "fe/model.hpp"
#include "src/model/model_error.hpp"
#include "src/scene/parser.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string box_scene(const std::string& divisions, const std::string& extra = "") {
  return "simulation: {end_time_s: 0.001}\n"
         "fe_bodies:\n"
         "  - name: block\n"
         "    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: " +
         divisions + "}}\n" + extra;
}

// The estimate counts the Model's arrays: for the 4 x 2 x 4 box of block_drop.yaml
// (32 hexes, 75 nodes) it lies between the raw data (connectivity, coordinates and
// one reference record per element) and ten times that.
TEST(FeMeshMemory, EstimateCoversTheModelArrays) {
  const double per_element_floor = sizeof(fe::Hex8Reference) + 8 * sizeof(fe::Index);
  const double bytes = fe::estimated_model_bytes(fe::ElementType::Hex8, 32, 75);
  EXPECT_GT(bytes, 32 * per_element_floor + 75 * 3 * sizeof(double));
  EXPECT_LT(bytes, 10 * (32 * per_element_floor + 75 * 3 * sizeof(double)));
  // Linear in the counts: 1e8 elements are 1e8 / 32 times as much (no overflow).
  EXPECT_NEAR(fe::estimated_model_bytes(fe::ElementType::Hex8, 32e8, 75e8) / bytes, 1e8, 1e-6 * 1e8);
}

TEST(FeMeshMemory, HugeBoxIsRefusedBeforeItIsGenerated) {
  // 1000^3 = 1e9 hexes: about a terabyte, above half of any test machine's memory. The
  // refusal comes before the generator runs (which would take minutes and the memory).
  const SceneSpec spec = parse_scene(box_scene("[1000, 1000, 1000]"), "huge.yaml");
  try {
    build_fe_mesh(spec.fe_bodies[0], "fe_bodies.0");
    FAIL() << "a 1e9-element box should be refused";
  } catch (const SceneRuntimeError& e) {
    EXPECT_EQ(e.key(), "fe_bodies.0.mesh");
    EXPECT_TRUE(contains(e.what(), "GB")) << e.what();
    EXPECT_TRUE(contains(e.what(), "1e+09 hex8 elements")) << e.what();
    EXPECT_TRUE(contains(e.what(), "half the physical memory")) << e.what();
  }
  // The limit itself is checked with an explicit figure: 1 MB refuses the 32-hex box's
  // 1e4 elements and admits its 32.
  EXPECT_THROW(check_fe_memory(1e4, 1e4, fe::ElementType::Hex8, "k", 1e6), SceneRuntimeError);
  EXPECT_NO_THROW(check_fe_memory(32, 75, fe::ElementType::Hex8, "k", 1e6));
  EXPECT_NO_THROW(check_fe_memory(1e12, 1e12, fe::ElementType::Hex8, "k", 0.0));  // 0: no limit known
  EXPECT_GT(fe_memory_limit_bytes(), 1e8);  // a machine that runs the tests has more than 200 MB
}

// simulation.memory_limit_gib replaces half the physical memory: 0.01 GiB (10.7 MB)
// refuses a 40^3 box (64000 hexes, about 0.12 GB) before it is generated, names the
// key, and admits the 2^3 box; check-scene's mesh check goes through the same limit.
TEST(FeMeshMemory, SceneLimitReplacesHalfThePhysicalMemory) {
  EXPECT_DOUBLE_EQ(fe_memory_limit_bytes(2.0), 2.0 * 1073741824.0);
  EXPECT_DOUBLE_EQ(fe_memory_limit_bytes(0.0), fe_memory_limit_bytes());
  const SceneSpec big = parse_scene(box_scene("[40, 40, 40]"), "big.yaml", {"simulation.memory_limit_gib=0.01"});
  try {
    check_fe_meshes(big);
    FAIL() << "a 64000-hex box should be refused at 0.01 GiB";
  } catch (const SceneRuntimeError& e) {
    EXPECT_EQ(e.key(), "fe_bodies.0.mesh");
    EXPECT_TRUE(contains(e.what(), "simulation.memory_limit_gib = 0.01")) << e.what();
    EXPECT_TRUE(contains(e.what(), "6.4e+04 hex8 elements")) << e.what();
  }
  const SceneSpec small = parse_scene(box_scene("[2, 2, 2]"), "small.yaml", {"simulation.memory_limit_gib=0.01"});
  EXPECT_EQ(check_fe_meshes(small).size(), 1u);
}

TEST(FeMeshQuality, CheckReportsEveryBody) {
  const SceneSpec spec = parse_scene(box_scene("[2, 1, 4]"), "box.yaml");
  const std::vector<FeMeshReport> reports = check_fe_meshes(spec);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].body, "block");
  EXPECT_EQ(reports[0].element_types, "hex8");
  const fe::MeshQuality& q = reports[0].quality;
  EXPECT_EQ(q.elements, 8);
  EXPECT_EQ(q.nodes, 3 * 2 * 5);
  // Rectangular bricks: every corner is a right angle (scaled Jacobian 1).
  EXPECT_NEAR(q.min_scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(q.max_scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(q.min_edge_m, 0.0025, 1e-15);  // 10 mm / 4
  EXPECT_NEAR(q.max_edge_m, 0.01, 1e-15);    // 10 mm / 1
  EXPECT_NEAR(q.max_aspect_ratio, 4.0, 1e-12);
  EXPECT_EQ(q.inverted_elements, 0);
}

TEST(FeMeshQuality, ScaledJacobianOfKnownShapes) {
  // A regular tet scores 1 at every corner (Verdict's sqrt(2) normalisation) and has
  // aspect ratio 1; the six tets of a split unit cube are valid with edges 1 to sqrt(3).
  fe::Mesh tet;
  const double s = 1.0 / std::sqrt(2.0);
  tet.add_node(1, 0, -s);
  tet.add_node(-1, 0, -s);
  tet.add_node(0, 1, s);
  tet.add_node(0, -1, s);
  fe::ElementBlock block;
  block.type = fe::ElementType::Tet4;
  block.connectivity = {0, 1, 2, 3};
  tet.blocks.push_back(block);
  if (fe::element_volume(tet, tet.blocks[0], 0) < 0)
    std::swap(tet.blocks[0].connectivity[0], tet.blocks[0].connectivity[1]);
  const fe::MeshQuality regular = fe::measure_mesh_quality(tet);
  EXPECT_NEAR(regular.min_scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(regular.max_aspect_ratio, 1.0, 1e-12);

  fe::BoxMeshSpec cube;
  const fe::Mesh tets = fe::split_hex_to_tets(fe::make_box_mesh(cube));
  const fe::MeshQuality split = fe::measure_mesh_quality(tets);
  EXPECT_EQ(split.elements, 6);
  EXPECT_EQ(split.inverted_elements, 0);
  EXPECT_GT(split.min_scaled_jacobian, 0.0);
  EXPECT_NEAR(split.max_aspect_ratio, std::sqrt(3.0), 1e-12);  // body diagonal / cube edge
}

TEST(FeMeshQuality, InvertedMeshFileIsRefused) {
  // A unit cube whose corner (1, 1, 1) is pushed in to (0.3, 0.3, 0.3): positive volume
  // (0.475 m^3, so the reader accepts it) but a negative Jacobian at that corner
  // (det = -1.1): a folded, unusable hex.
  const fs::path dir = fs::temp_directory_path() / ("cosim_mesh_quality_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string text =
      "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n"
      "5, 0, 0, 1\n6, 1, 0, 1\n7, 0.3, 0.3, 0.3\n8, 0, 1, 1\n"
      "*ELEMENT, TYPE=C3D8R, ELSET=all\n1, 1, 2, 3, 4, 5, 6, 7, 8\n";
  std::ofstream(dir / "twisted.inp") << text;
  const SceneSpec spec =
      parse_scene("simulation: {end_time_s: 0.001}\nfe_bodies:\n  - name: twisted\n    mesh: {file: twisted.inp}\n",
                  (dir / "scene.yaml").string());
  std::string message;
  try {
    check_fe_meshes(spec);
  } catch (const SceneRuntimeError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    message = std::string("other error: ") + e.what();
  }
  fs::remove_all(dir);
  EXPECT_TRUE(contains(message, "fe_bodies.0.mesh")) << message;
  EXPECT_TRUE(contains(message, "inverted or degenerate")) << message;
}

}  // namespace
}  // namespace cosim::app
