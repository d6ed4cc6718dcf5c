#pragma once
// Internal to src/scene: checked reading of the small YAML side files that are not
// scenes (the channel map, the records file of a diagnosis). Every error is app::Error
// at FILE:LINE:COLUMN with the dotted key and what is wrong.
#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <string>

#include "src/common/error.hpp"

namespace cosim::app::scene_detail {

// "file:line:column", leaving out the parts that are 0 (unknown).
std::string file_location(const std::string& file, int line, int column);

// An error at FILE:LINE:COLUMN (1-based, 0 = unknown) about `key`.
Error file_error(const std::string& file, int line, int column, const std::string& key, const std::string& message);

// Loads `path` (refusing a directory, an unreadable file and a YAML syntax error, each
// with the file and line) and applies the scene's alias and depth limits; `kind`
// names the file's kind in those messages ("channel map").
YAML::Node load_yaml_file(const std::string& path, const std::string& kind);

struct YamlFileReader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& message) const;
  std::string where(const YAML::Node& node) const;
  // Refuses keys of `map` outside `allowed`, listing those.
  void only_keys(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const;
  YAML::Node required(const YAML::Node& map, const std::string& parent, const std::string& k) const;
  std::string string(const YAML::Node& n, const std::string& key) const;
  // A mapping key's text; a key that is not a plain scalar (a list, a map, null) is an
  // error at it, under `parent`.
  std::string key_name(const YAML::Node& k, const std::string& parent) const;
  double number(const YAML::Node& n, const std::string& key) const;
  std::array<double, 3> vec3(const YAML::Node& n, const std::string& key) const;
};

}  // namespace cosim::app::scene_detail
