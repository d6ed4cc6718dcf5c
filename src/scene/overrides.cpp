// `--set KEY=VALUE` overrides, applied to the YAML tree before validation: KEY in the
// schema's dotted syntax, list entries by index (`fe_bodies.0.damping.alpha`, also
// inside number lists: `simulation.gravity.1`) or by name (`fe_bodies[finger].damping.alpha`).
#include <algorithm>
#include <cctype>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

namespace {

bool is_list_leaf(SchemaType t) {
  return t == SchemaType::Vec3 || t == SchemaType::IntVec3 || t == SchemaType::NameList || t == SchemaType::NamePair ||
         t == SchemaType::SelectorList || t == SchemaType::Levels;
}

struct OverrideFailer {
  const std::string& file;
  const std::string& arg;
  [[noreturn]] void operator()(const std::string& key, const std::string& message) const {
    throw SceneError(file, 0, 0, key, message, arg);
  }
};

// Sets the value at the key `parts` (list entries by index), creating the maps on the
// way; returns the record used to attribute errors.
OverrideRecord set_path(YAML::Node& root, const std::vector<std::string>& parts, const YAML::Node& value,
                        const std::string& arg, const OverrideFailer& fail) {
  const Schema& sch = schema();
  // Handles are never re-assigned (yaml-cpp's Node::operator= writes through to the
  // referenced node); each level gets a fresh handle.
  std::vector<YAML::Node> chain;
  chain.push_back(root);
  std::string pattern, path;
  const SchemaEntry* entry = nullptr;  // entry of chain.back() (nullptr = root, a map)
  std::string anchor;                  // path of the schema key being set (for error attribution)
  static const SchemaEntry element_map = [] {
    SchemaEntry e;
    e.type = SchemaType::Map;
    return e;
  }();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& seg = parts[i];
    const bool last = i + 1 == parts.size();
    const SchemaType type = entry ? entry->type : SchemaType::Map;
    YAML::Node& node = chain.back();
    if (type == SchemaType::Map) {
      const std::string child_pattern = join_pattern(pattern, seg);
      const SchemaEntry* child = sch.find(child_pattern);
      const std::string child_path = join_pattern(path, seg);
      if (!child) {
        const std::vector<std::string>& allowed = sch.keys(pattern);
        const std::string guess = did_you_mean(seg, allowed);
        fail(child_path, "unknown key '" + seg + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                             (allowed.empty() ? "" : "; allowed here: " + join(allowed)));
      }
      anchor = child_path;
      if (last) {
        node[seg] = value;
        return {anchor, arg};
      }
      const YAML::Node existing = node[seg];
      if (!existing.IsDefined() || existing.IsNull()) {
        if (is_list_leaf(child->type) && !child->default_value.empty()) {
          node[seg] = YAML::Load(child->default_value);  // index into the default list
        } else if (child->type != SchemaType::Map) {
          fail(child_path, "the scene has no " + child_path + " to index into");
        } else {
          node[seg] = YAML::Node(YAML::NodeType::Map);
        }
      } else if (child->type == SchemaType::Map && !existing.IsMap()) {
        fail(child_path, child_path + " is not a map in the scene");
      }
      chain.push_back(node[seg]);
      pattern = child_pattern;
      path = child_path;
      entry = child;
    } else if (type == SchemaType::MapList || is_list_leaf(type)) {
      const std::string child_path = path + "." + seg;
      const bool digits =
          std::all_of(seg.begin(), seg.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
      if (!node.IsSequence()) fail(child_path, path + " is not a list in the scene");
      const std::size_t size = node.size();
      if (!digits || seg.size() > 9 || std::stoul(seg) >= size)
        fail(child_path, "expected a list index 0.." + std::to_string(size == 0 ? 0 : size - 1) + " of " + path + " (" +
                             std::to_string(size) + " entries), got '" + seg + "'");
      const std::size_t index = std::stoul(seg);
      if (type != SchemaType::MapList) {
        // An element of a number / name list: the list is validated as a whole.
        if (!last) fail(child_path, "cannot index into an element of " + path);
        node[index] = value;
        return {anchor, arg};
      }
      if (last) {
        node[index] = value;
        return {child_path, arg};
      }
      if (!node[index].IsMap()) fail(child_path, child_path + " is not a map in the scene");
      chain.push_back(node[index]);
      pattern = pattern + "[]";
      path = child_path;
      anchor = child_path;
      entry = &element_map;  // a list element is a map with the keys under "<list>[]"
    } else {
      fail(join_pattern(path, seg), path + " is a " + to_string(type) + " value, it has no keys");
    }
  }
  return {anchor, arg};
}

// `fe_bodies[finger].damping.alpha` -> `fe_bodies.0.damping.alpha`: a list entry named by
// its `name` key. Every entry of that name gets the value (variants of one body chosen
// by `when:` share a name); a name no entry has is an error listing the names.
std::vector<std::string> index_keys(const YAML::Node& root, const std::string& key, const OverrideFailer& fail) {
  struct Branch {
    YAML::Node node;   // the tree at `path` (undefined where the scene has nothing)
    std::string path;  // index form so far
  };
  std::vector<Branch> branches{{root, ""}};
  for (const std::string& seg : split(key, '.')) {
    const std::size_t open = seg.find('[');
    const std::string list = seg.substr(0, open);
    std::vector<Branch> next;
    for (const Branch& b : branches) {
      const YAML::Node child = b.node.IsDefined() && b.node.IsMap() ? b.node[list] : YAML::Node();
      const std::string list_path = join_pattern(b.path, list);
      if (open == std::string::npos) {
        next.push_back({child, list_path});
        continue;
      }
      const std::string name = seg.substr(open + 1, seg.size() - open - 2);
      if (list.empty() || seg.back() != ']' || !is_name(name))
        fail(join_pattern(b.path, seg),
             "expected LIST[NAME] (a list entry by its name, e.g. fe_bodies[finger]), got '" + seg + "'");
      if (!child.IsDefined() || !child.IsSequence()) fail(list_path, "the scene has no list " + list_path);
      std::vector<std::string> names;
      const std::size_t before = next.size();
      for (std::size_t i = 0; i < child.size(); ++i) {
        const YAML::Node entry = child[i];
        const YAML::Node entry_name = entry.IsMap() ? entry["name"] : YAML::Node();
        if (!entry_name.IsDefined() || !entry_name.IsScalar()) continue;
        if (entry_name.Scalar() == name) next.push_back({entry, list_path + "." + std::to_string(i)});
        if (std::find(names.begin(), names.end(), entry_name.Scalar()) == names.end())
          names.push_back(entry_name.Scalar());
      }
      if (next.size() == before)
        fail(list_path, "no entry named '" + name + "'" + did_you_mean_suffix(name, names) +
                            (names.empty() ? std::string("; its entries have no names")
                                           : "; " + list_path + " names: " + join(names)));
    }
    branches = std::move(next);
  }
  std::vector<std::string> keys;
  for (const Branch& b : branches) keys.push_back(b.path);
  return keys;
}

}  // namespace

std::vector<OverrideRecord> apply_override(YAML::Node& root, const std::string& arg, const std::string& file) {
  const OverrideFailer fail{file, arg};
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail("", "expected KEY=VALUE, e.g. simulation.end_time_s=1.5");
  }
  const std::string key = trim(arg.substr(0, eq));
  const std::string value_text = arg.substr(eq + 1);
  try {
    YAML::Load(value_text);
  } catch (const YAML::Exception& ex) {
    fail(key, "the value is not valid YAML: " + ex.msg);
  }
  const std::vector<std::string> parts = split(key, '.');
  for (const std::string& p : parts)
    if (p.empty()) fail(key, "empty key segment in '" + key + "'");

  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) fail(key, "the scene is not a map");

  std::vector<OverrideRecord> records;
  for (const std::string& index_key : index_keys(root, key, fail))
    // A fresh value node for each entry: yaml-cpp nodes assigned twice would be shared.
    records.push_back(set_path(root, split(index_key, '.'), YAML::Load(value_text), arg, fail));
  return records;
}

}  // namespace cosim::app::scene_detail
