#pragma once
// Internal to src/scene: the schema table indexed by path pattern, and the range
// helpers validation and the docs share.
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "src/scene/schema.hpp"

namespace cosim::app::scene_detail {

struct Schema {
  std::vector<SchemaEntry> entries;
  std::unordered_map<std::string, std::size_t> index;
  std::map<std::string, std::vector<std::string>> children;  // parent pattern -> child keys in order

  Schema();
  const SchemaEntry* find(const std::string& pattern) const {
    const auto it = index.find(pattern);
    return it == index.end() ? nullptr : &entries[it->second];
  }
  const SchemaEntry& at(const std::string& pattern) const {
    const SchemaEntry* e = find(pattern);
    if (!e) throw std::logic_error("scene schema has no key " + pattern);
    return *e;
  }
  const std::vector<std::string>& keys(const std::string& pattern) const {
    static const std::vector<std::string> none;
    const auto it = children.find(pattern);
    return it == children.end() ? none : it->second;
  }
};

const Schema& schema();

// "parent.key" ("key" at the top).
std::string join_pattern(const std::string& parent, const std::string& key);
// "(0, 1]", "> 0", "<= 1", "" (no range).
std::string range_text(const SchemaEntry& e);
// "in (0, 1]", "> 0", "<= 1": how a message says what is allowed.
std::string range_phrase(const SchemaEntry& e);
bool in_range(const SchemaEntry& e, double v);
// "parameters.NAME": where a parameter is, in messages and --set.
inline std::string parameter_path(const std::string& name) { return join_pattern(kParametersKey, name); }

}  // namespace cosim::app::scene_detail
