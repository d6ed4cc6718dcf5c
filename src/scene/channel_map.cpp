#include "src/scene/channel_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "src/common/error.hpp"
#include "src/scene/yaml_file_reader.hpp"

namespace cosim::app {

using scene_detail::file_error;
using MapReader = scene_detail::YamlFileReader;

const MarkerColumns* ChannelMap::find_marker(const std::string& name) const {
  for (const auto& m : markers)
    if (m.name == name) return &m;
  return nullptr;
}

const MarkerColumns* ChannelMap::find_displacement(const std::string& name) const {
  for (const auto& d : displacements)
    if (d.name == name) return &d;
  return nullptr;
}

namespace {
ChannelMap read_channel_map(const std::string& path);
}  // namespace

// yaml-cpp's own exceptions (a node used as what it is not) as an error at its mark.
ChannelMap load_channel_map(const std::string& path) {
  try {
    return read_channel_map(path);
  } catch (const YAML::Exception& e) {
    throw scene_detail::file_error(path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
}

namespace {
ChannelMap read_channel_map(const std::string& path) {
  MapReader r{path};
  const YAML::Node root = scene_detail::load_yaml_file(path, "channel map");
  ChannelMap m;
  m.file = path;
  r.only_keys(root, "", {"time_column", "markers", "displacements", "channel", "frame", "release"});
  if (const YAML::Node n = root["time_column"]) {
    m.time_column = r.string(n, "time_column");
    m.time_where = r.where(n);
  } else {
    m.time_where = path + " (default time_column)";
  }
  if (!root["markers"] && !root["displacements"]) r.fail(root, "markers", "missing (or give displacements)");
  if (const YAML::Node markers = root["markers"]) {
    if (!markers.IsMap() || markers.size() == 0)
      r.fail(markers, "markers", "must be a mapping of marker names to [x, y, z] columns");
    for (const auto& kv : markers) {
      const std::string name = r.key_name(kv.first, "markers");
      const std::string key = "markers." + name;
      if (!kv.second.IsSequence() || kv.second.size() != 3) r.fail(kv.second, key, "must be a list of 3 column names");
      MarkerColumns mc{name, {}, r.where(kv.second)};
      for (int c = 0; c < 3; ++c) mc.columns[c] = r.string(kv.second[c], key + "." + std::to_string(c));
      m.markers.push_back(mc);
    }
  }
  if (const YAML::Node displacements = root["displacements"]) {
    if (!displacements.IsMap() || displacements.size() == 0)
      r.fail(displacements, "displacements", "must map names to {x: column, y: column, z: column} (any of them)");
    for (const auto& kv : displacements) {
      const std::string name = r.key_name(kv.first, "displacements");
      const std::string key = "displacements." + name;
      r.only_keys(kv.second, key, {"x", "y", "z"});
      if (kv.second.size() == 0) r.fail(kv.second, key, "names no column (give x, y or z)");
      MarkerColumns dc{name, {}, r.where(kv.second)};
      for (int c = 0; c < 3; ++c)
        if (const YAML::Node col = kv.second[std::string(1, static_cast<char>('x' + c))])
          dc.columns[c] = r.string(col, key + "." + static_cast<char>('x' + c));
      m.displacements.push_back(dc);
    }
  }
  const YAML::Node channel = r.required(root, "", "channel");
  r.only_keys(channel, "channel", {"marker", "displacement", "probe", "components"});
  if (channel["marker"] && channel["displacement"]) r.fail(channel, "channel", "give marker or displacement, not both");
  if (const YAML::Node displacement = channel["displacement"]) {
    m.channel_is_displacement = true;
    m.channel_marker = r.string(displacement, "channel.displacement");
    if (!m.find_displacement(m.channel_marker))
      r.fail(displacement, "channel.displacement", "no entry \"" + m.channel_marker + "\" under displacements");
  } else {
    const YAML::Node marker = r.required(channel, "channel", "marker");
    m.channel_marker = r.string(marker, "channel.marker");
    if (!m.find_marker(m.channel_marker))
      r.fail(marker, "channel.marker", "no marker \"" + m.channel_marker + "\" under markers");
  }
  const YAML::Node probe = r.required(channel, "channel", "probe");
  m.channel_probe = r.string(probe, "channel.probe");
  m.channel_probe_where = r.where(probe);
  if (const YAML::Node list = channel["components"]) {
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "channel.components", "must be a list of x, y, z");
    m.components = {false, false, false};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string c = r.string(list[i], "channel.components." + std::to_string(i));
      if (c != "x" && c != "y" && c != "z")
        r.fail(list[i], "channel.components." + std::to_string(i), "\"" + c + "\" is not one of: x, y, z");
      m.components[static_cast<std::size_t>(c[0] - 'x')] = true;
    }
  }
  if (m.channel_is_displacement) {
    // Only the components the record holds can be compared.
    const MarkerColumns& d = *m.find_displacement(m.channel_marker);
    if (!channel["components"])
      for (int c = 0; c < 3; ++c) m.components[static_cast<std::size_t>(c)] = !d.columns[c].empty();
    for (int c = 0; c < 3; ++c)
      if (m.components[static_cast<std::size_t>(c)] && d.columns[c].empty())
        r.fail(channel["components"], "channel.components",
               std::string("component ") + static_cast<char>('x' + c) + " is compared but displacements." +
                   m.channel_marker + " has no " + static_cast<char>('x' + c) + " column");
  }

  const YAML::Node frame = r.required(root, "", "frame");
  r.only_keys(frame, "frame", {"fit", "markers", "nominal", "frames", "capture_gravity"});
  const YAML::Node fit = r.required(frame, "frame", "fit");
  const std::string fit_kind = r.string(fit, "frame.fit");
  if (fit_kind == "rigid") {
    m.frame = ChannelMap::Frame::Rigid;
  } else if (fit_kind == "identity") {
    m.frame = ChannelMap::Frame::Identity;
  } else {
    r.fail(fit, "frame.fit", "\"" + fit_kind + "\" is not one of: rigid, identity");
  }
  if (m.frame == ChannelMap::Frame::Rigid) {
    const YAML::Node list = r.required(frame, "frame", "markers");
    const YAML::Node nominal = r.required(frame, "frame", "nominal");
    if (!list.IsSequence() || list.size() < 3) r.fail(list, "frame.markers", "must list at least 3 markers");
    if (!nominal.IsMap()) r.fail(nominal, "frame.nominal", "must map marker names to [x, y, z] (m)");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = r.string(list[i], "frame.markers." + std::to_string(i));
      if (!m.find_marker(name))
        r.fail(list[i], "frame.markers." + std::to_string(i), "no marker \"" + name + "\" under markers");
      const YAML::Node p = nominal[name];
      if (!p) r.fail(nominal, "frame.nominal." + name, "missing (every frame marker needs its nominal position)");
      m.frame_markers.push_back(name);
      m.nominal_m.push_back(r.vec3(p, "frame.nominal." + name));
    }
  }
  if (const YAML::Node n = frame["frames"]) {
    const double v = r.number(n, "frame.frames");
    if (v < 1 || v != std::floor(v) || v > 1e9) r.fail(n, "frame.frames", "must be an integer in [1, 1e9]");
    m.frame_fit_frames = static_cast<int>(v);
    m.frame_fit_frames_where = r.where(n);
  }
  if (const YAML::Node n = frame["capture_gravity"]) {
    const std::array<double, 3> g = r.vec3(n, "frame.capture_gravity");
    const double norm = std::hypot(g[0], g[1], g[2]);
    if (norm == 0.0) r.fail(n, "frame.capture_gravity", "must not be the zero vector");
    m.capture_gravity = std::array<double, 3>{g[0] / norm, g[1] / norm, g[2] / norm};
  }

  const YAML::Node release = r.required(root, "", "release");
  r.only_keys(release, "release", {"detect", "threshold_m", "baseline_s", "time_s"});
  const YAML::Node detect = r.required(release, "release", "detect");
  const std::string how = r.string(detect, "release.detect");
  if (how == "displacement") {
    m.release = ChannelMap::Release::Displacement;
  } else if (how == "time") {
    m.release = ChannelMap::Release::Time;
    m.release_time_s = r.number(r.required(release, "release", "time_s"), "release.time_s");
  } else {
    r.fail(detect, "release.detect", "\"" + how + "\" is not one of: displacement, time");
  }
  if (const YAML::Node n = release["threshold_m"]) {
    m.release_threshold_m = r.number(n, "release.threshold_m");
    if (m.release_threshold_m <= 0.0) r.fail(n, "release.threshold_m", "must be > 0 m");
  }
  if (const YAML::Node n = release["baseline_s"]) {
    m.baseline_s = r.number(n, "release.baseline_s");
    if (m.baseline_s < 0.0) r.fail(n, "release.baseline_s", "must be >= 0 s (0: the first frame is the rest)");
  }
  return m;
}

}  // namespace

}  // namespace cosim::app
