#pragma once
// Internal to src/scene: reading a validated YAML tree. Reader gives the value of a key
// the file has, as the C++ type the visit functions (src/scene/visit.hpp) ask for; the
// ReadArchive (src/scene/archive.hpp) drives it.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/scene/parameters.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/selectors.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

class Reader {
 public:
  // A map in the tree: its node (may be undefined), schema pattern and concrete path.
  struct Level {
    YAML::Node node;
    std::string pattern, path;
  };

  Reader(const Context& ctx, std::filesystem::path base_dir)
      : ctx_(ctx), schema_(schema()), base_dir_(std::move(base_dir)) {}

  const Context& ctx() const { return ctx_; }

  bool has(const Level& m, const std::string& key) const {
    if (!m.node.IsDefined() || !m.node.IsMap()) return false;
    const YAML::Node v = m.node[key];
    return v.IsDefined();
  }
  Level child(const Level& m, const std::string& key) const {
    // Constructed, never assigned: assigning an undefined yaml-cpp node throws.
    return {m.node.IsDefined() && m.node.IsMap() ? m.node[key] : YAML::Node(), join_pattern(m.pattern, key),
            join_pattern(m.path, key)};
  }
  std::vector<Level> items(const Level& m, const std::string& key) const {
    const Level list = child(m, key);
    std::vector<Level> out;
    if (list.node.IsDefined() && list.node.IsSequence())
      for (std::size_t i = 0; i < list.node.size(); ++i)
        out.push_back({list.node[i], list.pattern + "[]", list.path + "." + std::to_string(i)});
    return out;
  }
  // The entries of a list whose `when` condition holds (all when none has one).
  std::vector<Level> active_items(const Level& m, const std::string& key) const {
    std::vector<Level> out;
    for (const Level& item : items(m, key)) {
      if (!has(item, kWhenKey)) {
        out.push_back(item);
        continue;
      }
      bool active = false;
      try {
        active = evaluate_condition(string(item, kWhenKey));
      } catch (const ExpressionError& e) {
        ctx_.fail(join_pattern(item.path, kWhenKey), e.what());
      }
      if (active) out.push_back(item);
    }
    return out;
  }
  // The value of `key` (present: the archive reads only keys the file gives; a key left
  // out keeps the spec's initialiser).
  YAML::Node get(const Level& m, const std::string& key) const {
    schema_.at(join_pattern(m.pattern, key));
    if (!has(m, key)) throw std::logic_error("scene key " + join_pattern(m.path, key) + " is not in the file");
    return m.node[key];
  }
  std::string string(const Level& m, const std::string& key) const { return get(m, key).Scalar(); }
  Vec3d vec3(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    return {*as_number(n[0]), *as_number(n[1]), *as_number(n[2])};
  }
  Vec3d unit_vec3(const Level& m, const std::string& key) const {
    Vec3d v = vec3(m, key);
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& c : v) c /= norm;
    return v;
  }
  std::vector<std::string> strings(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    std::vector<std::string> out;
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i].Scalar());
    return out;
  }
  std::array<std::string, 2> pair(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    return {n[0].Scalar(), n[1].Scalar()};
  }
  std::vector<rigid::ProfileLevel> levels(const Level& m, const std::string& key, double scale) const {
    const YAML::Node n = get(m, key);
    std::vector<rigid::ProfileLevel> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back({*as_number(n[i][0]), *as_number(n[i][1]) * scale});
    return out;
  }
  NodeSelector selector(const Level& m, const std::string& key) const { return parse_node_selector(string(m, key)); }
  // An enum value by its name table (the validator has checked the name against the
  // schema's values, which come from the same table).
  template <class Enum, std::size_t N>
  Enum enumeration(const Level& m, const std::string& key, const NameTable<Enum, N>& names) const {
    return parse_enum(names, string(m, key));
  }
  // A file path relative to the scene's directory; must exist.
  std::string existing_file(const Level& m, const std::string& key) const {
    std::filesystem::path p(string(m, key));
    if (p.is_relative()) p = base_dir_ / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) ctx_.fail(join_pattern(m.path, key), "file not found: " + p.string());
    return p.string();
  }

 private:
  const Context& ctx_;
  const Schema& schema_;
  std::filesystem::path base_dir_;
};

using Level = Reader::Level;

// " (did you mean 'X'?)", or "; known: a, b" / " (there are none)".
std::string suggestion(const std::string& name, const std::vector<std::string>& names);

}  // namespace cosim::app::scene_detail
