#include "src/scene/effect_library.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iterator>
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

std::vector<std::string> read_with(const YamlFileReader& r, const YAML::Node& with, const std::string& key) {
  std::vector<std::string> out;
  if (!with.IsMap()) r.fail(with, key, "must map scene keys to values");
  for (const auto& kv : with) {
    const std::string name = r.key_name(kv.first, key);
    out.push_back(name + "=" + scalar_text(r, kv.second, key + "." + name));
  }
  return out;
}

constexpr const char* kRecordTransforms[] = {"lowpass2", "resonance", "drift"};

EffectTruth read_truth(const YamlFileReader& r, const YAML::Node& n, const std::string& key, bool named) {
  std::set<std::string> keys{"doc", "set", "value", "with", "post", "min", "max", "scale", "f_hz", "zeta", "onset_s"};
  if (named) keys.insert("name");
  r.only_keys(n, key, keys);
  EffectTruth t;
  t.where = r.where(n);
  r.required(n, key, "min");
  r.required(n, key, "max");
  t.doc = n["doc"] ? r.string(n["doc"], key + ".doc") : "";
  const YAML::Node post = n["post"];
  if (post && n["set"]) r.fail(post, key + ".post", "give either set (scene overrides) or post (a record transform)");
  if (!post && !n["set"]) r.fail(n, key, "needs set (scene overrides) or post (a record transform)");
  // The drawn value's range and scale are a parameter's (set is a placeholder for post).
  YAML::Node as_parameter(YAML::NodeType::Map);
  for (const char* k : {"set", "value", "min", "max", "scale"})
    if (n[k]) as_parameter[k] = n[k];
  if (post) {
    t.post = r.string(post, key + ".post");
    if (std::find(std::begin(kRecordTransforms), std::end(kRecordTransforms), t.post) == std::end(kRecordTransforms))
      r.fail(post, key + ".post", "\"" + t.post + "\" is not one of: lowpass2, resonance, drift");
    as_parameter["set"] = t.post;
    if (n["value"]) r.fail(n["value"], key + ".value", "a record transform takes no value template");
    if (n["with"]) r.fail(n["with"], key + ".with", "a record transform takes no scene overrides");
  }
  as_parameter["baseline"] = n["min"] ? n["min"] : YAML::Node(0);
  t.value = read_parameter(r, as_parameter, key, true);
  t.value.where = t.where;
  if (!(t.value.min >= 0.0) && t.post == "lowpass2") r.fail(n["min"], key + ".min", "a time constant must be >= 0");
  if (const YAML::Node with = n["with"]) t.with = read_with(r, with, key + ".with");
  if (t.post == "resonance") {
    t.f_hz = r.number(r.required(n, key, "f_hz"), key + ".f_hz");
    if (!(t.f_hz > 0.0)) r.fail(n["f_hz"], key + ".f_hz", "must be > 0");
    t.zeta = n["zeta"] ? r.number(n["zeta"], key + ".zeta") : 0.0;
    if (!(t.zeta >= 0.0 && t.zeta < 1.0)) r.fail(n["zeta"], key + ".zeta", "must lie in [0, 1)");
    t.onset_s = n["onset_s"] ? r.number(n["onset_s"], key + ".onset_s") : 0.0;
    if (!(t.onset_s >= 0.0)) r.fail(n["onset_s"], key + ".onset_s", "must be >= 0");
  } else {
    for (const char* k : {"f_hz", "zeta", "onset_s"})
      if (n[k]) r.fail(n[k], key + "." + k, "only a resonance takes it");
  }
  return t;
}

BlindSpec read_blind(const YamlFileReader& r, const YAML::Node& n, const std::set<std::string>& effect_names) {
  const std::string key = "blind";
  if (!n.IsMap()) r.fail(n, key, "must be a map");
  r.only_keys(n, key, {"set", "calibrate_spread", "noise_m", "shares", "out_of_library"});
  BlindSpec b;
  b.where = r.where(n);
  if (const YAML::Node set = n["set"]) b.set = read_with(r, set, key + ".set");
  if (const YAML::Node v = n["calibrate_spread"]) {
    b.calibrate_spread = r.number(v, key + ".calibrate_spread");
    if (!(b.calibrate_spread >= 0.0 && b.calibrate_spread <= 1.0))
      r.fail(v, key + ".calibrate_spread", "must lie in [0, 1]");
  }
  if (const YAML::Node v = n["noise_m"]) {
    b.noise_m = r.number(v, key + ".noise_m");
    if (!(b.noise_m >= 0.0)) r.fail(v, key + ".noise_m", "must be >= 0");
  }
  if (const YAML::Node shares = n["shares"]) {
    r.only_keys(shares, key + ".shares", {"none", "out_of_library"});
    if (shares["none"]) b.none_share = r.number(shares["none"], key + ".shares.none");
    if (shares["out_of_library"])
      b.out_of_library_share = r.number(shares["out_of_library"], key + ".shares.out_of_library");
    if (!(b.none_share >= 0.0 && b.out_of_library_share >= 0.0 && b.none_share + b.out_of_library_share <= 1.0))
      r.fail(shares, key + ".shares", "none and out_of_library must be >= 0 with a sum <= 1");
  }
  if (const YAML::Node list = n["out_of_library"]) {
    if (!list.IsSequence()) r.fail(list, key + ".out_of_library", "must be a list");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string k = key + ".out_of_library." + std::to_string(i);
      EffectTruth t = read_truth(r, list[i], k, true);
      const std::string name = r.string(r.required(list[i], k, "name"), k + ".name");
      if (effect_names.count(name) || !names.insert(name).second)
        r.fail(list[i]["name"], k + ".name", "\"" + name + "\" is already an effect's name");
      b.out_of_library.emplace_back(name, std::move(t));
    }
  }
  if (b.out_of_library.empty() && b.out_of_library_share > 0.0 && n["shares"])
    r.fail(n["shares"], key + ".shares.out_of_library", "is > 0 but out_of_library lists nothing");
  if (b.out_of_library.empty()) b.out_of_library_share = 0.0;
  return b;
}

}  // namespace

std::vector<std::string> EffectTruth::overrides(double drawn) const {
  if (!post.empty()) return {};
  std::vector<std::string> out = with;
  out.push_back(value.override_for(drawn));
  return out;
}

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
  r.only_keys(root, "", {"calibrate", "effects", "description", "blind"});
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
    r.only_keys(e, key, {"name", "doc", "parameters", "with", "truth"});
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
    if (const YAML::Node with = e["with"]) effect.with = read_with(r, with, key + ".with");
    if (const YAML::Node truth = e["truth"]) effect.truth = read_truth(r, truth, key + ".truth", false);
    lib.effects.push_back(std::move(effect));
  }
  if (const YAML::Node blind = root["blind"]) lib.blind = read_blind(r, blind, names);
  return lib;
}

}  // namespace

}  // namespace cosim::app
