#include "src/scene/records_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "src/scene/yaml_file_reader.hpp"

namespace cosim::app {

namespace {

namespace fs = std::filesystem;

// `name` relative to the records file's directory unless absolute; it must be a file.
std::string resolve_file(const scene_detail::YamlFileReader& r, const YAML::Node& n, const std::string& key,
                         const std::string& what) {
  const std::string name = r.string(n, key);
  if (name.empty()) r.fail(n, key, "empty path");
  fs::path p(name);
  if (p.is_relative()) p = fs::path(r.file).parent_path() / p;
  std::error_code ec;
  if (!fs::exists(p, ec)) r.fail(n, key, what + " \"" + p.string() + "\" does not exist");
  if (fs::is_directory(p, ec)) r.fail(n, key, "\"" + p.string() + "\" is a directory, not " + what);
  return p.lexically_normal().string();
}

// A `set` value as --set takes it: a scalar's text, or a flow list of scalars.
std::string override_value(const scene_detail::YamlFileReader& r, const YAML::Node& v, const std::string& key) {
  if (v.IsScalar()) return v.as<std::string>();
  if (v.IsSequence()) {
    std::string text = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) r.fail(v[i], key + "." + std::to_string(i), "must be a scalar");
      text += (i ? ", " : "") + v[i].as<std::string>();
    }
    return text + "]";
  }
  r.fail(v, key, "must be a scalar or a list of scalars (as --set takes it)");
}

std::vector<RecordEntry> read_role(const scene_detail::YamlFileReader& r, const YAML::Node& root,
                                   const std::string& role) {
  std::vector<RecordEntry> entries;
  const YAML::Node list = root[role];
  if (!list || list.IsNull()) return entries;
  if (!list.IsSequence()) r.fail(list, role, "must be a list of {file, set} records");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = role + "." + std::to_string(i);
    const YAML::Node e = list[i];
    r.only_keys(e, key, {"file", "set"});
    RecordEntry entry;
    entry.role = role;
    entry.where = r.where(e);
    entry.file = resolve_file(r, r.required(e, key, "file"), key + ".file", "the record");
    if (const YAML::Node set = e["set"]; set && !set.IsNull()) {
      if (!set.IsMap()) r.fail(set, key + ".set", "must map scene keys to values, e.g. {load.mass_kg: 0.052}");
      for (const auto& kv : set) {
        const std::string name = r.key_name(kv.first, key + ".set");
        entry.overrides.push_back(name + "=" + override_value(r, kv.second, key + ".set." + name));
      }
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace

std::vector<const RecordEntry*> RecordsFile::all() const {
  std::vector<const RecordEntry*> out;
  for (const auto* role : {&calibrate, &diagnose, &heldout})
    for (const RecordEntry& e : *role) out.push_back(&e);
  return out;
}

namespace {
RecordsFile read_records_file(const std::string& path);
}  // namespace

// yaml-cpp's own exceptions (a node used as what it is not) as an error at its mark.
RecordsFile load_records_file(const std::string& path) {
  try {
    return read_records_file(path);
  } catch (const YAML::Exception& e) {
    throw scene_detail::file_error(path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
}

namespace {
RecordsFile read_records_file(const std::string& path) {
  const scene_detail::YamlFileReader r{path};
  const YAML::Node root = scene_detail::load_yaml_file(path, "records file");
  r.only_keys(root, "", {"scene", "map", "effects", "calibrate", "diagnose", "heldout", "align", "sample_every_s"});
  RecordsFile f;
  f.file = path;
  const YAML::Node scene = r.required(root, "", "scene");
  f.scene = resolve_file(r, scene, "scene", "the scene");
  f.scene_where = r.where(scene);
  const YAML::Node map = r.required(root, "", "map");
  f.map = resolve_file(r, map, "map", "the channel map");
  f.map_where = r.where(map);
  if (const YAML::Node effects = root["effects"]) f.effects = resolve_file(r, effects, "effects", "the effect library");
  f.calibrate = read_role(r, root, "calibrate");
  f.diagnose = read_role(r, root, "diagnose");
  f.heldout = read_role(r, root, "heldout");
  if (f.calibrate.empty() && f.diagnose.empty() && f.heldout.empty())
    r.fail(root, "", "no records: give at least one under calibrate, diagnose or heldout");
  if (const YAML::Node align = root["align"]) {
    r.only_keys(align, "align", {"t0_max_s"});
    if (const YAML::Node n = align["t0_max_s"]) {
      f.t0_max_s = r.number(n, "align.t0_max_s");
      if (f.t0_max_s < 0.0 || f.t0_max_s > 10.0) r.fail(n, "align.t0_max_s", "must be in [0, 10] s");
    }
  }
  if (const YAML::Node n = root["sample_every_s"]) {
    f.sample_every_s = r.number(n, "sample_every_s");
    if (!(f.sample_every_s > 0.0) || f.sample_every_s > 1.0) r.fail(n, "sample_every_s", "must be in (0, 1] s");
  }
  return f;
}

}  // namespace

}  // namespace cosim::app
