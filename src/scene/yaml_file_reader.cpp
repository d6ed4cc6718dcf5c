#include "src/scene/yaml_file_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

std::string file_location(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  if (column > 0) s.append(":").append(std::to_string(column));
  return s;
}

Error file_error(const std::string& file, int line, int column, const std::string& key, const std::string& message) {
  ErrorContext context;
  context.file = file;
  context.line = line;
  context.column = column;
  context.key = key;
  return Error(context, message);
}

YAML::Node load_yaml_file(const std::string& path, const std::string& kind) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw file_error(path, 0, 0, "", "is a directory, not a " + kind);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw file_error(path, 0, 0, "", "cannot read the file");
  } catch (const YAML::Exception& e) {
    throw file_error(path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
  check_tree_limits(root, path, "the " + kind);
  return root;
}

void YamlFileReader::fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
  const YAML::Mark m = node.Mark();
  throw file_error(file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, key, message);
}

std::string YamlFileReader::where(const YAML::Node& node) const {
  const YAML::Mark m = node.Mark();
  return file_location(file, m.line + 1, m.column + 1);
}

void YamlFileReader::only_keys(const YAML::Node& map, const std::string& key,
                               const std::set<std::string>& allowed) const {
  if (!map.IsMap()) fail(map, key, "must be a mapping");
  for (const auto& kv : map) {
    const std::string k = key_name(kv.first, key);
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (allowed: " + list + ")");
    }
  }
}

YAML::Node YamlFileReader::required(const YAML::Node& map, const std::string& parent, const std::string& k) const {
  const YAML::Node n = map[k];
  if (!n) fail(map, parent.empty() ? k : parent + "." + k, "missing");
  return n;
}

std::string YamlFileReader::key_name(const YAML::Node& k, const std::string& parent) const {
  if (!k.IsScalar() || k.Scalar().empty()) fail(k, parent, "a key must be a plain name");
  return k.Scalar();
}

std::string YamlFileReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "must be a string");
  return n.as<std::string>();
}

double YamlFileReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "must be a number");
  const std::string text = n.as<std::string>();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    fail(n, key, "must be a finite number, got \"" + text + "\"");
  return v;
}

std::array<double, 3> YamlFileReader::vec3(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3) fail(n, key, "must be a list of 3 numbers");
  return {number(n[0], key + ".0"), number(n[1], key + ".1"), number(n[2], key + ".2")};
}

}  // namespace cosim::app::scene_detail
