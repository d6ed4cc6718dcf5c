#include "src/scene/yaml_tree.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "src/common/text.hpp"

namespace cosim::app::scene_detail {

bool is_plain_scalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

std::optional<double> as_number(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  return parse_number(n.Scalar());
}

std::optional<long long> as_integer(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  std::string s = n.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<bool> as_bool(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a map";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  if (n.Tag() == "!") return "the quoted string \"" + s + "\"";
  if (as_number(n)) return s;
  return "'" + s + "'";
}

bool is_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

Location location_of(const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

const OverrideRecord* Context::origin(const std::string& path) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    const std::string& q = it->path;
    if (path == q || (path.size() > q.size() && path.compare(0, q.size(), q) == 0 && path[q.size()] == '.'))
      return &*it;
  }
  return nullptr;
}

void Context::fail_at(const std::string& path, Location where, const std::string& message) const {
  if (const OverrideRecord* o = origin(path)) throw SceneError(file_, 0, 0, path, message, o->arg);
  if (where.line == 0) {
    // A node without a place in the file was made by an override below it.
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string& q = it->path;
      if (path.empty() || (q.size() > path.size() && q.compare(0, path.size(), path) == 0 && q[path.size()] == '.'))
        throw SceneError(file_, 0, 0, path, message, it->arg);
    }
  }
  throw SceneError(file_, where.line, where.column, path, message);
}
void Context::fail(const std::string& path, const std::string& message) const {
  std::string p = path;
  while (true) {
    const auto it = locations_.find(p);
    if (it != locations_.end()) fail_at(path, it->second, message);
    const std::size_t dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  fail_at(path, {1, 1}, message);
}

namespace {

// Counts `node` and what it holds, aliases expanded; returns false (with `at` the mark
// of the node where it stopped) once a limit is crossed.
bool count_within_limits(const YAML::Node& node, int depth, long& count, YAML::Mark& at, bool& too_deep) {
  if (++count > kMaxSceneNodes || depth > kMaxSceneDepth) {
    too_deep = depth > kMaxSceneDepth;
    at = node.Mark();
    return false;
  }
  if (node.IsSequence()) {
    for (const YAML::Node& child : node)
      if (!count_within_limits(child, depth + 1, count, at, too_deep)) return false;
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      ++count;  // the key
      if (!count_within_limits(entry.second, depth + 1, count, at, too_deep)) return false;
    }
  }
  return true;
}

}  // namespace

void check_tree_limits(const YAML::Node& root, const std::string& file, const std::string& what) {
  long count = 0;
  YAML::Mark at = YAML::Mark::null_mark();
  bool too_deep = false;
  if (count_within_limits(root, 0, count, at, too_deep)) return;
  const Location l = location_of(at);
  const std::string reason =
      too_deep ? "nests deeper than " + std::to_string(kMaxSceneDepth) + " levels"
               : "expands to more than " + std::to_string(kMaxSceneNodes) +
                     " YAML nodes with its aliases expanded (nested *aliases multiply; a scene needs a few thousand)";
  throw SceneError(file, l.line, l.column, "", what + " " + reason);
}

}  // namespace cosim::app::scene_detail
