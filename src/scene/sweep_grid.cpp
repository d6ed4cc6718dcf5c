#include "src/scene/sweep_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

#include "src/common/error.hpp"
#include "src/common/text.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app {

namespace {

Error grid_error(const std::string& argument, const std::string& message) {
  ErrorContext where;
  where.key = "--grid " + argument;
  return Error(where, message);
}

// A flow-list value back as text --set takes ("[0, 0, -9.81]").
std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

Json to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    Json j = Json::object();
    for (const auto& kv : n) j.set(kv.first.Scalar(), to_json(kv.second));
    return j;
  }
  if (n.IsSequence()) {
    Json::Array a;
    for (const auto& v : n) a.push_back(to_json(v));
    return Json(std::move(a));
  }
  if (n.IsNull()) return Json();
  const std::string& s = n.Scalar();
  if (!scene_detail::is_plain_scalar(n)) return Json(s);
  if (s == "true") return Json(true);
  if (s == "false") return Json(false);
  if (s == "null") return Json();
  if (const auto v = parse_number(s)) return Json(*v);
  return Json(s);
}

}  // namespace

GridAxis parse_grid_argument(const std::string& argument) {
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos) throw grid_error(argument, "expected KEY=VALUES (a flow list [a, b] or a,b)");
  GridAxis axis;
  axis.argument = argument;
  axis.key = trim(argument.substr(0, eq));
  const std::string text = trim(argument.substr(eq + 1));
  if (axis.key.empty()) throw grid_error(argument, "empty key");
  if (!text.empty() && text.front() == '[') {
    YAML::Node list;
    try {
      list = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw grid_error(argument, "not a YAML flow list: " + e.msg);
    }
    if (!list.IsSequence()) throw grid_error(argument, "not a YAML flow list");
    for (const auto& v : list) {
      if (!(v.IsScalar() || v.IsSequence()) || v.IsNull())
        throw grid_error(argument, "each value must be a scalar or a flow list");
      axis.values.push_back(flow_text(v));
    }
  } else {
    for (const std::string& v : split(text, ',')) axis.values.push_back(trim(v));
  }
  if (axis.values.empty() || (axis.values.size() == 1 && axis.values[0].empty()))
    throw grid_error(argument, "no values");
  for (const std::string& v : axis.values)
    if (v.empty()) throw grid_error(argument, "an empty value");
  return axis;
}

std::vector<std::vector<std::string>> grid_cases(const std::vector<GridAxis>& axes) {
  std::set<std::string> keys;
  double count = 1.0;
  for (const GridAxis& a : axes) {
    if (!keys.insert(a.key).second) throw grid_error(a.argument, "the key " + a.key + " is gridded twice");
    count *= static_cast<double>(a.values.size());
  }
  if (count > static_cast<double>(kMaxSweepCases))
    throw grid_error(axes.back().argument,
                     "the grids make " + format_number(count) + " cases, more than " + std::to_string(kMaxSweepCases));
  std::vector<std::vector<std::string>> cases{{}};
  for (const GridAxis& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : cases)
      for (const std::string& v : a.values) {
        next.push_back(c);
        next.back().push_back(a.key + "=" + v);
      }
    cases = std::move(next);
  }
  return cases;
}

std::optional<Json> json_from_text(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (!(n.IsMap() || n.IsSequence())) return std::nullopt;
    return to_json(n);
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

}  // namespace cosim::app
