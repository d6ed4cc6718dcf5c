#include "src/scene/effect_library.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "src/common/text.hpp"
#include "src/scene/yaml_file_reader.hpp"

namespace cosim::app {

namespace {

using scene_detail::YamlFileReader;

std::string scalar_text(const YamlFileReader& r, const YAML::Node& v, const std::string& key) {
  if (v.IsScalar()) return v.Scalar();
  if (v.IsSequence() || v.IsMap()) {
    YAML::Emitter e;
    e << YAML::Flow << v;
    return e.c_str();
  }
  r.fail(v, key, "must be a value");
}

EffectParameter read_parameter(const YamlFileReader& r, const YAML::Node& n, const std::string& key,
                               bool needs_baseline) {
  r.only_keys(n, key, {"name", "set", "value", "baseline", "start", "min", "max", "scale"});
  EffectParameter p;
  p.where = r.where(n);
  p.set = r.string(r.required(n, key, "set"), key + ".set");
  p.name = n["name"] ? r.string(n["name"], key + ".name") : p.set;
  if (const YAML::Node v = n["value"]) {
    p.value_template = r.string(v, key + ".value");
    if (p.value_template.find("{value}") == std::string::npos)
      r.fail(v, key + ".value", "the template must contain {value}");
  }
  p.min = r.number(r.required(n, key, "min"), key + ".min");
  p.max = r.number(r.required(n, key, "max"), key + ".max");
  if (!(p.max > p.min)) r.fail(n["max"], key + ".max", "must be above min");
  const char* baseline_key = needs_baseline ? "baseline" : "start";
  if (needs_baseline) {
    p.baseline = r.number(r.required(n, key, baseline_key), key + "." + baseline_key);
  } else if (const YAML::Node s = n["start"]) {
    p.baseline = r.number(s, key + ".start");
  } else {
    p.baseline = std::nan("");  // the scene's own value, found by the diagnosis
  }
  if (!std::isnan(p.baseline) && (p.baseline < p.min || p.baseline > p.max))
    r.fail(n[baseline_key], key + "." + baseline_key, "must lie in [min, max]");
  if (const YAML::Node s = n["scale"]) {
    const std::string scale = r.string(s, key + ".scale");
    if (scale != "log" && scale != "linear") r.fail(s, key + ".scale", "\"" + scale + "\" is not one of: log, linear");
    p.log_scale = scale == "log";
    if (p.log_scale && !(p.min > 0.0)) r.fail(n["min"], key + ".min", "must be > 0 on a log scale");
  }
  return p;
}

}  // namespace

std::string EffectParameter::override_for(double value) const {
  std::string text = value_template;
  const std::string number = format_number(value, 17);
  for (std::size_t at = text.find("{value}"); at != std::string::npos; at = text.find("{value}", at + number.size()))
    text.replace(at, 7, number);
  return set + "=" + text;
}

std::vector<std::string> Effect::overrides(const std::vector<double>& values) const {
  bool off = true;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (values.at(i) != parameters[i].baseline) off = false;
  if (off) return {};
  std::vector<std::string> out = with;
  for (std::size_t i = 0; i < parameters.size(); ++i) out.push_back(parameters[i].override_for(values[i]));
  return out;
}

namespace {
EffectLibrary read_effect_library(const std::string& path);
}  // namespace

// yaml-cpp's own exceptions (a node used as what it is not) as an error at its mark.
EffectLibrary load_effect_library(const std::string& path) {
  try {
    return read_effect_library(path);
  } catch (const YAML::Exception& e) {
    throw scene_detail::file_error(path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
}

namespace {
EffectLibrary read_effect_library(const std::string& path) {
  const YamlFileReader r{path};
  const YAML::Node root = scene_detail::load_yaml_file(path, "effect library");
  r.only_keys(root, "", {"calibrate", "effects", "description"});
  EffectLibrary lib;
  lib.file = path;
  if (const YAML::Node list = root["calibrate"]) {
    if (!list.IsSequence()) r.fail(list, "calibrate", "must be a list of parameters");
    for (std::size_t i = 0; i < list.size(); ++i)
      lib.calibrate.push_back(read_parameter(r, list[i], "calibrate." + std::to_string(i), false));
  }
  const YAML::Node effects = r.required(root, "", "effects");
  if (!effects.IsSequence() || effects.size() == 0) r.fail(effects, "effects", "must be a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const std::string key = "effects." + std::to_string(i);
    const YAML::Node e = effects[i];
    r.only_keys(e, key, {"name", "doc", "parameters", "with"});
    Effect effect;
    effect.where = r.where(e);
    effect.name = r.string(r.required(e, key, "name"), key + ".name");
    if (!names.insert(effect.name).second) r.fail(e["name"], key + ".name", "\"" + effect.name + "\" appears twice");
    effect.doc = r.string(r.required(e, key, "doc"), key + ".doc");
    const YAML::Node params = r.required(e, key, "parameters");
    if (!params.IsSequence() || params.size() < 1 || params.size() > 2)
      r.fail(params, key + ".parameters", "must list 1 or 2 parameters");
    for (std::size_t j = 0; j < params.size(); ++j)
      effect.parameters.push_back(read_parameter(r, params[j], key + ".parameters." + std::to_string(j), true));
    if (const YAML::Node with = e["with"]) {
      if (!with.IsMap()) r.fail(with, key + ".with", "must map scene keys to values");
      for (const auto& kv : with) {
        const std::string name = r.key_name(kv.first, key + ".with");
        effect.with.push_back(name + "=" + scalar_text(r, kv.second, key + ".with." + name));
      }
    }
    lib.effects.push_back(std::move(effect));
  }
  return lib;
}

}  // namespace

}  // namespace cosim::app
