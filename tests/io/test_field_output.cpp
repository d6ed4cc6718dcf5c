// Field snapshots (src/io/field_output.cpp): the XDMF file parses as XML (a small strict
// parser below: balanced tags, quoted attributes, entities) and describes a temporal
// collection of spatial collections; every DataItem it references exists in the HDF5
// file with the declared dimensions, number type and precision, and the values are
// the ones written. Hex, tet and mixed hex + tet bodies; a real fe::Model snapshot;
// the temporary-file rules. If /usr/bin/python3 has h5py, the same check runs there.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "src/io/field_output.hpp"
#include "src/io/hdf5_support.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using cosim::test::TempDir;
namespace fe = cosim::fe;

namespace {

// ---- a tiny strict XML parser ------------------------------------------------------
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<XmlElement> children;

  std::vector<const XmlElement*> all(const std::string& tag) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children) {
      if (c.name == tag) out.push_back(&c);
      for (const XmlElement* d : c.all(tag)) out.push_back(d);
    }
    return out;
  }
  std::vector<const XmlElement*> kids(const std::string& tag) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children)
      if (c.name == tag) out.push_back(&c);
    return out;
  }
  const std::string& attr(const std::string& key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) throw std::runtime_error("<" + name + "> has no attribute " + key);
    return it->second;
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}

  XmlElement document() {
    skip_space();
    if (s_.compare(p_, 5, "<?xml") == 0) {
      const std::size_t end = s_.find("?>", p_);
      if (end == std::string::npos) fail("unterminated XML declaration");
      p_ = end + 2;
    }
    skip_misc();
    XmlElement root = element();
    skip_misc();
    if (p_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML error at offset " + std::to_string(p_) + ": " + why);
  }
  void skip_space() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  void skip_misc() {
    while (true) {
      skip_space();
      if (s_.compare(p_, 4, "<!--") == 0) {
        const std::size_t end = s_.find("-->", p_);
        if (end == std::string::npos) fail("unterminated comment");
        p_ = end + 3;
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t start = p_;
    while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == ':' || s_[p_] == '_' ||
                              s_[p_] == '-' || s_[p_] == '.'))
      ++p_;
    if (p_ == start) fail("expected a name");
    return s_.substr(start, p_ - start);
  }
  std::string decode(const std::string& raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') fail("'<' in text or attribute");
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail("unterminated entity");
      const std::string entity = raw.substr(i + 1, semi - i - 1);
      static const std::map<std::string, char> entities = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto it = entities.find(entity);
      if (it == entities.end()) fail("unknown entity &" + entity + ";");
      out += it->second;
      i = semi;
    }
    return out;
  }
  XmlElement element() {
    if (p_ >= s_.size() || s_[p_] != '<') fail("expected '<'");
    ++p_;
    XmlElement e;
    e.name = name();
    while (true) {
      skip_space();
      if (p_ >= s_.size()) fail("unterminated tag <" + e.name);
      if (s_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        return e;
      }
      if (s_[p_] == '>') {
        ++p_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (p_ >= s_.size() || s_[p_] != '=') fail("expected '=' after attribute " + key);
      ++p_;
      skip_space();
      if (p_ >= s_.size() || (s_[p_] != '"' && s_[p_] != '\'')) fail("unquoted attribute " + key);
      const char quote = s_[p_++];
      const std::size_t end = s_.find(quote, p_);
      if (end == std::string::npos) fail("unterminated attribute " + key);
      if (!e.attributes.emplace(key, decode(s_.substr(p_, end - p_))).second) fail("duplicate attribute " + key);
      p_ = end + 1;
    }
    // Content: text and child elements until the matching end tag.
    while (true) {
      const std::size_t lt = s_.find('<', p_);
      if (lt == std::string::npos) fail("missing </" + e.name + ">");
      e.text += decode(s_.substr(p_, lt - p_));
      p_ = lt;
      if (s_.compare(p_, 4, "<!--") == 0) {
        skip_misc();
        continue;
      }
      if (s_.compare(p_, 2, "</") == 0) {
        p_ += 2;
        const std::string closing = name();
        if (closing != e.name) fail("</" + closing + "> closes <" + e.name + ">");
        skip_space();
        if (p_ >= s_.size() || s_[p_] != '>') fail("expected '>'");
        ++p_;
        return e;
      }
      e.children.push_back(element());
    }
  }

  std::string s_;
  std::size_t p_ = 0;
};

std::string trim(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \n\t\r"), e = s.find_last_not_of(" \n\t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<hsize_t> parse_dims(const std::string& text) {
  std::istringstream in(text);
  std::vector<hsize_t> dims;
  hsize_t d;
  while (in >> d) dims.push_back(d);
  return dims;
}

struct DatasetInfo {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t size = 0;
};

DatasetInfo dataset_info(const fs::path& file, const std::string& path) {
  h5::Handle f = h5::open_file_read(file);
  if (H5Lexists(f.get(), path.c_str(), H5P_DEFAULT) <= 0) throw std::runtime_error("no dataset " + path);
  h5::Handle ds(H5Dopen2(f.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds) throw std::runtime_error("cannot open dataset " + path);
  h5::Handle type(H5Dget_type(ds.get()), H5Tclose);
  DatasetInfo info;
  info.dims = h5::dataset_shape(f.get(), path);
  info.type_class = H5Tget_class(type.get());
  info.size = H5Tget_size(type.get());
  return info;
}

std::vector<std::int64_t> read_int64(const fs::path& file, const std::string& path) {
  h5::Handle f = h5::open_file_read(file);
  const auto dims = h5::dataset_shape(f.get(), path);
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  std::vector<std::int64_t> out(n);
  h5::Handle ds(H5Dopen2(f.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

// Checks an XDMF file against its HDF5 file; returns the number of DataItems checked.
int check_xdmf(const fs::path& xdmf_path, std::size_t expected_steps) {
  std::ifstream in(xdmf_path);
  std::stringstream buf;
  buf << in.rdbuf();
  const XmlElement root = XmlParser(buf.str()).document();
  EXPECT_EQ(root.name, "Xdmf");
  EXPECT_EQ(root.attr("Version"), "3.0");
  const auto domains = root.kids("Domain");
  EXPECT_EQ(domains.size(), 1u);
  if (domains.empty()) return 0;
  const auto temporal = domains[0]->kids("Grid");
  EXPECT_EQ(temporal.size(), 1u);
  if (temporal.empty()) return 0;
  EXPECT_EQ(temporal[0]->attr("GridType"), "Collection");
  EXPECT_EQ(temporal[0]->attr("CollectionType"), "Temporal");
  const auto steps = temporal[0]->kids("Grid");
  EXPECT_EQ(steps.size(), expected_steps);
  double previous_time = -1;
  int checked = 0;
  for (const XmlElement* step : steps) {
    EXPECT_EQ(step->attr("CollectionType"), "Spatial");
    const auto time = step->kids("Time");
    EXPECT_EQ(time.size(), 1u);
    if (time.empty()) continue;
    const double t = std::stod(time[0]->attr("Value"));
    EXPECT_GT(t, previous_time);
    previous_time = t;
    for (const XmlElement* grid : step->kids("Grid")) {
      EXPECT_EQ(grid->attr("GridType"), "Uniform");
      const auto topology = grid->kids("Topology");
      const auto geometry = grid->kids("Geometry");
      EXPECT_EQ(topology.size(), 1u);
      EXPECT_EQ(geometry.size(), 1u);
      if (topology.empty() || geometry.empty()) continue;
      const hsize_t elements = std::stoull(topology[0]->attr("NumberOfElements"));
      const auto geometry_items = geometry[0]->kids("DataItem");
      EXPECT_EQ(geometry[0]->attr("GeometryType"), "XYZ");
      EXPECT_EQ(geometry_items.size(), 1u);
      if (geometry_items.empty()) continue;
      const auto geometry_dims = parse_dims(geometry_items[0]->attr("Dimensions"));
      EXPECT_EQ(geometry_dims.size(), 2u);
      EXPECT_EQ(geometry_dims.back(), 3u);
      const hsize_t nodes = geometry_dims.front();
      const std::string type = topology[0]->attr("TopologyType");
      const auto topo_items = topology[0]->kids("DataItem");
      EXPECT_EQ(topo_items.size(), 1u);
      if (!topo_items.empty() && type != "Mixed") {
        const hsize_t npe = type == "Hexahedron" ? 8 : 4;
        EXPECT_EQ(parse_dims(topo_items[0]->attr("Dimensions")), (std::vector<hsize_t>{elements, npe}));
        EXPECT_EQ(topology[0]->attr("NodesPerElement"), std::to_string(npe));
      }
      for (const XmlElement* a : grid->kids("Attribute")) {
        const auto items = a->kids("DataItem");
        EXPECT_EQ(items.size(), 1u);
        if (items.empty()) continue;
        const auto dims = parse_dims(items[0]->attr("Dimensions"));
        const std::string center = a->attr("Center");
        EXPECT_EQ(dims.front(), center == "Node" ? nodes : elements) << a->attr("Name");
        const std::size_t comps = dims.size() == 1 ? 1 : dims[1];
        const std::string expected_type = comps == 1   ? "Scalar"
                                          : comps == 3 ? "Vector"
                                          : comps == 6 ? "Tensor6"
                                                       : "Tensor";
        EXPECT_EQ(a->attr("AttributeType"), expected_type);
      }
    }
  }
  // Every DataItem: an existing dataset of the declared shape and type.
  for (const XmlElement* item : root.all("DataItem")) {
    EXPECT_EQ(item->attr("Format"), "HDF");
    const std::string ref = trim(item->text);
    const std::size_t colon = ref.find(':');
    EXPECT_NE(colon, std::string::npos) << ref;
    if (colon == std::string::npos) continue;
    const fs::path file = xdmf_path.parent_path() / ref.substr(0, colon);
    const std::string path = ref.substr(colon + 1);
    EXPECT_TRUE(fs::exists(file)) << file;
    DatasetInfo info;
    try {
      info = dataset_info(file, path);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    EXPECT_EQ(info.dims, parse_dims(item->attr("Dimensions"))) << path;
    const std::string number_type = item->attr("NumberType");
    EXPECT_EQ(info.type_class, number_type == "Int" ? H5T_INTEGER : H5T_FLOAT) << path;
    EXPECT_EQ(std::to_string(info.size), item->attr("Precision")) << path;
    ++checked;
  }
  return checked;
}

// A 2 x 1 x 1 box: the first hex kept, the second split into 6 tets.
fe::Mesh mixed_mesh() {
  fe::BoxMeshSpec spec;
  spec.nx = 2;
  spec.lx = 2.0;
  fe::Mesh hexes = fe::make_box_mesh(spec);
  const fe::Mesh tets = fe::split_hex_to_tets(hexes);
  fe::Mesh mixed = hexes;
  mixed.blocks.clear();
  fe::ElementBlock hex_block{"hex", fe::ElementType::Hex8, {}};
  hex_block.connectivity.assign(hexes.blocks[0].connectivity.begin(), hexes.blocks[0].connectivity.begin() + 8);
  fe::ElementBlock tet_block{"tet", fe::ElementType::Tet4, {}};
  tet_block.connectivity.assign(tets.blocks[0].connectivity.begin() + 6 * 4, tets.blocks[0].connectivity.end());
  mixed.blocks = {hex_block, tet_block};
  mixed.validate();
  return mixed;
}

struct Body {
  std::string name;
  fe::Mesh mesh;
};

std::vector<Body> test_bodies() {
  fe::BoxMeshSpec box;
  box.nx = 3;
  box.ny = 2;
  box.nz = 1;
  fe::Mesh hex = fe::make_box_mesh(box);
  fe::Mesh tet = fe::split_hex_to_tets(hex);
  return {{"finger_A", hex}, {"football", tet}, {"mixed", mixed_mesh()}};
}

// Snapshot k of body b: x = X + (k + b) 0.01, fields from k.
void write_step(FieldWriter& w, const std::vector<Body>& bodies, const std::vector<FieldWriter::BodyId>& ids, int k) {
  w.begin_snapshot(0.01 * k);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const fe::Mesh& m = bodies[b].mesh;
    const double shift = 0.01 * (k + static_cast<int>(b));
    std::vector<double> x = m.x, y = m.y, z = m.z;
    for (auto& v : x) v += shift;
    std::vector<double> u(3 * x.size(), shift), v(3 * x.size(), k), vm(m.num_elements(), 1e6 * k);
    std::map<std::string, std::vector<double>> cells = {{"von_mises", vm}};
    if (b == 1) cells["stress"] = std::vector<double>(6 * m.num_elements(), 2.0);
    w.write_body(ids[b], x, y, z,
                 {{"displacement", u}, {"velocity", v}, {"temperature", std::vector<double>(x.size(), 20.0)}}, cells);
  }
  w.end_snapshot();
}

bool python_has_h5py() {
  if (!fs::exists("/usr/bin/python3")) return false;
  return cosim::test::run_command({"/usr/bin/python3", "-c", "import h5py, numpy"}).exit_code == 0;
}

}  // namespace

TEST(XmlParser, AcceptsWellFormedRejectsMalformed) {
  const XmlElement e = XmlParser("<?xml version=\"1.0\"?>\n<a x=\"1\"><b y='&amp;'/>t&lt;<c>z</c></a>").document();
  EXPECT_EQ(e.name, "a");
  EXPECT_EQ(e.attr("x"), "1");
  ASSERT_EQ(e.children.size(), 2u);
  EXPECT_EQ(e.children[0].attr("y"), "&");
  EXPECT_EQ(e.children[1].text, "z");
  EXPECT_EQ(e.text, "t<");
  for (const char* bad :
       {"<a><b></a></b>", "<a x=1></a>", "<a>", "<a></a><b/>", "<a x=\"1\" x=\"2\"/>", "<a>&nope;</a>"})
    EXPECT_THROW(XmlParser(bad).document(), std::runtime_error) << bad;
}

TEST(FieldOutput, XdmfMatchesHdf5) {
  TempDir dir("field-output");
  const std::vector<Body> bodies = test_bodies();
  {
    FieldWriter w(dir.path(), "run", {{"scene_file", std::string("grasp.yaml")}});
    std::vector<FieldWriter::BodyId> ids;
    for (const auto& b : bodies) ids.push_back(w.add_body(b.name, b.mesh));
    EXPECT_TRUE(fs::exists(dir.path() / "run_fields.h5.partial"));
    for (int k = 0; k < 3; ++k) write_step(w, bodies, ids, k);
    EXPECT_EQ(w.snapshots(), 3u);
    EXPECT_FALSE(fs::exists(w.xdmf_path()));
    w.close();
    EXPECT_EQ(w.hdf5_path(), dir.path() / "run_fields.h5");
    EXPECT_EQ(w.xdmf_path(), dir.path() / "run.xdmf");
  }
  EXPECT_FALSE(fs::exists(dir.path() / "run_fields.h5.partial"));
  ASSERT_TRUE(fs::exists(dir.path() / "run.xdmf"));
  ASSERT_TRUE(fs::exists(dir.path() / "run_fields.h5"));

  // 3 steps x 3 bodies x (topology, geometry, 4 or 5 attributes) data items.
  const int checked = check_xdmf(dir.path() / "run.xdmf", 3);
  EXPECT_EQ(checked, 3 * (3 * 6 + 1));

  // Values.
  const fs::path h5 = dir.path() / "run_fields.h5";
  h5::Handle f = h5::open_file_read(h5);
  EXPECT_EQ(h5::read_doubles(f.get(), "/times"), (std::vector<double>{0.0, 0.01, 0.02}));
  const auto coords = h5::read_doubles(f.get(), "/snapshots/000002/football/coordinates");
  const fe::Mesh& tet = bodies[1].mesh;
  ASSERT_EQ(coords.size(), 3u * tet.num_nodes());
  for (fe::Index i = 0; i < tet.num_nodes(); ++i) {
    EXPECT_DOUBLE_EQ(coords[3 * i], tet.x[i] + 0.03);
    EXPECT_DOUBLE_EQ(coords[3 * i + 1], tet.y[i]);
    EXPECT_DOUBLE_EQ(coords[3 * i + 2], tet.z[i]);
  }
  const auto vm = h5::read_doubles(f.get(), "/snapshots/000001/finger_A/von_mises");
  EXPECT_EQ(vm, std::vector<double>(bodies[0].mesh.num_elements(), 1e6));
  const auto reference = h5::read_doubles(f.get(), "/bodies/finger_A/reference_coordinates");
  EXPECT_DOUBLE_EQ(reference[3 * 5], bodies[0].mesh.x[5]);
  {
    h5::Handle g(H5Gopen2(f.get(), "/snapshots/000001", H5P_DEFAULT), H5Gclose);
    EXPECT_DOUBLE_EQ(h5::read_number_attribute(g.get(), "time"), 0.01);
    h5::Handle root(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose);
    EXPECT_EQ(h5::read_string_attribute(root.get(), "scene_file"), "grasp.yaml");
  }
  const auto hex_conn = read_int64(h5, "/bodies/finger_A/connectivity");
  const auto& hex_blocks = bodies[0].mesh.blocks[0].connectivity;
  ASSERT_EQ(hex_conn.size(), hex_blocks.size());
  for (std::size_t i = 0; i < hex_conn.size(); ++i) EXPECT_EQ(hex_conn[i], hex_blocks[i]);
  // Mixed: [9, 8 hex nodes, 6, 4 tet nodes, ...].
  const auto mixed = read_int64(h5, "/bodies/mixed/connectivity");
  ASSERT_EQ(mixed.size(), 9u + 6u * 5u);
  EXPECT_EQ(mixed[0], 9);
  EXPECT_EQ(mixed[9], 6);
  EXPECT_EQ(mixed[14], 6);
  EXPECT_EQ(mixed[1], bodies[2].mesh.blocks[0].connectivity[0]);
  EXPECT_EQ(mixed[10], bodies[2].mesh.blocks[1].connectivity[0]);

  const std::string xdmf = [&] {
    std::ifstream in(dir.path() / "run.xdmf");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  EXPECT_NE(xdmf.find("TopologyType=\"Mixed\" NumberOfElements=\"7\""), std::string::npos) << xdmf;
  EXPECT_NE(xdmf.find("TopologyType=\"Tetrahedron\" NumberOfElements=\"36\" NodesPerElement=\"4\""), std::string::npos);
  EXPECT_NE(xdmf.find("AttributeType=\"Tensor6\" Center=\"Cell\""), std::string::npos);
}

TEST(FieldOutput, SnapshotsOfSomeBodiesAndOfAModel) {
  TempDir dir("field-output");
  fe::BoxMeshSpec spec;
  spec.nx = 4;
  spec.lx = 0.04;
  spec.ly = spec.lz = 0.01;
  fe::Model model(fe::make_box_mesh(spec), {fe::BlockSettings{}});
  model.fix_nodes(model.mesh().node_sets.at("xmin"));
  model.initialize();
  for (int i = 0; i < 5; ++i) model.step(model.stable_time_step());
  const std::vector<Body> bodies = test_bodies();
  {
    FieldWriter w(dir.path(), "model");
    const auto beam = w.add_body("beam", model.mesh());
    const auto other = w.add_body("other", bodies[0].mesh);
    w.begin_snapshot(model.time());
    w.write_model(beam, model);
    w.end_snapshot();
    w.begin_snapshot(model.time() + 1e-3);
    w.write_model(beam, model);
    const fe::Mesh& m = bodies[0].mesh;
    w.write_body(other, m.x, m.y, m.z);
    w.end_snapshot();
    w.close();
  }
  EXPECT_EQ(check_xdmf(dir.path() / "model.xdmf", 2), 2 * 5 + 2);
  h5::Handle f = h5::open_file_read(dir.path() / "model_fields.h5");
  EXPECT_EQ(h5::dataset_shape(f.get(), "/snapshots/000000/beam/displacement"),
            (std::vector<hsize_t>{hsize_t(model.num_nodes()), 3}));
  EXPECT_EQ(h5::dataset_shape(f.get(), "/snapshots/000000/beam/von_mises"),
            (std::vector<hsize_t>{hsize_t(model.num_elements())}));
}

TEST(FieldOutput, ErrorsAndTemporaryFiles) {
  TempDir dir("field-output");
  const std::vector<Body> bodies = test_bodies();
  const fe::Mesh& m = bodies[0].mesh;
  EXPECT_THROW(FieldWriter(dir.path() / "missing", "run"), OutputError);
  {
    FieldWriter w(dir.path(), "run");
    const auto id = w.add_body("a", m);
    EXPECT_THROW(w.add_body("a", m), OutputError);
    EXPECT_THROW(w.add_body("x/y", m), OutputError);
    EXPECT_THROW(w.write_body(id, m.x, m.y, m.z), OutputError);  // outside a snapshot
    w.begin_snapshot(0.0);
    EXPECT_THROW(w.add_body("late", m), OutputError);
    EXPECT_THROW(w.write_body(id, m.x, m.y, std::vector<double>(3)), OutputError);
    EXPECT_THROW(w.write_body(id, m.x, m.y, m.z, {{"u", std::vector<double>(2 * m.x.size())}}), OutputError);
    EXPECT_THROW(w.write_body(id, m.x, m.y, m.z, {}, {{"s", std::vector<double>(5)}}), OutputError);
    EXPECT_THROW(w.write_body(id, m.x, m.y, m.z, {{"coordinates", m.x}}), OutputError);
    w.write_body(id, m.x, m.y, m.z);
    EXPECT_THROW(w.write_body(id, m.x, m.y, m.z), OutputError);  // twice in one snapshot
    w.end_snapshot();
    // Destroyed without close(): a failed run.
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
  {
    FieldWriter w(dir.path(), "kept", {}, FieldWriterOptions{true});
    const auto id = w.add_body("a", m);
    w.begin_snapshot(0.0);
    w.write_body(id, m.x, m.y, m.z);
    w.end_snapshot();
  }
  ASSERT_TRUE(fs::exists(dir.path() / "kept_fields.h5.partial"));
  EXPECT_FALSE(fs::exists(dir.path() / "kept.xdmf"));
  h5::Handle f = h5::open_file_read(dir.path() / "kept_fields.h5.partial");
  EXPECT_EQ(h5::dataset_shape(f.get(), "/snapshots/000000/a/coordinates"),
            (std::vector<hsize_t>{hsize_t(m.num_nodes()), 3}));
}

TEST(FieldOutput, XdmfReadableWithPythonAndH5py) {
  if (!python_has_h5py()) GTEST_SKIP() << "/usr/bin/python3 has no h5py";
  TempDir dir("field-output");
  const std::vector<Body> bodies = test_bodies();
  {
    FieldWriter w(dir.path(), "run");
    std::vector<FieldWriter::BodyId> ids;
    for (const auto& b : bodies) ids.push_back(w.add_body(b.name, b.mesh));
    for (int k = 0; k < 2; ++k) write_step(w, bodies, ids, k);
    w.close();
  }
  const std::string script = R"(
import sys, os, h5py, xml.etree.ElementTree as ET
path = sys.argv[1]
root = ET.parse(path).getroot()
assert root.tag == "Xdmf" and root.get("Version") == "3.0"
n = 0
for item in root.iter("DataItem"):
    fname, dset = item.text.strip().split(":", 1)
    with h5py.File(os.path.join(os.path.dirname(path), fname), "r") as f:
        d = f[dset]
        dims = tuple(int(x) for x in item.get("Dimensions").split())
        assert d.shape == dims, (dset, d.shape, dims)
        assert d.dtype.kind == ("i" if item.get("NumberType") == "Int" else "f"), (dset, d.dtype)
        assert d.dtype.itemsize == int(item.get("Precision"))
    n += 1
steps = root.find("Domain").find("Grid").findall("Grid")
assert len(steps) == 2
assert [float(s.find("Time").get("Value")) for s in steps] == [0.0, 0.01]
print(n)
)";
  const auto r = cosim::test::run_command({"/usr/bin/python3", "-c", script, (dir.path() / "run.xdmf").string()});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, std::to_string(2 * (3 * 6 + 1)) + "\n") << r.err;
}
