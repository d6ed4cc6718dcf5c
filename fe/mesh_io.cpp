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

namespace cosim::fe {

namespace {

// ---------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// Whole-token numbers; std::from_chars is locale independent and allocation free.
// A leading '+' (allowed by Abaqus and printf) is not accepted by from_chars itself.
bool parse_integer(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

bool parse_real(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

double element_volume(ElementType type, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& z, const Index* nodes) {
  double p[8][3];
  const int npe = nodes_per_element(type);
  for (int a = 0; a < npe; ++a) {
    p[a][0] = x[nodes[a]];
    p[a][1] = y[nodes[a]];
    p[a][2] = z[nodes[a]];
  }
  if (type == ElementType::Hex8) return hex8_volume(p);
  double q[4][3];
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) q[a][c] = p[a][c];
  return tet4_volume(q);
}

void sort_unique(std::vector<Index>& values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
}

// Drops nodes that no element references (they would carry no mass in the explicit
// solver) and renumbers the rest in their original order; node sets follow.
void drop_unreferenced_nodes(Mesh& mesh) {
  std::vector<Index> new_index(mesh.x.size(), -1);
  for (const auto& block : mesh.blocks)
    for (Index n : block.connectivity) new_index[n] = 0;
  Index next = 0;
  for (auto& slot : new_index)
    if (slot == 0) slot = next++;
  if (next == mesh.num_nodes()) return;
  std::vector<double> x(next), y(next), z(next);
  for (std::size_t i = 0; i < new_index.size(); ++i)
    if (new_index[i] >= 0) {
      x[new_index[i]] = mesh.x[i];
      y[new_index[i]] = mesh.y[i];
      z[new_index[i]] = mesh.z[i];
    }
  mesh.x = std::move(x);
  mesh.y = std::move(y);
  mesh.z = std::move(z);
  for (auto& block : mesh.blocks)
    for (Index& n : block.connectivity) n = new_index[n];
  for (auto& [name, nodes] : mesh.node_sets) {
    std::vector<Index> kept;
    kept.reserve(nodes.size());
    for (Index n : nodes)
      if (new_index[n] >= 0) kept.push_back(new_index[n]);
    nodes = std::move(kept);
  }
}

std::ifstream open_for_reading(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshFileError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  return in;
}

// Writes through `path + ".tmp"` and renames on success, so readers never see a
// half-written file; the temporary is removed when anything fails.
template <class WriteBody>
void write_atomically(const std::string& path, WriteBody&& body) {
  const std::string temporary = path + ".tmp";
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw Error(temporary + ": cannot open for writing: " + std::strerror(errno));
      body(out);
      out.flush();
      if (!out) throw Error(temporary + ": write failed: " + std::strerror(errno));
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) throw Error(path + ": cannot rename " + temporary + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

std::string format_real(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;  // 32 chars always hold the shortest round-trip form of a double
  return std::string(buffer, end);
}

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
      return error("section $" + section_ + " is truncated: expected " + expected + ", got '" +
                   std::string(token) + "'");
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
  static constexpr int kCounts[] = {-1, 2,  3,  4,  4,  8,  6,  5,  3,  6,  9,  10, 27, 18, 14, 1,
                                    8,  20, 15, 13, 9,  10, 12, 15, 15, 21, 4,  5,  6,  20, 35, 56};
  if (type >= 1 && type < static_cast<std::int64_t>(std::size(kCounts))) return kCounts[type];
  if (type == 92) return 64;   // MSH_HEX_64
  if (type == 93) return 125;  // MSH_HEX_125
  return -1;
}

struct GmshReader {
  TokenReader tokens;
  Mesh mesh;
  std::map<std::pair<int, int>, std::string> physical_names;       // (dim, tag) -> name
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
    if (file_type != 0)
      throw tokens.error("binary MSH is not supported, only 4.1 ASCII (save with Mesh.Binary = 0)");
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
    tokens.integer("minimum node tag");
    tokens.integer("maximum node tag");
    node_index.reserve(static_cast<std::size_t>(num_nodes));
    mesh.x.reserve(mesh.x.size() + num_nodes);
    mesh.y.reserve(mesh.y.size() + num_nodes);
    mesh.z.reserve(mesh.z.size() + num_nodes);
    std::vector<std::int64_t> block_tags;
    std::vector<int> tag_lines;
    for (Index b = 0; b < num_blocks; ++b) {
      const std::int64_t entity_dim = tokens.integer("entity dimension");
      tokens.integer("entity tag");
      const std::int64_t parametric = tokens.integer("parametric flag");
      const Index in_block = tokens.count("number of nodes in block");
      // Tags come first, then the coordinates in the same order.
      block_tags.resize(in_block);
      tag_lines.resize(in_block);
      for (Index i = 0; i < in_block; ++i) {
        block_tags[i] = tokens.integer("node tag");
        tag_lines[i] = tokens.line_number();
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
    tokens.count("number of elements");
    tokens.integer("minimum element tag");
    tokens.integer("maximum element tag");
    Index nodes[8];
    for (Index b = 0; b < num_blocks; ++b) {
      const int entity_dim = static_cast<int>(tokens.integer("entity dimension"));
      const int entity_tag = static_cast<int>(tokens.integer("entity tag"));
      const std::int64_t type = tokens.integer("element type");
      const Index in_block = tokens.count("number of elements in block");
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
        block.connectivity.reserve(block.connectivity.size() + static_cast<std::size_t>(in_block) * npe);
        for (Index e = 0; e < in_block; ++e) {
          const std::int64_t tag = tokens.integer("element tag");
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
        tokens.integer("element tag");
        for (int a = 0; a < npe; ++a) {
          const std::int64_t tag = tokens.integer("element node tag");
          if (!sets.empty()) {
            const Index node = node_of(tag);
            for (auto* set : sets) set->push_back(node);
          }
        }
      }
    }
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
      if (section == "MeshFormat") read_format();
      else if (section == "PhysicalNames") read_physical_names();
      else if (section == "Entities") read_entities();
      else if (section == "Nodes") read_nodes();
      else if (section == "Elements") read_elements();
      else skip_section(section);
      tokens.set_section("");
    }
    if (first) throw MeshFileError(tokens.name(), 0, "empty file");
    if (!have_nodes) throw MeshFileError(tokens.name(), 0, "no $Nodes section");
    if (!have_elements) throw MeshFileError(tokens.name(), 0, "no $Elements section");
    if (mesh.num_elements() == 0)
      throw MeshFileError(tokens.name(), 0, "no volume elements (type 5 hex8 or 4 tet4)");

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

// ---------------------------------------------------------------------------------
// Abaqus / CalculiX .inp (Abaqus Keywords Reference: *NODE, *ELEMENT, *NSET, *ELSET;
// CalculiX CrunchiX User's Manual, section 7)
// ---------------------------------------------------------------------------------

struct Keyword {
  std::string name;                          // upper case, e.g. "ELEMENT"
  std::map<std::string, std::string> params;  // upper-case key -> value as written
  bool has(const std::string& key) const { return params.count(key) != 0; }
  std::string get(const std::string& key) const {
    const auto it = params.find(key);
    return it == params.end() ? std::string() : it->second;
  }
};

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

Keyword parse_keyword(std::string_view line) {
  Keyword keyword;
  const auto fields = split_fields(line.substr(1));  // drop '*'
  keyword.name = upper(fields.front());
  for (std::size_t i = 1; i < fields.size(); ++i) {
    if (fields[i].empty()) continue;
    const std::size_t equals = fields[i].find('=');
    if (equals == std::string_view::npos)
      keyword.params[upper(fields[i])] = "";
    else
      keyword.params[upper(trim(fields[i].substr(0, equals)))] = std::string(trim(fields[i].substr(equals + 1)));
  }
  return keyword;
}

struct InpBlock {
  std::string name;
  std::string type_name;  // as declared, for messages
  ElementType type;
  std::vector<std::int64_t> node_labels;  // nodes_per_element per element
  std::vector<std::int64_t> element_labels;
  std::vector<int> lines;  // line of each element record
};

struct SetEntry {
  std::int64_t label;
  int line;
};

struct InpReader {
  std::istream& in;
  std::string name;
  int line_number = 0;

  std::vector<double> x, y, z;
  std::unordered_map<std::int64_t, Index> node_index;  // label -> dense, definition order
  std::vector<InpBlock> blocks;
  std::map<std::pair<std::string, int>, std::size_t> block_of;  // (name, type) -> block
  std::unordered_map<std::int64_t, std::pair<std::size_t, Index>> element_of;  // label -> (block, local)
  // Sets keep their labels until the end, when every label is known.
  std::map<std::string, std::vector<SetEntry>> node_sets, element_sets;
  std::map<std::string, std::string> node_set_name, element_set_name;  // upper -> as written
  // *ELEMENT, ELSET=name defines an element set for references only (the block
  // carries the name in the Mesh).
  std::map<std::string, std::vector<SetEntry>> implicit_element_sets;

  InpReader(std::istream& stream, std::string file) : in(stream), name(std::move(file)) {}

  MeshFileError error(const std::string& reason, int line = -1) const {
    return MeshFileError(name, line < 0 ? line_number : line, reason);
  }

  std::int64_t integer(std::string_view field, const std::string& what) const {
    std::int64_t value = 0;
    if (!parse_integer(field, value))
      throw error("bad number: expected an integer " + what + ", got '" + std::string(field) + "'");
    return value;
  }
  double real(std::string_view field, const std::string& what) const {
    double value = 0;
    if (!parse_real(field, value))
      throw error("bad number: expected a finite number " + what + ", got '" + std::string(field) + "'");
    return value;
  }

  static ElementType element_type_of(const std::string& type, bool& known) {
    known = true;
    if (type == "C3D8" || type == "C3D8R" || type == "C3D8I") return ElementType::Hex8;
    if (type == "C3D4") return ElementType::Tet4;
    known = false;
    return ElementType::Hex8;
  }

  // Reads the next non-comment, non-blank line (trimmed); false at end of file.
  bool next_line(std::string& storage, std::string_view& line) {
    while (std::getline(in, storage)) {
      ++line_number;
      line = trim(storage);
      if (line.empty() || line.starts_with("**")) continue;
      return true;
    }
    return false;
  }

  std::vector<SetEntry>& node_set(const std::string& set_name) {
    const std::string key = upper(set_name);
    node_set_name.emplace(key, set_name);
    return node_sets[key];
  }
  std::vector<SetEntry>& element_set(const std::string& set_name) {
    const std::string key = upper(set_name);
    element_set_name.emplace(key, set_name);
    return element_sets[key];
  }

  void node_line(std::string_view line, std::vector<SetEntry>* set) {
    auto fields = split_fields(line);
    if (fields.size() > 1 && fields.back().empty()) fields.pop_back();  // trailing comma
    if (fields.size() < 2 || fields.size() > 4)
      throw error("*NODE record must be 'label, x[, y[, z]]', got '" + std::string(line) + "'");
    const std::int64_t label = integer(fields[0], "node label");
    // Missing or empty coordinates are zero (Abaqus Keywords Reference, *NODE).
    double p[3] = {0.0, 0.0, 0.0};
    for (std::size_t c = 1; c < fields.size(); ++c)
      if (!fields[c].empty()) p[c - 1] = real(fields[c], "node coordinate");
    const auto [it, inserted] = node_index.emplace(label, static_cast<Index>(x.size()));
    if (!inserted) throw error("duplicate node label " + std::to_string(label));
    if (x.size() >= static_cast<std::size_t>(std::numeric_limits<Index>::max()))
      throw error("too many nodes for 32-bit indices");
    x.push_back(p[0]);
    y.push_back(p[1]);
    z.push_back(p[2]);
    if (set) set->push_back({label, line_number});
  }

  // Appends the labels (or the contents of named sets) of one *NSET / *ELSET data line.
  void set_line(std::string_view line, bool generate, std::vector<SetEntry>& target, bool nodes) {
    const auto fields = split_fields(line);
    if (generate) {
      std::vector<std::string_view> values;
      for (auto f : fields)
        if (!f.empty()) values.push_back(f);
      if (values.size() < 2 || values.size() > 3)
        throw error("GENERATE record must be 'first, last[, increment]', got '" + std::string(line) + "'");
      const std::int64_t first = integer(values[0], "first label");
      const std::int64_t last = integer(values[1], "last label");
      const std::int64_t step = values.size() == 3 ? integer(values[2], "increment") : 1;
      if (step <= 0 || last < first)
        throw error("GENERATE needs first <= last and increment > 0, got '" + std::string(line) + "'");
      if ((last - first) / step > 100'000'000) throw error("GENERATE range too large");
      for (std::int64_t label = first; label <= last; label += step) target.push_back({label, line_number});
      return;
    }
    for (auto field : fields) {
      if (field.empty()) continue;
      std::int64_t label = 0;
      if (parse_integer(field, label)) {
        target.push_back({label, line_number});
        continue;
      }
      // A set name: Abaqus allows sets in set definitions.
      const std::string key = upper(field);
      const std::vector<SetEntry>* source = nullptr;
      if (nodes) {
        const auto it = node_sets.find(key);
        if (it != node_sets.end()) source = &it->second;
      } else {
        const auto it = element_sets.find(key);
        if (it != element_sets.end()) source = &it->second;
        const auto implicit = implicit_element_sets.find(key);
        if (!source && implicit != implicit_element_sets.end()) source = &implicit->second;
      }
      if (!source)
        throw error(std::string("'") + std::string(field) + "' is neither a label nor a defined " +
                    (nodes ? "node" : "element") + " set");
      if (source == &target) continue;  // a set including itself adds nothing
      target.insert(target.end(), source->begin(), source->end());
    }
  }

  Mesh read() {
    std::string storage;
    std::string_view line;
    bool have_line = next_line(storage, line);
    while (have_line) {
      if (!line.starts_with("*")) throw error("data line outside any keyword: '" + std::string(line) + "'");
      // Keyword lines continue over lines ending in a comma (Abaqus Analysis User's
      // Guide, "Input syntax rules").
      std::string keyword_text(line);
      while (!keyword_text.empty() && keyword_text.back() == ',') {
        if (!next_line(storage, line)) break;
        keyword_text += std::string(line);
      }
      const Keyword keyword = parse_keyword(keyword_text);
      const int keyword_line = line_number;
      if (keyword.name == "INCLUDE" || keyword.has("INPUT"))
        throw error("*" + keyword.name + " with INPUT= (external file) is not supported; inline the data");

      if (keyword.name == "NODE") {
        if (keyword.has("SYSTEM") && upper(keyword.get("SYSTEM")) != "R")
          throw error("*NODE, SYSTEM=" + keyword.get("SYSTEM") + " is not supported (rectangular only)");
        std::vector<SetEntry>* set = keyword.has("NSET") ? &node_set(keyword.get("NSET")) : nullptr;
        while ((have_line = next_line(storage, line)) && !line.starts_with("*")) node_line(line, set);
        continue;
      }

      if (keyword.name == "ELEMENT") {
        const std::string type_name = upper(keyword.get("TYPE"));
        if (type_name.empty()) throw error("*ELEMENT without TYPE=");
        bool known = false;
        const ElementType type = element_type_of(type_name, known);
        if (!known)
          throw error("unsupported element type " + type_name + " (supported: C3D8, C3D8R, C3D8I, C3D4)");
        const std::string block_name = keyword.has("ELSET") ? keyword.get("ELSET") : type_name;
        auto [slot, created] = block_of.emplace(std::pair{upper(block_name), static_cast<int>(type)}, blocks.size());
        if (created) blocks.push_back(InpBlock{block_name, type_name, type, {}, {}, {}});
        const std::size_t b = slot->second;
        std::vector<SetEntry>* implicit =
            keyword.has("ELSET") ? &implicit_element_sets[upper(keyword.get("ELSET"))] : nullptr;
        const int npe = nodes_per_element(type);
        std::vector<std::int64_t> record;
        int record_line = 0;
        while ((have_line = next_line(storage, line)) && !line.starts_with("*")) {
          if (record.empty()) record_line = line_number;
          for (auto field : split_fields(line)) {
            if (field.empty()) continue;  // the trailing comma of a continued record
            if (record.size() == static_cast<std::size_t>(npe + 1))
              throw error("element record has more than " + std::to_string(npe + 1) + " values (label + " +
                          std::to_string(npe) + " nodes for " + type_name + ")");
            record.push_back(integer(field, record.empty() ? "element label" : "node label"));
          }
          if (record.size() < static_cast<std::size_t>(npe + 1)) {
            // Abaqus continues a data line only after a trailing comma (Keywords
            // Reference, *ELEMENT data lines); anything else is a short record.
            if (!line.ends_with(',')) break;
            continue;
          }
          InpBlock& block = blocks[b];
          const std::int64_t label = record[0];
          const auto [it, inserted] = element_of.emplace(label, std::pair{b, static_cast<Index>(block.element_labels.size())});
          if (!inserted) throw error("duplicate element label " + std::to_string(label), record_line);
          block.element_labels.push_back(label);
          block.node_labels.insert(block.node_labels.end(), record.begin() + 1, record.end());
          block.lines.push_back(record_line);
          if (implicit) implicit->push_back({label, record_line});
          record.clear();
        }
        if (!record.empty())
          throw error("element record ends after " + std::to_string(record.size()) + " of " +
                          std::to_string(npe + 1) + " values (label + " + std::to_string(npe) +
                          " nodes for " + type_name + "; continue a record by ending its line with a comma)",
                      record_line);
        continue;
      }

      if (keyword.name == "NSET" || keyword.name == "ELSET") {
        const bool nodes = keyword.name == "NSET";
        const std::string set_name = keyword.get(nodes ? "NSET" : "ELSET");
        if (set_name.empty()) throw error("*" + keyword.name + " without " + keyword.name + "=", keyword_line);
        auto& target = nodes ? node_set(set_name) : element_set(set_name);
        const bool generate = keyword.has("GENERATE");
        while ((have_line = next_line(storage, line)) && !line.starts_with("*"))
          set_line(line, generate, target, nodes);
        continue;
      }

      // Any other keyword (*HEADING, *MATERIAL, *STEP ...): skip it and its data.
      while ((have_line = next_line(storage, line)) && !line.starts_with("*")) {
      }
    }
    return build();
  }

  Mesh build() {
    Mesh mesh;
    mesh.x = std::move(x);
    mesh.y = std::move(y);
    mesh.z = std::move(z);
    std::vector<Index> offsets;
    Index offset = 0;
    for (const auto& raw : blocks) {
      offsets.push_back(offset);
      offset += static_cast<Index>(raw.element_labels.size());
      ElementBlock block;
      block.name = raw.name;
      block.type = raw.type;
      const int npe = nodes_per_element(raw.type);
      block.connectivity.resize(raw.node_labels.size());
      for (std::size_t e = 0; e < raw.element_labels.size(); ++e) {
        Index* nodes = block.connectivity.data() + e * npe;
        for (int a = 0; a < npe; ++a) {
          const std::int64_t label = raw.node_labels[e * npe + a];
          const auto it = node_index.find(label);
          if (it == node_index.end())
            throw error("element " + std::to_string(raw.element_labels[e]) + " refers to undefined node " +
                            std::to_string(label),
                        raw.lines[e]);
          nodes[a] = it->second;
        }
        const double volume = element_volume(raw.type, mesh.x, mesh.y, mesh.z, nodes);
        if (!(volume > 0.0))
          throw error("element " + std::to_string(raw.element_labels[e]) + " (" + raw.type_name +
                          ") has non-positive volume " + format_real(volume) + " (node order not as in " +
                          (raw.type == ElementType::Hex8 ? "C3D8" : "C3D4") + ")",
                      raw.lines[e]);
      }
      mesh.blocks.push_back(std::move(block));
    }
    if (mesh.num_elements() == 0) throw MeshFileError(name, 0, "no *ELEMENT records of a supported type");

    for (const auto& [key, entries] : node_sets) {
      auto& set = mesh.node_sets[node_set_name.at(key)];
      set.reserve(entries.size());
      for (const auto& entry : entries) {
        const auto it = node_index.find(entry.label);
        if (it == node_index.end())
          throw error("node set '" + node_set_name.at(key) + "' refers to undefined node " +
                          std::to_string(entry.label),
                      entry.line);
        set.push_back(it->second);
      }
      sort_unique(set);
    }
    for (const auto& [key, entries] : element_sets) {
      auto& set = mesh.element_sets[element_set_name.at(key)];
      set.reserve(entries.size());
      for (const auto& entry : entries) {
        const auto it = element_of.find(entry.label);
        if (it == element_of.end())
          throw error("element set '" + element_set_name.at(key) + "' refers to undefined element " +
                          std::to_string(entry.label),
                      entry.line);
        set.push_back(offsets[it->second.first] + it->second.second);
      }
      sort_unique(set);
    }
    drop_unreferenced_nodes(mesh);
    mesh.validate();
    return mesh;
  }
};

// Abaqus names: no commas, blanks or quotes, so they survive the keyword syntax.
void require_inp_name(const std::string& kind, const std::string& name) {
  if (name.empty()) throw InvalidParameter("mesh", kind + " with an empty name cannot be written to .inp");
  for (char c : name)
    if (c == ',' || c == '"' || c == '*' || c == '=' || std::isspace(static_cast<unsigned char>(c)))
      throw InvalidParameter("mesh", kind + " name '" + name +
                                         "' contains a character (comma, blank, quote, '*', '=') not "
                                         "allowed in .inp names");
}

void write_label_lines(std::ostream& out, const std::vector<Index>& ids) {
  // At most 16 entries per data line (Abaqus Analysis User's Guide, "Input syntax rules").
  for (std::size_t i = 0; i < ids.size(); ++i) {
    out << ids[i] + 1;
    out << ((i + 1) % 16 == 0 || i + 1 == ids.size() ? "\n" : ", ");
  }
}

// Little helper for the raw appended VTU data: the arrays, in the order their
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


Mesh read_gmsh_msh(std::istream& in, const std::string& name) { return GmshReader(in, name).read(); }

Mesh read_gmsh_msh(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_gmsh_msh(in, path);
}

Mesh read_abaqus_inp(std::istream& in, const std::string& name) { return InpReader(in, name).read(); }

Mesh read_abaqus_inp(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_abaqus_inp(in, path);
}

Mesh read_mesh(const std::string& path) {
  const std::string extension = upper(std::filesystem::path(path).extension().string());
  if (extension == ".MSH") return read_gmsh_msh(path);
  if (extension == ".INP") return read_abaqus_inp(path);
  throw InvalidParameter("--mesh", "'" + path + "' has an unsupported extension (expected .msh or .inp)");
}

void write_inp(const Mesh& mesh, const std::string& path, const std::string& element_type) {
  const std::string hex_type = upper(element_type);
  if (hex_type != "C3D8" && hex_type != "C3D8R" && hex_type != "C3D8I")
    throw InvalidParameter("element_type", "'" + element_type + "' is not a hex8 type (C3D8, C3D8R, C3D8I)");
  mesh.validate();
  for (const auto& block : mesh.blocks) require_inp_name("block", block.name);
  for (const auto& [name, nodes] : mesh.node_sets) require_inp_name("node set", name);
  for (const auto& [name, elements] : mesh.element_sets) require_inp_name("element set", name);

  write_atomically(path, [&](std::ostream& out) {
    out << "** cosim mesh: " << mesh.num_nodes() << " nodes, " << mesh.num_elements() << " elements\n";
    out << "*NODE\n";
    for (Index i = 0; i < mesh.num_nodes(); ++i)
      out << i + 1 << ", " << format_real(mesh.x[i]) << ", " << format_real(mesh.y[i]) << ", "
          << format_real(mesh.z[i]) << "\n";
    Index global = 0;
    for (const auto& block : mesh.blocks) {
      out << "*ELEMENT, TYPE=" << (block.type == ElementType::Hex8 ? hex_type : std::string("C3D4"))
          << ", ELSET=" << block.name << "\n";
      const int npe = nodes_per_element(block.type);
      for (Index e = 0; e < block.num_elements(); ++e, ++global) {
        const Index* nodes = block.element_nodes(e);
        out << global + 1;
        for (int a = 0; a < npe; ++a) out << ", " << nodes[a] + 1;
        out << "\n";
      }
    }
    for (const auto& [name, nodes] : mesh.node_sets) {
      out << "*NSET, NSET=" << name << "\n";
      write_label_lines(out, nodes);
    }
    for (const auto& [name, elements] : mesh.element_sets) {
      out << "*ELSET, ELSET=" << name << "\n";
      write_label_lines(out, elements);
    }
  });
}

void write_vtu(const std::string& path, const Mesh& mesh, std::span<const double> x,
               std::span<const double> y, std::span<const double> z,
               const std::map<std::string, std::vector<double>>& point_fields,
               const std::map<std::string, std::vector<double>>& cell_fields) {
  const std::size_t num_points = mesh.x.size();
  const std::size_t num_cells = static_cast<std::size_t>(mesh.num_elements());
  if (x.size() != num_points || y.size() != num_points || z.size() != num_points)
    throw InvalidParameter("coordinates", "need " + std::to_string(num_points) + " values per component, got " +
                                              std::to_string(x.size()) + ", " + std::to_string(y.size()) +
                                              ", " + std::to_string(z.size()));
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
      << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian")
      << "\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << num_points << "\" NumberOfCells=\"" << num_cells << "\">\n";

  xml << "      <PointData>\n";
  for (const auto& [name, values] : point_fields) {
    const std::size_t components = components_of(name, values.size(), num_points, {1, 3});
    xml << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(name) << "\" NumberOfComponents=\""
        << components << "\" format=\"appended\" " << arrays.add(values) << "/>\n";
  }
  xml << "      </PointData>\n      <CellData>\n";
  for (const auto& [name, values] : cell_fields) {
    const std::size_t components = components_of(name, values.size(), num_cells, {1, 3, 6, 9});
    xml << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(name) << "\" NumberOfComponents=\""
        << components << "\" format=\"appended\" " << arrays.add(values) << "/>\n";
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
      out << "    <DataSet timestep=\"" << format_real(time) << "\" group=\"\" part=\"0\" file=\""
          << xml_escape(file) << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace cosim::fe
