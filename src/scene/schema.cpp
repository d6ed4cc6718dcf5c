// The scene schema table (see src/scene/schema.hpp), built by the visit functions
// (src/scene/visit.hpp), and the range helpers validation and the docs share.
#include "src/scene/schema.hpp"

#include <stdexcept>
#include <utility>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/spec.hpp"
#include "src/scene/visit.hpp"

namespace cosim::app {

const char* to_string(SchemaType type) {
  switch (type) {
    case SchemaType::Map: return "map";
    case SchemaType::MapList: return "list of maps";
    case SchemaType::Number: return "number";
    case SchemaType::Integer: return "integer";
    case SchemaType::Bool: return "bool";
    case SchemaType::String: return "string";
    case SchemaType::Name: return "name";
    case SchemaType::Enum: return "enum";
    case SchemaType::Vec3: return "[x, y, z]";
    case SchemaType::IntVec3: return "[i, j, k] integers";
    case SchemaType::NameList: return "list of names";
    case SchemaType::NamePair: return "[name, name]";
    case SchemaType::Levels: return "[[t_s, value], ...]";
    case SchemaType::Path: return "path";
    case SchemaType::NodeSelector: return "node selector";
    case SchemaType::SelectorList: return "list of node selectors";
  }
  return "?";
}

namespace scene_detail {
namespace {

// The table: the visit functions (src/scene/visit.hpp) on a default-constructed spec,
// so every default is the member initialiser.
std::vector<SchemaEntry> build_schema() {
  std::vector<SchemaEntry> entries;
  SchemaArchive a(entries, "");
  SceneSpec defaults;
  visit(a, defaults);
  return entries;
}

}  // namespace

Schema::Schema() : entries(build_schema()) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& p = entries[i].path;
    index.emplace(p, i);
    const std::size_t dot = p.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
    children[parent].push_back(dot == std::string::npos ? p : p.substr(dot + 1));
  }
}

const Schema& schema() {
  static const Schema s;
  return s;
}

}  // namespace scene_detail

const std::vector<SchemaEntry>& scene_schema() { return scene_detail::schema().entries; }

namespace scene_detail {

std::string join_pattern(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string range_text(const SchemaEntry& e) {
  if (e.has_min && e.has_max)
    return std::string(e.min_open ? "(" : "[") + format_number(e.min) + ", " + format_number(e.max) +
           (e.max_open ? ")" : "]");
  if (e.has_min) return std::string(e.min_open ? "> " : ">= ") + format_number(e.min);
  if (e.has_max) return std::string(e.max_open ? "< " : "<= ") + format_number(e.max);
  return "";
}

// "in (0, 1]", "> 0", "<= 1": how a message says what is allowed.
std::string range_phrase(const SchemaEntry& e) { return (e.has_min && e.has_max ? "in " : "") + range_text(e); }

bool in_range(const SchemaEntry& e, double v) {
  if (e.has_min && (e.min_open ? !(v > e.min) : !(v >= e.min))) return false;
  if (e.has_max && (e.max_open ? !(v < e.max) : !(v <= e.max))) return false;
  return true;
}

}  // namespace scene_detail
}  // namespace cosim::app
