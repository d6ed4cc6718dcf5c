#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fe/error.hpp"
#include "fe/geometry.hpp"
#include "fe/mesh.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"

using namespace cosim::fe;
namespace fs = std::filesystem;

namespace {

const std::string kData = COSIM_TEST_DATA;

// A fresh directory per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() / ("cosim_mesh_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.x, b.x);  // bit-identical: the writer uses shortest round-trip digits
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t i = 0; i < a.blocks.size(); ++i) {
    EXPECT_EQ(a.blocks[i].name, b.blocks[i].name);
    EXPECT_EQ(a.blocks[i].type, b.blocks[i].type);
    EXPECT_EQ(a.blocks[i].connectivity, b.blocks[i].connectivity);
  }
  EXPECT_EQ(a.node_sets, b.node_sets);
  EXPECT_EQ(a.element_sets, b.element_sets);
}

// Runs `read` on `text` and returns the MeshFileError message ("" if none was thrown).
template <class Reader>
std::string error_of(Reader read, const std::string& text, const std::string& name) {
  std::istringstream in(text);
  try {
    read(in, name);
  } catch (const MeshFileError& e) {
    return e.what();
  }
  return "";
}

std::string msh_error(const std::string& text) {
  return error_of([](std::istream& in, const std::string& name) { return read_gmsh_msh(in, name); }, text, "bad.msh");
}
std::string inp_error(const std::string& text) {
  return error_of([](std::istream& in, const std::string& name) { return read_abaqus_inp(in, name); }, text, "bad.inp");
}

// A valid one-hex MSH 4.1 file; tests break one line of it at a time.
const std::string kOneHexMsh =
    "$MeshFormat\n"                                             // 1
    "4.1 0 8\n"                                                 // 2
    "$EndMeshFormat\n"                                          // 3
    "$Nodes\n"                                                  // 4
    "1 8 1 8\n"                                                 // 5
    "3 1 0 8\n"                                                 // 6
    "1\n2\n3\n4\n5\n6\n7\n8\n"                                  // 7-14
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"  // 15-22
    "$EndNodes\n"                                               // 23
    "$Elements\n"                                               // 24
    "1 1 1 1\n"                                                 // 25
    "3 1 5 1\n"                                                 // 26
    "1 1 2 3 4 5 6 7 8\n"                                       // 27
    "$EndElements\n";                                           // 28

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

// ------------------------------------------------------------------------- Gmsh

TEST(MeshIo, ReadsHandWrittenMsh) {
  const Mesh mesh = read_mesh(kData + "/two_hexes.msh");
  EXPECT_EQ(mesh.num_nodes(), 12);
  ASSERT_EQ(mesh.blocks.size(), 1u);
  EXPECT_EQ(mesh.blocks[0].name, "rubber");
  EXPECT_EQ(mesh.blocks[0].type, ElementType::Hex8);
  // Sparse tags 10, 20, ... map to dense indices in file order.
  EXPECT_EQ(mesh.blocks[0].connectivity, (std::vector<Index>{0, 1, 4, 3, 6, 7, 10, 9, 1, 2, 5, 4, 7, 8, 11, 10}));
  EXPECT_EQ(mesh.x[2], 2.0);
  EXPECT_EQ(mesh.z[11], 1.0);
  EXPECT_NEAR(mesh_volume(mesh), 2.0, 1e-14);
  EXPECT_EQ(mesh.node_sets.at("bottom"), (std::vector<Index>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(mesh.node_sets.at("corner"), (std::vector<Index>{0}));
  EXPECT_EQ(mesh.element_sets.at("rubber"), (std::vector<Index>{0, 1}));
  EXPECT_NO_THROW(mesh.validate());
}

TEST(MeshIo, MshWithoutPhysicalGroupsAndUnknownSections) {
  const std::string text =
      replace_once(kOneHexMsh, "$Nodes\n", "$Comments\nanything $Nodes here\n$EndComments\n$Nodes\n");
  std::istringstream in(text);
  const Mesh mesh = read_gmsh_msh(in, "one.msh");
  ASSERT_EQ(mesh.blocks.size(), 1u);
  EXPECT_EQ(mesh.blocks[0].name, "volume_0");
  EXPECT_NEAR(mesh_volume(mesh), 1.0, 1e-14);
  EXPECT_TRUE(mesh.node_sets.empty());
}

TEST(MeshIo, MalformedMshReportsFileAndLine) {
  ASSERT_EQ(msh_error(kOneHexMsh), "");
  // Truncated: the file ends inside $Nodes.
  EXPECT_NE(msh_error(kOneHexMsh.substr(0, kOneHexMsh.find("1 1 0\n"))).find("bad.msh:16:"), std::string::npos)
      << msh_error(kOneHexMsh.substr(0, kOneHexMsh.find("1 1 0\n")));
  // Truncated: a section ends before its announced count.
  const std::string short_block = replace_once(kOneHexMsh, "1 1 1 1\n3 1 5 1\n", "1 2 1 2\n3 1 5 2\n");
  EXPECT_NE(msh_error(short_block).find("bad.msh:28:"), std::string::npos) << msh_error(short_block);
  EXPECT_NE(msh_error(short_block).find("truncated"), std::string::npos);
  // Bad number.
  const std::string bad_number = replace_once(kOneHexMsh, "1 0 1\n", "1 0 1x\n");
  EXPECT_NE(msh_error(bad_number).find("bad.msh:20:"), std::string::npos) << msh_error(bad_number);
  EXPECT_NE(msh_error(bad_number).find("bad number"), std::string::npos);
  // Unknown node tag in an element.
  const std::string missing_node = replace_once(kOneHexMsh, "1 1 2 3 4 5 6 7 8\n", "1 1 2 3 4 5 6 7 9\n");
  EXPECT_NE(msh_error(missing_node).find("bad.msh:27:"), std::string::npos) << msh_error(missing_node);
  EXPECT_NE(msh_error(missing_node).find("unknown node tag 9"), std::string::npos);
  // Unknown element type (in a surface block, where other known types are skipped).
  const std::string unknown_type = replace_once(kOneHexMsh, "1 1 1 1\n", "2 2 1 2\n2 1 777 1\n2 1 2 3\n");
  EXPECT_NE(msh_error(unknown_type).find("bad.msh:26:"), std::string::npos) << msh_error(unknown_type);
  EXPECT_NE(msh_error(unknown_type).find("unknown element type 777"), std::string::npos);
  // Volume type we cannot use (prism).
  const std::string prism = replace_once(kOneHexMsh, "3 1 5 1\n1 1 2 3 4 5 6 7 8\n", "3 1 6 1\n1 1 2 3 5 6 7\n");
  EXPECT_NE(msh_error(prism).find("bad.msh:26:"), std::string::npos) << msh_error(prism);
  // Inverted hex.
  const std::string inverted = replace_once(kOneHexMsh, "1 1 2 3 4 5 6 7 8\n", "1 5 6 7 8 1 2 3 4\n");
  EXPECT_NE(msh_error(inverted).find("bad.msh:27:"), std::string::npos) << msh_error(inverted);
  EXPECT_NE(msh_error(inverted).find("non-positive volume"), std::string::npos);
  // Duplicate node tag.
  const std::string duplicate = replace_once(kOneHexMsh, "1\n2\n3\n", "1\n2\n2\n");
  EXPECT_NE(msh_error(duplicate).find("bad.msh:9:"), std::string::npos) << msh_error(duplicate);
  // Versions and binary files are refused with a clear message.
  const std::string old = msh_error(replace_once(kOneHexMsh, "4.1 0 8", "2.2 0 8"));
  EXPECT_NE(old.find("bad.msh:2:"), std::string::npos) << old;
  EXPECT_NE(old.find("2.2 is not supported"), std::string::npos);
  EXPECT_NE(msh_error(replace_once(kOneHexMsh, "4.1 0 8", "4.1 1 8")).find("binary"), std::string::npos);
  EXPECT_NE(msh_error("hello\n").find("bad.msh:1:"), std::string::npos);
  EXPECT_NE(msh_error("").find("empty"), std::string::npos);
}

// The header counts and tag ranges are checked against what the blocks hold: a wrong
// count names the header's line, not a later symptom (or nothing at all).
TEST(MeshIo, MshHeaderCountsMustMatchTheBlocks) {
  const std::string more_nodes = msh_error(replace_once(kOneHexMsh, "1 8 1 8\n", "1 9 1 8\n"));
  EXPECT_NE(more_nodes.find("bad.msh:5:"), std::string::npos) << more_nodes;
  EXPECT_NE(more_nodes.find("announces 9 nodes"), std::string::npos) << more_nodes;
  const std::string fewer_nodes = msh_error(replace_once(kOneHexMsh, "1 8 1 8\n", "1 7 1 8\n"));
  EXPECT_NE(fewer_nodes.find("bad.msh:6:"), std::string::npos) << fewer_nodes;
  EXPECT_NE(fewer_nodes.find("more nodes than the $Nodes header's 7"), std::string::npos) << fewer_nodes;
  const std::string tag_range = msh_error(replace_once(kOneHexMsh, "1 8 1 8\n", "1 8 1 7\n"));
  EXPECT_NE(tag_range.find("bad.msh:14:"), std::string::npos) << tag_range;
  EXPECT_NE(tag_range.find("node tag 8 outside the header's range 1..7"), std::string::npos) << tag_range;
  const std::string more_elements = msh_error(replace_once(kOneHexMsh, "1 1 1 1\n", "1 2 1 1\n"));
  EXPECT_NE(more_elements.find("bad.msh:25:"), std::string::npos) << more_elements;
  EXPECT_NE(more_elements.find("announces 2 elements"), std::string::npos) << more_elements;
  const std::string element_tag = msh_error(replace_once(kOneHexMsh, "1 1 1 1\n", "1 1 2 2\n"));
  EXPECT_NE(element_tag.find("bad.msh:27:"), std::string::npos) << element_tag;
  EXPECT_NE(element_tag.find("element tag 1 outside"), std::string::npos) << element_tag;
  // A huge announced count is a count mismatch, not a huge allocation.
  const std::string huge = msh_error(replace_once(kOneHexMsh, "1 8 1 8\n", "1 2000000000 1 8\n"));
  EXPECT_NE(huge.find("announces 2000000000 nodes"), std::string::npos) << huge;
}

TEST(MeshIo, GmshGeneratedMeshes) {
  if (std::system("gmsh --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "gmsh not on PATH";
  ScratchDir dir;
  const std::string geo = dir.file("block.geo");
  // A 0.02 x 0.01 x 0.01 m block: 4 x 2 x 2 transfinite hexes, then the same as tets.
  write_text(geo,
             "Point(1) = {0, 0, 0}; Point(2) = {0.02, 0, 0}; Point(3) = {0.02, 0.01, 0};\n"
             "Point(4) = {0, 0.01, 0};\n"
             "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
             "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n"
             "Transfinite Curve{1, 3} = 5; Transfinite Curve{2, 4} = 3;\n"
             "Transfinite Surface{1}; Recombine Surface{1};\n"
             "out[] = Extrude{0, 0, 0.01}{ Surface{1}; Layers{2}; Recombine; };\n"
             "Physical Volume(\"rubber\") = {out[1]};\n"
             "Physical Surface(\"bottom\") = {1};\n");
  const std::string hex_msh = dir.file("block_hex.msh");
  ASSERT_EQ(std::system(("gmsh -3 -format msh41 -o " + hex_msh + " " + geo + " > /dev/null 2>&1").c_str()), 0);
  const Mesh hexes = read_mesh(hex_msh);
  EXPECT_EQ(hexes.num_elements(), 16);
  EXPECT_EQ(hexes.num_nodes(), 5 * 3 * 3);
  ASSERT_EQ(hexes.blocks.size(), 1u);
  EXPECT_EQ(hexes.blocks[0].name, "rubber");
  EXPECT_EQ(hexes.blocks[0].type, ElementType::Hex8);
  EXPECT_NEAR(mesh_volume(hexes), 2e-6, 1e-18);
  ASSERT_EQ(hexes.node_sets.at("bottom").size(), 15u);
  for (Index n : hexes.node_sets.at("bottom")) EXPECT_NEAR(hexes.z[n], 0.0, 1e-15);
  EXPECT_EQ(extract_boundary(hexes).faces.size(), 2u * (8 + 8 + 4));

  // Unstructured tets of the same block.
  std::string tet_geo = read_text(geo);
  tet_geo = replace_once(tet_geo, "Transfinite Surface{1}; Recombine Surface{1};\n", "");
  tet_geo = replace_once(tet_geo, "Layers{2}; Recombine;", "");
  write_text(dir.file("tets.geo"), tet_geo);
  const std::string tet_msh = dir.file("block_tet.msh");
  ASSERT_EQ(std::system(
                ("gmsh -3 -format msh41 -clmax 0.004 -o " + tet_msh + " " + dir.file("tets.geo") + " > /dev/null 2>&1")
                    .c_str()),
            0);
  const Mesh tets = read_mesh(tet_msh);
  ASSERT_GE(tets.num_elements(), 6);
  for (const auto& block : tets.blocks) EXPECT_EQ(block.type, ElementType::Tet4);
  EXPECT_NEAR(mesh_volume(tets), 2e-6, 1e-15);
  const BoundarySurface surface = extract_boundary(tets);
  double area = 0;
  for (const auto& face : surface.faces) {
    double p[3][3];
    for (int a = 0; a < 3; ++a) {
      p[a][0] = tets.x[face.nodes[a]];
      p[a][1] = tets.y[face.nodes[a]];
      p[a][2] = tets.z[face.nodes[a]];
    }
    area += triangle_area(p[0], p[1], p[2]);
  }
  EXPECT_NEAR(area, 2 * (0.02 * 0.01 + 0.01 * 0.01 + 0.02 * 0.01), 1e-15);
}

// ---------------------------------------------------------------------- Abaqus

TEST(MeshIo, ReadsHandWrittenInp) {
  const Mesh mesh = read_mesh(kData + "/hex_and_tet.inp");
  EXPECT_EQ(mesh.num_nodes(), 9);
  ASSERT_EQ(mesh.blocks.size(), 2u);
  EXPECT_EQ(mesh.blocks[0].name, "rubber");
  EXPECT_EQ(mesh.blocks[0].type, ElementType::Hex8);
  EXPECT_EQ(mesh.blocks[0].connectivity, (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(mesh.blocks[1].name, "Tip");
  EXPECT_EQ(mesh.blocks[1].type, ElementType::Tet4);
  EXPECT_EQ(mesh.blocks[1].connectivity, (std::vector<Index>{1, 8, 2, 5}));
  EXPECT_EQ(mesh.x[8], 2.0);
  EXPECT_EQ(mesh.z[7], 1.0);
  EXPECT_NEAR(mesh_volume(mesh), 1.0 + 1.0 / 6.0, 1e-15);
  EXPECT_EQ(mesh.node_sets.at("all_nodes"), (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(mesh.node_sets.at("bottom"), (std::vector<Index>{0, 1, 2, 3}));
  EXPECT_EQ(mesh.node_sets.at("apex"), (std::vector<Index>{8}));
  EXPECT_EQ(mesh.element_sets.at("everything"), (std::vector<Index>{0, 1}));
  EXPECT_EQ(mesh.element_sets.size(), 1u);
}

TEST(MeshIo, InpSetsWithGenerateAndSetReferences) {
  const std::string text =
      "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n9,2,0,0\n"
      "*ELEMENT,TYPE=C3D8I\n1,1,2,3,4,5,6,7,8\n"
      "*Element, Type=C3D4, Elset=T\n2, 2, 9, 3, 6\n3, 2, 9, 3, 6\n"
      "*NSET,NSET=odd,GENERATE\n1,9,2\n"
      "*NSET,NSET=more\nodd, 2\n"
      "*ELSET,ELSET=E\nT\n1,\n"
      "*ELSET,ELSET=gen,GENERATE\n1,3\n";
  std::istringstream in(text);
  const Mesh mesh = read_abaqus_inp(in, "sets.inp");
  EXPECT_EQ(mesh.blocks[0].name, "C3D8I");
  EXPECT_EQ(mesh.node_sets.at("odd"), (std::vector<Index>{0, 2, 4, 6, 8}));
  EXPECT_EQ(mesh.node_sets.at("more"), (std::vector<Index>{0, 1, 2, 4, 6, 8}));
  EXPECT_EQ(mesh.element_sets.at("E"), (std::vector<Index>{0, 1, 2}));
  EXPECT_EQ(mesh.element_sets.at("gen"), (std::vector<Index>{0, 1, 2}));
}

TEST(MeshIo, MalformedInpReportsFileAndLine) {
  const std::string nodes = "*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n";  // lines 1-5
  ASSERT_EQ(inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n"), "");
  // Unsupported element type.
  const std::string c3d10 = inp_error(nodes + "*ELEMENT, TYPE=C3D10\n1, 1, 2, 3, 4\n");
  EXPECT_NE(c3d10.find("bad.inp:6:"), std::string::npos) << c3d10;
  EXPECT_NE(c3d10.find("unsupported element type C3D10"), std::string::npos);
  // Bad number.
  const std::string bad = inp_error("*NODE\n1,0,0,0\n2,1,0.0.0,0\n");
  EXPECT_NE(bad.find("bad.inp:3:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("bad number"), std::string::npos);
  // Node label missing.
  const std::string missing = inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n2, 1, 2, 3, 44\n");
  EXPECT_NE(missing.find("bad.inp:8:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("undefined node 44"), std::string::npos);
  // Truncated element record (file ends after 3 of 5 values).
  const std::string truncated = inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2,\n");
  EXPECT_NE(truncated.find("bad.inp:7:"), std::string::npos) << truncated;
  // Short record without a continuation comma.
  const std::string short_record = inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3\n2, 1, 2, 3, 4\n");
  EXPECT_NE(short_record.find("bad.inp:7:"), std::string::npos) << short_record;
  EXPECT_NE(short_record.find("4 of 5 values"), std::string::npos) << short_record;
  // Too many values.
  EXPECT_NE(inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4, 5\n").find("bad.inp:7:"), std::string::npos);
  // Inverted tet.
  const std::string inverted = inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 3, 2, 4\n");
  EXPECT_NE(inverted.find("bad.inp:7:"), std::string::npos) << inverted;
  EXPECT_NE(inverted.find("non-positive volume"), std::string::npos);
  // Duplicate label, undefined set member, bad GENERATE.
  EXPECT_NE(inp_error("*NODE\n1,0,0,0\n1,1,0,0\n").find("bad.inp:3:"), std::string::npos);
  EXPECT_NE(inp_error(nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n*NSET, NSET=a\n1, 99\n").find("bad.inp:9:"),
            std::string::npos);
  EXPECT_NE(inp_error(nodes + "*NSET, NSET=a\nnosuchset\n").find("bad.inp:7:"), std::string::npos);
  EXPECT_NE(inp_error(nodes + "*NSET, NSET=a, GENERATE\n4, 1\n").find("bad.inp:7:"), std::string::npos);
  EXPECT_NE(inp_error("*INCLUDE, INPUT=other.inp\n").find("bad.inp:1:"), std::string::npos);
  EXPECT_NE(inp_error("** nothing\n").find("no *ELEMENT"), std::string::npos);
}

// ------------------------------------------------------------------ round trips

TEST(MeshIo, WriteInpReadBackIsIdentical) {
  ScratchDir dir;
  Mesh box = make_box_mesh({.origin = {0.1, -0.2, 0.3}, .lx = 0.3, .ly = 0.2, .lz = 0.1, .nx = 3, .ny = 2, .nz = 2});
  box.element_sets["corner"] = {0, 11};
  const Mesh finger = make_finger_mesh({.length = 0.1,
                                        .semi_axis_y = 0.01,
                                        .semi_axis_z = 0.008,
                                        .divisions_section = 5,
                                        .divisions_length = 29,
                                        .root_taper_length = 0.02,
                                        .root_taper_scale = 1.3,
                                        .rib_count = 3,
                                        .rib_height = 0.002,
                                        .rib_width = 0.008});
  // Mixed hex + tet blocks.
  Mesh mixed = make_ellipsoid_mesh({0.02, 0.01, 0.01}, 3);
  Mesh tets = split_hex_to_tets(make_ellipsoid_mesh({0.02, 0.01, 0.01}, 3, {0.1, 0, 0}));
  const Index offset = mixed.num_nodes();
  for (Index& n : tets.blocks[0].connectivity) n += offset;
  mixed.x.insert(mixed.x.end(), tets.x.begin(), tets.x.end());
  mixed.y.insert(mixed.y.end(), tets.y.begin(), tets.y.end());
  mixed.z.insert(mixed.z.end(), tets.z.begin(), tets.z.end());
  tets.blocks[0].name = "second";
  mixed.blocks.push_back(tets.blocks[0]);

  for (const Mesh* mesh : std::initializer_list<const Mesh*>{&box, &finger, &mixed}) {
    const std::string path = dir.file("round.inp");
    write_inp(*mesh, path);
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    expect_same_mesh(*mesh, read_mesh(path));
    write_inp(*mesh, path, "c3d8");
    EXPECT_NE(read_text(path).find("TYPE=C3D8,"), std::string::npos);
    expect_same_mesh(*mesh, read_mesh(path));
  }
  // Label lines hold at most 16 labels.
  write_inp(finger, dir.file("finger.inp"));
  std::istringstream lines(read_text(dir.file("finger.inp")));
  bool in_set = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("*")) {
      in_set = line.starts_with("*NSET") || line.starts_with("*ELSET");
      continue;
    }
    if (in_set) {
      EXPECT_LE(std::count(line.begin(), line.end(), ','), 15) << line;
    }
  }
  EXPECT_THROW(write_inp(box, dir.file("x.inp"), "C3D20"), InvalidParameter);
  Mesh spaced = box;
  spaced.node_sets["has space"] = {0};
  EXPECT_THROW(write_inp(spaced, dir.file("x.inp")), InvalidParameter);
  EXPECT_FALSE(fs::exists(dir.file("x.inp")));
}

TEST(MeshIo, ReadMeshDispatchAndMissingFiles) {
  try {
    read_mesh("model.stl");
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "--mesh");
  }
  try {
    read_mesh("/nonexistent/dir/model.INP");
    FAIL();
  } catch (const MeshFileError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), "/nonexistent/dir/model.INP");
  }
  // A truncated file on disk names the path and the line.
  ScratchDir dir;
  const std::string path = dir.file("cut.msh");
  write_text(path, kOneHexMsh.substr(0, kOneHexMsh.find("$EndNodes")));
  try {
    read_mesh(path);
    FAIL();
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":22:"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 22);
  }
}

// ------------------------------------------------------------------------- VTK

TEST(MeshIo, WriteVtuRawAppended) {
  ScratchDir dir;
  Mesh mesh = make_box_mesh({.nx = 2});
  Mesh tet = split_hex_to_tets(make_box_mesh({.origin = {0, 0, 1}}));
  const Index offset = mesh.num_nodes();
  for (Index& n : tet.blocks[0].connectivity) n += offset;
  mesh.x.insert(mesh.x.end(), tet.x.begin(), tet.x.end());
  mesh.y.insert(mesh.y.end(), tet.y.begin(), tet.y.end());
  mesh.z.insert(mesh.z.end(), tet.z.begin(), tet.z.end());
  mesh.blocks.push_back(tet.blocks[0]);
  const std::size_t num_points = mesh.x.size(), num_cells = 8;
  ASSERT_EQ(mesh.num_elements(), 8);

  std::vector<double> x = mesh.x, y = mesh.y, z = mesh.z;
  for (auto& v : z) v *= 2.0;  // "current" configuration differs from the reference
  std::vector<double> displacement(3 * num_points), pressure(num_cells);
  for (std::size_t i = 0; i < 3 * num_points; ++i) displacement[i] = 0.5 * i;
  for (std::size_t e = 0; e < num_cells; ++e) pressure[e] = -1.0 * e;
  const std::string path = dir.file("frame.vtu");
  write_vtu(path, mesh, x, y, z, {{"displacement", displacement}}, {{"pressure & <p>", pressure}});
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const std::string file = read_text(path);
  EXPECT_NE(file.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(file.find("NumberOfPoints=\"" + std::to_string(num_points) + "\" NumberOfCells=\"8\""), std::string::npos);
  EXPECT_NE(file.find("Name=\"pressure &amp; &lt;p&gt;\""), std::string::npos);
  EXPECT_TRUE(file.ends_with("</AppendedData>\n</VTKFile>\n"));

  // Decode the appended block: arrays in DataArray order, each an UInt64 byte count
  // followed by the raw values.
  const std::size_t start = file.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(start, std::string::npos);
  const std::size_t data = file.find('_', start) + 1;
  std::vector<std::uint64_t> offsets;
  const std::string xml = file.substr(0, start);
  const std::regex offset_attribute("offset=\"([0-9]+)\"");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), offset_attribute); it != std::sregex_iterator(); ++it)
    offsets.push_back(std::stoull((*it)[1]));
  ASSERT_EQ(offsets.size(), 6u);  // displacement, pressure, points, connectivity, offsets, types
  auto array = [&](std::size_t i) {
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, file.data() + data + offsets[i], sizeof bytes);
    return std::string(file.data() + data + offsets[i] + sizeof bytes, bytes);
  };
  auto as_doubles = [](const std::string& bytes) {
    std::vector<double> values(bytes.size() / sizeof(double));
    std::memcpy(values.data(), bytes.data(), bytes.size());
    return values;
  };
  EXPECT_EQ(as_doubles(array(0)), displacement);
  EXPECT_EQ(as_doubles(array(1)), pressure);
  const auto points = as_doubles(array(2));
  ASSERT_EQ(points.size(), 3 * num_points);
  for (std::size_t i = 0; i < num_points; ++i) {
    EXPECT_EQ(points[3 * i], x[i]);
    EXPECT_EQ(points[3 * i + 2], z[i]);
  }
  const std::string connectivity = array(3);
  ASSERT_EQ(connectivity.size(), (2 * 8 + 6 * 4) * sizeof(std::int64_t));
  std::int64_t first_tet_node = 0;
  std::memcpy(&first_tet_node, connectivity.data() + 16 * sizeof(std::int64_t), sizeof first_tet_node);
  EXPECT_EQ(first_tet_node, mesh.blocks[1].connectivity[0]);
  std::int64_t last_offset = 0;
  std::memcpy(&last_offset, array(4).data() + 7 * sizeof(std::int64_t), sizeof last_offset);
  EXPECT_EQ(last_offset, 40);
  EXPECT_EQ(array(5), std::string("\x0c\x0c\x0a\x0a\x0a\x0a\x0a\x0a"));
  // Nothing follows the last array but the closing tags.
  EXPECT_EQ(data + offsets[5] + 8 + 8, file.size() - std::string("\n  </AppendedData>\n</VTKFile>\n").size());

  // Bad sizes are rejected before anything is written.
  const std::string other = dir.file("bad.vtu");
  try {
    write_vtu(other, mesh, x, y, z, {{"bad", std::vector<double>(2 * num_points)}});
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "bad");
  }
  EXPECT_THROW(write_vtu(other, mesh, x, y, std::span<const double>(z).first(3)), InvalidParameter);
  EXPECT_FALSE(fs::exists(other));
  EXPECT_THROW(write_vtu(dir.file("no/such/dir/frame.vtu"), mesh, x, y, z), Error);
}

TEST(MeshIo, WritePvdSeries) {
  ScratchDir dir;
  const std::string path = dir.file("run.pvd");
  write_pvd(path, {{0.0, "frame_0000.vtu"}, {1.5e-3, "frame_0001.vtu"}});
  const std::string text = read_text(path);
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0\" group=\"\" part=\"0\" file=\"frame_0000.vtu\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0.0015\""), std::string::npos);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_THROW(write_pvd(dir.file("bad.pvd"), {{std::nan(""), "a.vtu"}}), InvalidParameter);
  EXPECT_FALSE(fs::exists(dir.file("bad.pvd")));
  EXPECT_FALSE(fs::exists(dir.file("bad.pvd.tmp")));
}
