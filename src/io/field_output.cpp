#include "src/io/field_output.hpp"

#include "fe/mesh_io.hpp"

#include <cstdio>
#include <sstream>
#include <system_error>

#include "fe/model.hpp"
#include "src/io/hdf5_support.hpp"
#include "src/io/output_files.hpp"

namespace cosim::app {

namespace fs = std::filesystem;

namespace {

// XDMF topology type codes of the Mixed stream (Xdmf3 XdmfTopologyType ids).
constexpr std::int64_t kXdmfTetrahedron = 6;
constexpr std::int64_t kXdmfHexahedron = 9;

using fe::xml_escape;

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (i) s += ' ';
    s += std::to_string(dims[i]);
  }
  return s;
}

const char* attribute_type(std::size_t components) {
  switch (components) {
    case 1: return "Scalar";
    case 3: return "Vector";
    case 6: return "Tensor6";
    default: return "Tensor";
  }
}

std::string snapshot_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

std::string time_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

}  // namespace

struct FieldWriter::Impl {
  struct Body {
    std::string name;
    std::size_t nodes = 0, elements = 0;
    std::string topology;  // Hexahedron | Tetrahedron | Mixed
    std::vector<hsize_t> connectivity_dims;
    int nodes_per_element = 0;  // 0 for Mixed
  };
  struct Field {
    std::string name;
    bool cell = false;
    std::vector<hsize_t> dims;
  };
  struct Written {
    BodyId body;
    std::vector<Field> fields;
  };
  struct Snapshot {
    std::size_t index = 0;  // the k of /snapshots/<k>
    double time = 0.0;
    std::vector<Written> bodies;
  };

  fs::path h5_path, partial, xdmf;
  std::string name;
  FieldWriterOptions options;
  h5::Handle file, snapshot_group;
  std::vector<Body> bodies;
  std::vector<Snapshot> snapshots;
  bool open = false, in_snapshot = false;
  std::size_t next_index = 0;  // of the next snapshot (a restart starts past the copied ones)

  void require_open(const char* what) const {
    if (!open) throw OutputError(name + ": " + what + " on a closed field writer");
  }
  void close_handles() {
    snapshot_group.reset();
    file.reset();
  }
};

FieldWriter::FieldWriter(const fs::path& dir, const std::string& stem, const Attributes& attributes,
                         FieldWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw OutputError(dir.string() + ": the output directory does not exist");
  if (stem.empty() || stem.find('/') != std::string::npos) throw OutputError("bad field output name '" + stem + "'");
  m.h5_path = dir / (stem + "_fields.h5");
  m.partial = m.h5_path;
  m.partial += ".partial";
  m.xdmf = dir / (stem + ".xdmf");
  m.name = m.h5_path.string();
  m.options = options;
  m.file = h5::create_file(m.partial);
  m.open = true;
  try {
    h5::write_root_attributes(m.file.get(), attributes, m.name);
  } catch (...) {
    m.close_handles();
    std::error_code ignored;
    fs::remove(m.partial, ignored);
    throw;
  }
}

FieldWriter::~FieldWriter() {
  if (!impl_ || !impl_->open) return;
  Impl& m = *impl_;
  if (m.options.keep_partial && m.file) H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL);
  m.close_handles();
  if (!m.options.keep_partial) {
    std::error_code ignored;
    fs::remove(m.partial, ignored);
  } else {
    h5::keep_if_readable(m.partial);
  }
}

FieldWriter::BodyId FieldWriter::add_body(const std::string& body_name, const fe::Mesh& mesh) {
  Impl& m = *impl_;
  m.require_open("add_body");
  if (!m.snapshots.empty() || m.in_snapshot)
    throw OutputError(m.name + ": add_body(" + body_name + ") after a snapshot");
  if (body_name.empty() || body_name.find('/') != std::string::npos || body_name == "." || body_name == "..")
    throw OutputError(m.name + ": bad body name '" + body_name + "'");
  for (const auto& b : m.bodies)
    if (b.name == body_name) throw OutputError(m.name + ": body " + body_name + " added twice");
  Impl::Body b;
  b.name = body_name;
  b.nodes = static_cast<std::size_t>(mesh.num_nodes());
  b.elements = static_cast<std::size_t>(mesh.num_elements());
  bool has_hex = false, has_tet = false;
  for (const auto& block : mesh.blocks) (block.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
  std::vector<std::int64_t> connectivity;
  if (has_hex && has_tet) {
    b.topology = "Mixed";
    for (const auto& block : mesh.blocks) {
      const int n = fe::nodes_per_element(block.type);
      for (fe::Index e = 0; e < block.num_elements(); ++e) {
        connectivity.push_back(block.type == fe::ElementType::Hex8 ? kXdmfHexahedron : kXdmfTetrahedron);
        const fe::Index* nodes = block.element_nodes(e);
        connectivity.insert(connectivity.end(), nodes, nodes + n);
      }
    }
    b.connectivity_dims = {connectivity.size()};
  } else {
    b.topology = has_tet ? "Tetrahedron" : "Hexahedron";
    b.nodes_per_element = has_tet ? 4 : 8;
    for (const auto& block : mesh.blocks)
      connectivity.insert(connectivity.end(), block.connectivity.begin(), block.connectivity.end());
    b.connectivity_dims = {b.elements, static_cast<hsize_t>(b.nodes_per_element)};
  }
  const std::string group = "/bodies/" + body_name;
  h5::write_dataset(m.file.get(), group + "/connectivity", b.connectivity_dims, connectivity.data(), m.name);
  std::vector<double> reference(b.nodes * 3);
  for (std::size_t i = 0; i < b.nodes; ++i) {
    reference[3 * i] = mesh.x[i];
    reference[3 * i + 1] = mesh.y[i];
    reference[3 * i + 2] = mesh.z[i];
  }
  h5::write_dataset(m.file.get(), group + "/reference_coordinates", {b.nodes, 3}, reference.data(), m.name);
  m.bodies.push_back(std::move(b));
  return static_cast<BodyId>(m.bodies.size() - 1);
}

void FieldWriter::begin_snapshot(double time) {
  Impl& m = *impl_;
  m.require_open("begin_snapshot");
  if (m.in_snapshot) throw OutputError(m.name + ": begin_snapshot without end_snapshot");
  const std::string group = "snapshots/" + snapshot_name(m.next_index);
  m.snapshot_group = h5::require_group(m.file.get(), group, m.name);
  h5::write_attribute(m.snapshot_group.get(), "time", time, m.name);
  m.snapshots.push_back({m.next_index++, time, {}});
  m.in_snapshot = true;
}

void FieldWriter::write_body(BodyId id, std::span<const double> x, std::span<const double> y, std::span<const double> z,
                             const std::map<std::string, std::vector<double>>& point_fields,
                             const std::map<std::string, std::vector<double>>& cell_fields) {
  Impl& m = *impl_;
  m.require_open("write_body");
  if (!m.in_snapshot) throw OutputError(m.name + ": write_body outside begin_snapshot / end_snapshot");
  if (id < 0 || static_cast<std::size_t>(id) >= m.bodies.size()) throw OutputError(m.name + ": unknown body id");
  const Impl::Body& b = m.bodies[static_cast<std::size_t>(id)];
  Impl::Snapshot& snap = m.snapshots.back();
  for (const auto& w : snap.bodies)
    if (w.body == id) throw OutputError(m.name + ": body " + b.name + " written twice in one snapshot");
  if (x.size() != b.nodes || y.size() != b.nodes || z.size() != b.nodes)
    throw OutputError(m.name + ": " + b.name + ": coordinates need " + std::to_string(b.nodes) + " values each");
  // Validate every field before writing anything.
  auto components = [&](const std::string& field, std::size_t size, std::size_t count, const char* what) {
    for (std::size_t c : {1u, 3u, 6u, 9u})
      if (size == c * count) return c;
    throw OutputError(m.name + ": " + b.name + ": " + what + " field " + field + " has " + std::to_string(size) +
                      " values, not 1, 3, 6 or 9 per " + (std::string(what) == "point" ? "node" : "element") + " (" +
                      std::to_string(count) + ")");
  };
  auto check_name = [&](const std::string& field) {
    if (field == "coordinates" || field.empty() || field.find('/') != std::string::npos ||
        point_fields.count(field) + cell_fields.count(field) > 1)
      throw OutputError(m.name + ": " + b.name + ": bad or repeated field name '" + field + "'");
  };
  for (const auto& [field, values] : point_fields) {
    check_name(field);
    components(field, values.size(), b.nodes, "point");
  }
  for (const auto& [field, values] : cell_fields) {
    check_name(field);
    components(field, values.size(), b.elements, "cell");
  }

  h5::Handle group = h5::require_group(m.snapshot_group.get(), b.name, m.name);
  std::vector<double> xyz(b.nodes * 3);
  for (std::size_t i = 0; i < b.nodes; ++i) {
    xyz[3 * i] = x[i];
    xyz[3 * i + 1] = y[i];
    xyz[3 * i + 2] = z[i];
  }
  h5::write_dataset(group.get(), "coordinates", {b.nodes, 3}, xyz.data(), m.name);
  Impl::Written written{id, {}};
  auto write_field = [&](const std::string& field, const std::vector<double>& values, std::size_t count, bool cell) {
    const std::size_t c = values.size() / std::max<std::size_t>(count, 1);
    std::vector<hsize_t> dims = c == 1 ? std::vector<hsize_t>{count} : std::vector<hsize_t>{count, c};
    h5::write_dataset(group.get(), field, dims, values.data(), m.name);
    written.fields.push_back({field, cell, dims});
  };
  for (const auto& [field, values] : point_fields) write_field(field, values, b.nodes, false);
  for (const auto& [field, values] : cell_fields) write_field(field, values, b.elements, true);
  snap.bodies.push_back(std::move(written));
}

void FieldWriter::write_model(BodyId body, const fe::Model& model) {
  const std::size_t n = static_cast<std::size_t>(model.num_nodes());
  std::vector<double> displacement(3 * n), velocity(3 * n);
  for (fe::Index i = 0; i < model.num_nodes(); ++i) {
    const fe::Vec3 u = model.displacement(i), v = model.velocity(i);
    for (int c = 0; c < 3; ++c) {
      displacement[3 * static_cast<std::size_t>(i) + c] = u[c];
      velocity[3 * static_cast<std::size_t>(i) + c] = v[c];
    }
  }
  const auto& x = model.positions();
  write_body(body, x[0], x[1], x[2], {{"displacement", displacement}, {"velocity", velocity}},
             {{"von_mises", model.element_von_mises()}});
}

void FieldWriter::end_snapshot() {
  Impl& m = *impl_;
  m.require_open("end_snapshot");
  if (!m.in_snapshot) throw OutputError(m.name + ": end_snapshot without begin_snapshot");
  m.snapshot_group.reset();
  m.in_snapshot = false;
  h5::check(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), m.name, "flushing");
}

void FieldWriter::close(const Attributes& final_attributes) {
  Impl& m = *impl_;
  m.require_open("close");
  if (m.in_snapshot) end_snapshot();
  std::vector<double> times;
  for (const auto& s : m.snapshots) times.push_back(s.time);
  h5::write_dataset(m.file.get(), "times", {times.size()}, times.data(), m.name);
  if (!final_attributes.empty()) {
    h5::Handle root(H5Gopen2(m.file.get(), "/", H5P_DEFAULT), H5Gclose);
    h5::write_attributes(root.get(), final_attributes, m.name);
  }
  m.open = false;
  h5::close_and_publish(m.file, m.partial, m.h5_path, m.options.keep_partial, m.name);

  // The XDMF: a temporal collection of spatial collections, one grid per body.
  const std::string h5_name = m.h5_path.filename().string();
  auto data_item = [&](const std::vector<hsize_t>& dims, bool integer, const std::string& path,
                       const std::string& indent) {
    return indent + "<DataItem Dimensions=\"" + dims_text(dims) + "\" NumberType=\"" + (integer ? "Int" : "Float") +
           "\" Precision=\"8\" Format=\"HDF\">" + xml_escape(h5_name) + ":" + xml_escape(path) + "</DataItem>\n";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < m.snapshots.size(); ++k) {
    const Impl::Snapshot& snap = m.snapshots[k];
    const std::string snap_path = "/snapshots/" + snapshot_name(snap.index);
    x << "      <Grid Name=\"snapshot_" << snapshot_name(snap.index)
      << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "        <Time Value=\"" << time_text(snap.time) << "\"/>\n";
    for (const auto& w : snap.bodies) {
      const Impl::Body& b = m.bodies[static_cast<std::size_t>(w.body)];
      const std::string body_path = snap_path + "/" + b.name;
      // The time again on each grid: readers that look for it on the uniform grids find it.
      x << "        <Grid Name=\"" << xml_escape(b.name) << "\" GridType=\"Uniform\">\n"
        << "          <Time Value=\"" << time_text(snap.time) << "\"/>\n";
      x << "          <Topology TopologyType=\"" << b.topology << "\" NumberOfElements=\"" << b.elements << "\"";
      if (b.nodes_per_element > 0) x << " NodesPerElement=\"" << b.nodes_per_element << "\"";
      x << ">\n"
        << data_item(b.connectivity_dims, true, "/bodies/" + b.name + "/connectivity", "            ")
        << "          </Topology>\n"
        << "          <Geometry GeometryType=\"XYZ\">\n"
        << data_item({b.nodes, 3}, false, body_path + "/coordinates", "            ") << "          </Geometry>\n";
      for (const auto& f : w.fields) {
        const std::size_t c = f.dims.size() == 1 ? 1 : static_cast<std::size_t>(f.dims[1]);
        x << "          <Attribute Name=\"" << xml_escape(f.name) << "\" AttributeType=\"" << attribute_type(c)
          << "\" Center=\"" << (f.cell ? "Cell" : "Node") << "\">\n"
          << data_item(f.dims, false, body_path + "/" + f.name, "            ") << "          </Attribute>\n";
      }
      x << "        </Grid>\n";
    }
    x << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  try {
    write_file_atomically(m.xdmf, x.str());
  } catch (const std::exception& e) {
    throw OutputError(m.xdmf.string() + ": " + e.what());
  }
}

std::size_t FieldWriter::copy_snapshots(const fs::path& source, std::span<const double> times) {
  Impl& m = *impl_;
  m.require_open("copy_snapshots");
  if (!m.snapshots.empty() || m.in_snapshot) throw OutputError(m.name + ": copy_snapshots after a snapshot");
  m.next_index = times.size();
  std::error_code ec;
  if (source.empty() || !fs::exists(source, ec)) return 0;
  // A run killed before its first flush leaves a file HDF5 cannot open.
  if (!h5::can_open(source)) return 0;
  h5::silence_errors();
  const hid_t opened = H5Fopen(source.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (opened < 0) return 0;
  h5::Handle from(opened, H5Fclose);
  h5::Handle link_options(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(link_options.get(), 1);
  std::size_t copied = 0;
  for (; copied < times.size(); ++copied) {
    const std::string path = "snapshots/" + snapshot_name(copied);
    if (H5Lexists(from.get(), "snapshots", H5P_DEFAULT) <= 0 || H5Lexists(from.get(), path.c_str(), H5P_DEFAULT) <= 0)
      break;
    h5::Handle group(H5Gopen2(from.get(), path.c_str(), H5P_DEFAULT), H5Gclose);
    if (group.get() < 0 || H5Aexists(group.get(), "time") <= 0 ||
        h5::read_number_attribute(group.get(), "time") != times[copied])
      break;
    bool complete = true;
    for (const Impl::Body& b : m.bodies) complete = complete && H5Lexists(group.get(), b.name.c_str(), H5P_DEFAULT) > 0;
    if (!complete) break;
    h5::check(H5Ocopy(from.get(), path.c_str(), m.file.get(), path.c_str(), H5P_DEFAULT, link_options.get()), m.name,
              "copying " + path + " from " + source.string());
    // The XDMF of the copied snapshot: write_model's fields for every body.
    Impl::Snapshot snap{copied, times[copied], {}};
    for (std::size_t id = 0; id < m.bodies.size(); ++id) {
      const Impl::Body& b = m.bodies[id];
      snap.bodies.push_back({static_cast<BodyId>(id),
                             {{"displacement", false, {b.nodes, 3}},
                              {"velocity", false, {b.nodes, 3}},
                              {"von_mises", true, {b.elements}}}});
    }
    m.snapshots.push_back(std::move(snap));
  }
  h5::check(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), m.name, "flushing");
  return copied;
}

std::size_t FieldWriter::snapshots() const { return impl_->snapshots.size(); }
const fs::path& FieldWriter::hdf5_path() const { return impl_->h5_path; }
const fs::path& FieldWriter::xdmf_path() const { return impl_->xdmf; }

}  // namespace cosim::app
