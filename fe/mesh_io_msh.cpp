// Gmsh MSH 4.1 ASCII reader.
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

// ---------------------------------------------------------------------------------
// Gmsh MSH 4.1 ASCII (Gmsh reference manual, section "MSH file format", version 4.1)
// ---------------------------------------------------------------------------------

// Whitespace-separated tokens with the 1-based line of the current token.
class TokenReader {
 public:
  TokenReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  // False at end of file.
  bool next(std::string_view& token) {
    for (;;) {
      while (pos_ < line_.size() && std::isspace(static_cast<unsigned char>(line_[pos_]))) ++pos_;
      if (pos_ < line_.size()) break;
      if (!std::getline(in_, line_)) return false;
      ++line_number_;
      pos_ = 0;
    }
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !std::isspace(static_cast<unsigned char>(line_[pos_]))) ++pos_;
    token = std::string_view(line_).substr(start, pos_ - start);
    return true;
  }

  // The unread remainder of the current line (then moves past it).
  std::string_view rest_of_line() {
    std::string_view rest = std::string_view(line_).substr(std::min(pos_, line_.size()));
    pos_ = line_.size();
    return trim(rest);
  }

  std::string_view expect(const std::string& what) {
    std::string_view token;
    if (!next(token))
      throw error("unexpected end of file while reading " + what +
                  (section_.empty() ? std::string() : " in $" + section_ + " (missing $End" + section_ + ")"));
    return token;
  }

  std::int64_t integer(const std::string& what) {
    const std::string_view token = expect(what);
    std::int64_t value = 0;
    if (!parse_integer(token, value)) throw bad_token(token, "an integer " + what);
    return value;
  }

  double real(const std::string& what) {
    const std::string_view token = expect(what);
    double value = 0;
    if (!parse_real(token, value)) throw bad_token(token, "a finite number " + what);
    return value;
  }

  // A count that must fit in Index.
  Index count(const std::string& what) {
    const std::int64_t value = integer(what);
    if (value < 0 || value > std::numeric_limits<Index>::max())
      throw error(what + " " + std::to_string(value) + " is out of range");
    return static_cast<Index>(value);
  }

  void expect_end(const std::string& section) {
    const std::string_view token = expect("$End" + section);
    if (token != "$End" + section)
      throw error("expected $End" + section + ", got '" + std::string(token) +
                  "' (section longer than its header announces?)");
  }

  MeshFileError error(const std::string& reason) const { return MeshFileError(name_, line_number_, reason); }
  MeshFileError bad_token(std::string_view token, const std::string& expected) const {
    if (!token.empty() && token.front() == '$')
      return error("section $" + section_ + " is truncated: expected " + expected + ", got '" + std::string(token) +
                   "'");
    return error("bad number: expected " + expected + ", got '" + std::string(token) + "'");
  }

  void set_section(std::string section) { section_ = std::move(section); }
  int line_number() const { return line_number_; }
  const std::string& name() const { return name_; }

 private:
  std::istream& in_;
  std::string name_;
  std::string line_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
  std::string section_;
};

// Nodes per element of the Gmsh element types (GmshDefines.h, MSH_* constants), used
// to skip types we do not read; -1 for types not listed.
int gmsh_nodes_per_element(std::int64_t type) {
  static constexpr int kCounts[] = {-1, 2,  3,  4,  4, 8,  6,  5,  3,  6,  9, 10, 27, 18, 14, 1,
                                    8,  20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5,  6,  20, 35, 56};
  if (type >= 1 && type < static_cast<std::int64_t>(std::size(kCounts))) return kCounts[type];
  if (type == 92) return 64;   // MSH_HEX_64
  if (type == 93) return 125;  // MSH_HEX_125
  return -1;
}

// Header counts reserve at most this many entries up front (the rest grow as read).
constexpr std::size_t kReserveLimit = std::size_t{1} << 20;

struct GmshReader {
  TokenReader tokens;
  Mesh mesh;
  std::map<std::pair<int, int>, std::string> physical_names;         // (dim, tag) -> name
  std::map<std::pair<int, int>, std::vector<int>> entity_physicals;  // (dim, entity) -> tags
  std::unordered_map<std::int64_t, Index> node_index;                // node tag -> dense
  std::map<std::pair<int, int>, std::size_t> block_of;               // (type, physical) -> block
  // Physical volume groups as element sets, as (block, local element) until the
  // block offsets are known.
  std::map<std::string, std::vector<std::pair<std::size_t, Index>>> pending_element_sets;
  bool have_nodes = false, have_elements = false;

  GmshReader(std::istream& in, const std::string& name) : tokens(in, name) {}

  std::string physical_name(int dim, int tag, const char* prefix) const {
    const auto it = physical_names.find({dim, tag});
    if (it != physical_names.end()) return it->second;
    return std::string(prefix) + std::to_string(tag);
  }

  const std::vector<int>& physicals_of(int dim, int entity) const {
    static const std::vector<int> none;
    const auto it = entity_physicals.find({dim, entity});
    return it == entity_physicals.end() ? none : it->second;
  }

  void read_format() {
    tokens.set_section("MeshFormat");
    const std::string version(tokens.expect("version"));
    const std::int64_t file_type = tokens.integer("file type");
    tokens.integer("data size");
    if (version != "4.1")
      throw tokens.error("MSH version " + version +
                         " is not supported, only 4.1 ASCII (re-export with gmsh -format msh41)");
    if (file_type != 0) throw tokens.error("binary MSH is not supported, only 4.1 ASCII (save with Mesh.Binary = 0)");
    tokens.expect_end("MeshFormat");
  }

  void read_physical_names() {
    tokens.set_section("PhysicalNames");
    const Index count = tokens.count("number of physical names");
    for (Index i = 0; i < count; ++i) {
      const int dim = static_cast<int>(tokens.integer("physical dimension"));
      const int tag = static_cast<int>(tokens.integer("physical tag"));
      std::string_view name = tokens.rest_of_line();
      if (name.size() < 2 || name.front() != '"' || name.back() != '"')
        throw tokens.error("physical name must be in double quotes, got '" + std::string(name) + "'");
      physical_names[{dim, tag}] = std::string(name.substr(1, name.size() - 2));
    }
    tokens.expect_end("PhysicalNames");
  }

  void read_entities() {
    tokens.set_section("Entities");
    Index counts[4];
    counts[0] = tokens.count("number of points");
    counts[1] = tokens.count("number of curves");
    counts[2] = tokens.count("number of surfaces");
    counts[3] = tokens.count("number of volumes");
    for (int dim = 0; dim < 4; ++dim)
      for (Index i = 0; i < counts[dim]; ++i) {
        const int tag = static_cast<int>(tokens.integer("entity tag"));
        // Points carry X Y Z, higher entities a bounding box min XYZ max XYZ.
        for (int c = 0; c < (dim == 0 ? 3 : 6); ++c) tokens.real("entity coordinate");
        const Index num_physicals = tokens.count("number of physical tags");
        auto& tags = entity_physicals[{dim, tag}];
        for (Index p = 0; p < num_physicals; ++p) tags.push_back(static_cast<int>(tokens.integer("physical tag")));
        if (dim > 0) {
          const Index num_bounding = tokens.count("number of bounding entities");
          for (Index b = 0; b < num_bounding; ++b) tokens.integer("bounding entity tag");
        }
      }
    tokens.expect_end("Entities");
  }

  void read_nodes() {
    tokens.set_section("Nodes");
    const Index num_blocks = tokens.count("number of entity blocks");
    const Index num_nodes = tokens.count("number of nodes");
    const int header_line = tokens.line_number();
    const std::int64_t min_tag = tokens.integer("minimum node tag");
    const std::int64_t max_tag = tokens.integer("maximum node tag");
    // The header's count sizes the arrays only up to a bound: a wrong header must end in
    // the count check below, not in a huge allocation.
    const std::size_t reserve = std::min<std::size_t>(static_cast<std::size_t>(num_nodes), kReserveLimit);
    node_index.reserve(reserve);
    mesh.x.reserve(mesh.x.size() + reserve);
    mesh.y.reserve(mesh.y.size() + reserve);
    mesh.z.reserve(mesh.z.size() + reserve);
    std::int64_t read_nodes = 0;
    std::vector<std::int64_t> block_tags;
    std::vector<int> tag_lines;
    for (Index b = 0; b < num_blocks; ++b) {
      const std::int64_t entity_dim = tokens.integer("entity dimension");
      tokens.integer("entity tag");
      const std::int64_t parametric = tokens.integer("parametric flag");
      const Index in_block = tokens.count("number of nodes in block");
      read_nodes += in_block;
      if (read_nodes > num_nodes)
        throw tokens.error("the node blocks hold more nodes than the $Nodes header's " + std::to_string(num_nodes) +
                           " (line " + std::to_string(header_line) + ")");
      // Tags come first, then the coordinates in the same order.
      block_tags.resize(in_block);
      tag_lines.resize(in_block);
      for (Index i = 0; i < in_block; ++i) {
        block_tags[i] = tokens.integer("node tag");
        tag_lines[i] = tokens.line_number();
        if (block_tags[i] < min_tag || block_tags[i] > max_tag)
          throw tokens.error("node tag " + std::to_string(block_tags[i]) + " outside the header's range " +
                             std::to_string(min_tag) + ".." + std::to_string(max_tag) + " (line " +
                             std::to_string(header_line) + ")");
      }
      for (Index i = 0; i < in_block; ++i) {
        const double px = tokens.real("node x");
        const double py = tokens.real("node y");
        const double pz = tokens.real("node z");
        if (parametric != 0)
          for (std::int64_t d = 0; d < entity_dim; ++d) tokens.real("parametric coordinate");
        const auto [it, inserted] = node_index.emplace(block_tags[i], mesh.num_nodes());
        if (!inserted)
          throw MeshFileError(tokens.name(), tag_lines[i], "duplicate node tag " + std::to_string(block_tags[i]));
        mesh.add_node(px, py, pz);
      }
    }
    if (read_nodes != num_nodes)
      throw MeshFileError(tokens.name(), header_line,
                          "the $Nodes header announces " + std::to_string(num_nodes) + " nodes, its " +
                              std::to_string(num_blocks) + " blocks hold " + std::to_string(read_nodes));
    tokens.expect_end("Nodes");
    have_nodes = true;
  }

  Index node_of(std::int64_t tag) const {
    const auto it = node_index.find(tag);
    if (it == node_index.end()) throw tokens.error("element refers to unknown node tag " + std::to_string(tag));
    return it->second;
  }

  void read_elements() {
    if (!have_nodes) throw tokens.error("$Elements before $Nodes");
    tokens.set_section("Elements");
    const Index num_blocks = tokens.count("number of entity blocks");
    const Index num_elements = tokens.count("number of elements");
    const int header_line = tokens.line_number();
    const std::int64_t min_tag = tokens.integer("minimum element tag");
    const std::int64_t max_tag = tokens.integer("maximum element tag");
    std::int64_t read_elements = 0;
    // An element tag within the header's range (Gmsh manual, MSH 4.1 $Elements).
    auto element_tag = [&] {
      const std::int64_t tag = tokens.integer("element tag");
      if (tag < min_tag || tag > max_tag)
        throw tokens.error("element tag " + std::to_string(tag) + " outside the header's range " +
                           std::to_string(min_tag) + ".." + std::to_string(max_tag) + " (line " +
                           std::to_string(header_line) + ")");
      return tag;
    };
    Index nodes[8];
    for (Index b = 0; b < num_blocks; ++b) {
      const int entity_dim = static_cast<int>(tokens.integer("entity dimension"));
      const int entity_tag = static_cast<int>(tokens.integer("entity tag"));
      const std::int64_t type = tokens.integer("element type");
      const Index in_block = tokens.count("number of elements in block");
      read_elements += in_block;
      if (read_elements > num_elements)
        throw tokens.error("the element blocks hold more elements than the $Elements header's " +
                           std::to_string(num_elements) + " (line " + std::to_string(header_line) + ")");
      const auto& physicals = physicals_of(entity_dim, entity_tag);

      if (entity_dim == 3) {
        if (type != 4 && type != 5)
          throw tokens.error("unsupported volume element type " + std::to_string(type) +
                             " (only 4 = tet4 and 5 = hex8; re-mesh first order, no prisms or pyramids)");
        const ElementType element_type = type == 5 ? ElementType::Hex8 : ElementType::Tet4;
        const int npe = nodes_per_element(element_type);
        const int group = physicals.empty() ? 0 : physicals.front();
        auto [slot, created] = block_of.emplace(std::pair{static_cast<int>(type), group}, mesh.blocks.size());
        if (created) {
          ElementBlock block;
          block.type = element_type;
          block.name = physical_name(3, group, "volume_");
          mesh.blocks.push_back(std::move(block));
        }
        ElementBlock& block = mesh.blocks[slot->second];
        block.connectivity.reserve(block.connectivity.size() +
                                   std::min<std::size_t>(static_cast<std::size_t>(in_block), kReserveLimit) * npe);
        for (Index e = 0; e < in_block; ++e) {
          const std::int64_t tag = element_tag();
          for (int a = 0; a < npe; ++a) nodes[a] = node_of(tokens.integer("element node tag"));
          // Gmsh's hex and tet node orders equal C3D8 / C3D4 (Gmsh manual, "Node
          // ordering"), so a right-handed element has positive volume.
          const double volume = element_volume(element_type, mesh.x, mesh.y, mesh.z, nodes);
          if (!(volume > 0.0))
            throw tokens.error("element " + std::to_string(tag) + " (" + to_string(element_type) +
                               ") has non-positive volume " + format_real(volume));
          const Index local = block.num_elements();
          block.connectivity.insert(block.connectivity.end(), nodes, nodes + npe);
          for (int p : physicals)
            pending_element_sets[physical_name(3, p, "volume_")].emplace_back(slot->second, local);
        }
        continue;
      }

      const bool node_set_type = (entity_dim == 2 && (type == 2 || type == 3)) || (entity_dim == 0 && type == 15);
      const int npe = gmsh_nodes_per_element(type);
      if (npe < 0) throw tokens.error("unknown element type " + std::to_string(type));
      const char* prefix = entity_dim == 0 ? "point_" : entity_dim == 1 ? "curve_" : "surface_";
      std::vector<std::vector<Index>*> sets;
      if (node_set_type)
        for (int p : physicals) sets.push_back(&mesh.node_sets[physical_name(entity_dim, p, prefix)]);
      for (Index e = 0; e < in_block; ++e) {
        element_tag();
        for (int a = 0; a < npe; ++a) {
          const std::int64_t tag = tokens.integer("element node tag");
          if (!sets.empty()) {
            const Index node = node_of(tag);
            for (auto* set : sets) set->push_back(node);
          }
        }
      }
    }
    if (read_elements != num_elements)
      throw MeshFileError(tokens.name(), header_line,
                          "the $Elements header announces " + std::to_string(num_elements) + " elements, its " +
                              std::to_string(num_blocks) + " blocks hold " + std::to_string(read_elements));
    tokens.expect_end("Elements");
    have_elements = true;
  }

  void skip_section(const std::string& section) {
    tokens.set_section(section);
    const std::string end = "$End" + section;
    for (;;) {
      if (tokens.expect("$End" + section) == end) return;
    }
  }

  Mesh read() {
    std::string_view token;
    bool first = true;
    while (tokens.next(token)) {
      if (token.size() < 2 || token.front() != '$')
        throw tokens.error("expected a section header such as $Nodes, got '" + std::string(token) + "'");
      const std::string section(token.substr(1));
      if (first && section != "MeshFormat")
        throw tokens.error("not a Gmsh MSH file: expected $MeshFormat first, got '" + std::string(token) + "'");
      first = false;
      if (section == "MeshFormat")
        read_format();
      else if (section == "PhysicalNames")
        read_physical_names();
      else if (section == "Entities")
        read_entities();
      else if (section == "Nodes")
        read_nodes();
      else if (section == "Elements")
        read_elements();
      else
        skip_section(section);
      tokens.set_section("");
    }
    if (first) throw MeshFileError(tokens.name(), 0, "empty file");
    if (!have_nodes) throw MeshFileError(tokens.name(), 0, "no $Nodes section");
    if (!have_elements) throw MeshFileError(tokens.name(), 0, "no $Elements section");
    if (mesh.num_elements() == 0) throw MeshFileError(tokens.name(), 0, "no volume elements (type 5 hex8 or 4 tet4)");

    std::vector<Index> offsets(mesh.blocks.size(), 0);
    for (std::size_t b = 1; b < mesh.blocks.size(); ++b)
      offsets[b] = offsets[b - 1] + mesh.blocks[b - 1].num_elements();
    for (auto& [name, members] : pending_element_sets) {
      auto& set = mesh.element_sets[name];
      set.reserve(members.size());
      for (const auto& [block, local] : members) set.push_back(offsets[block] + local);
      sort_unique(set);
    }
    for (auto& [name, nodes] : mesh.node_sets) sort_unique(nodes);
    drop_unreferenced_nodes(mesh);
    mesh.validate();
    return std::move(mesh);
  }
};

}  // namespace

Mesh read_gmsh_msh(std::istream& in, const std::string& name) { return GmshReader(in, name).read(); }

Mesh read_gmsh_msh(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_gmsh_msh(in, path);
}

}  // namespace cosim::fe
