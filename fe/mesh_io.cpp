// Mesh file dispatch and the VTU / PVD writers (readers: mesh_io_msh.cpp,
// mesh_io_inp.cpp).
#include "fe/mesh_io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <istream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "fe/error.hpp"
#include "fe/geometry.hpp"
#include "fe/mesh_io_detail.hpp"

namespace cosim::fe {

using namespace detail;

namespace {

// DataArray elements appear, each preceded by its byte count as UInt64.
struct AppendedArrays {
  std::string headers;
  std::vector<std::string> payloads;
  std::uint64_t offset = 0;

  template <class T>
  std::string add(const std::vector<T>& values) {
    std::string bytes(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    const std::string attribute = "offset=\"" + std::to_string(offset) + "\"";
    offset += sizeof(std::uint64_t) + bytes.size();
    payloads.push_back(std::move(bytes));
    return attribute;
  }
};

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

Mesh read_mesh(const std::string& path) {
  const std::string extension = upper(std::filesystem::path(path).extension().string());
  if (extension == ".MSH") return read_gmsh_msh(path);
  if (extension == ".INP") return read_abaqus_inp(path);
  throw InvalidParameter("--mesh", "'" + path + "' has an unsupported extension (expected .msh or .inp)");
}

void write_vtu(const std::string& path, const Mesh& mesh, std::span<const double> x, std::span<const double> y,
               std::span<const double> z, const std::map<std::string, std::vector<double>>& point_fields,
               const std::map<std::string, std::vector<double>>& cell_fields) {
  const std::size_t num_points = mesh.x.size();
  const std::size_t num_cells = static_cast<std::size_t>(mesh.num_elements());
  if (x.size() != num_points || y.size() != num_points || z.size() != num_points)
    throw InvalidParameter("coordinates", "need " + std::to_string(num_points) + " values per component, got " +
                                              std::to_string(x.size()) + ", " + std::to_string(y.size()) + ", " +
                                              std::to_string(z.size()));
  auto components_of = [](const std::string& field, std::size_t size, std::size_t count,
                          std::initializer_list<std::size_t> allowed) {
    for (std::size_t c : allowed)
      if (size == c * count) return c;
    std::string list;
    for (std::size_t c : allowed) list += (list.empty() ? "" : ", ") + std::to_string(c);
    throw InvalidParameter(field, "has " + std::to_string(size) + " values for " + std::to_string(count) +
                                      " entities; expected " + list + " per entity");
  };

  AppendedArrays arrays;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\""
      << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") << "\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << num_points << "\" NumberOfCells=\"" << num_cells << "\">\n";

  xml << "      <PointData>\n";
  for (const auto& [name, values] : point_fields) {
    const std::size_t components = components_of(name, values.size(), num_points, {1, 3});
    xml << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(name) << "\" NumberOfComponents=\"" << components
        << "\" format=\"appended\" " << arrays.add(values) << "/>\n";
  }
  xml << "      </PointData>\n      <CellData>\n";
  for (const auto& [name, values] : cell_fields) {
    const std::size_t components = components_of(name, values.size(), num_cells, {1, 3, 6, 9});
    xml << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(name) << "\" NumberOfComponents=\"" << components
        << "\" format=\"appended\" " << arrays.add(values) << "/>\n";
  }
  xml << "      </CellData>\n";

  std::vector<double> points(3 * num_points);
  for (std::size_t i = 0; i < num_points; ++i) {
    points[3 * i] = x[i];
    points[3 * i + 1] = y[i];
    points[3 * i + 2] = z[i];
  }
  xml << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
      << arrays.add(points) << "/>\n      </Points>\n";

  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  connectivity.reserve(num_cells * 8);
  offsets.reserve(num_cells);
  types.reserve(num_cells);
  for (const auto& block : mesh.blocks) {
    // VTK_HEXAHEDRON = 12 and VTK_TETRA = 10 share the C3D8 / C3D4 node order (VTK
    // file formats, "Linear cell types").
    const std::uint8_t vtk_type = block.type == ElementType::Hex8 ? 12 : 10;
    const int npe = nodes_per_element(block.type);
    for (Index e = 0; e < block.num_elements(); ++e) {
      const Index* nodes = block.element_nodes(e);
      connectivity.insert(connectivity.end(), nodes, nodes + npe);
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
      types.push_back(vtk_type);
    }
  }
  xml << "      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" " << arrays.add(connectivity)
      << "/>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" " << arrays.add(offsets) << "/>\n"
      << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" " << arrays.add(types) << "/>\n"
      << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";

  write_atomically(path, [&](std::ostream& out) {
    out << xml.str();
    for (const auto& payload : arrays.payloads) {
      const std::uint64_t bytes = payload.size();
      out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
  });
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& series) {
  write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
        << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") << "\">\n"
        << "  <Collection>\n";
    for (const auto& [time, file] : series) {
      if (!std::isfinite(time)) throw InvalidParameter("time", "non-finite time for '" + file + "'");
      out << "    <DataSet timestep=\"" << format_real(time) << "\" group=\"\" part=\"0\" file=\"" << xml_escape(file)
          << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace cosim::fe
