// Abaqus / CalculiX .inp reader and writer.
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
// Abaqus / CalculiX .inp (Abaqus Keywords Reference: *NODE, *ELEMENT, *NSET, *ELSET;
// CalculiX CrunchiX User's Manual, section 7)
// ---------------------------------------------------------------------------------

struct Keyword {
  std::string name;                           // upper case, e.g. "ELEMENT"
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
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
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
  std::map<std::pair<std::string, int>, std::size_t> block_of;                 // (name, type) -> block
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
        if (!known) throw error("unsupported element type " + type_name + " (supported: C3D8, C3D8R, C3D8I, C3D4)");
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
          const auto [it, inserted] =
              element_of.emplace(label, std::pair{b, static_cast<Index>(block.element_labels.size())});
          if (!inserted) throw error("duplicate element label " + std::to_string(label), record_line);
          block.element_labels.push_back(label);
          block.node_labels.insert(block.node_labels.end(), record.begin() + 1, record.end());
          block.lines.push_back(record_line);
          if (implicit) implicit->push_back({label, record_line});
          record.clear();
        }
        if (!record.empty())
          throw error("element record ends after " + std::to_string(record.size()) + " of " + std::to_string(npe + 1) +
                          " values (label + " + std::to_string(npe) + " nodes for " + type_name +
                          "; continue a record by ending its line with a comma)",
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
          throw error(
              "node set '" + node_set_name.at(key) + "' refers to undefined node " + std::to_string(entry.label),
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

}  // namespace

Mesh read_abaqus_inp(std::istream& in, const std::string& name) { return InpReader(in, name).read(); }

Mesh read_abaqus_inp(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_abaqus_inp(in, path);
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
      out << i + 1 << ", " << format_real(mesh.x[i]) << ", " << format_real(mesh.y[i]) << ", " << format_real(mesh.z[i])
          << "\n";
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

}  // namespace cosim::fe
