#include "src/studies/measured_record.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace cosim::app {

namespace {

std::string location(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  if (column > 0) s.append(":").append(std::to_string(column));
  return s;
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// ---- map file ------------------------------------------------------------------------
struct MapReader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    const YAML::Mark m = node.Mark();
    throw DataError(file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, key + ": " + message);
  }
  std::string where(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    return location(file, m.line + 1, m.column + 1);
  }
  void only_keys(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, key, "must be a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (allowed: " + list + ")");
      }
    }
  }
  YAML::Node required(const YAML::Node& map, const std::string& parent, const std::string& k) const {
    const YAML::Node n = map[k];
    if (!n) fail(map, parent.empty() ? k : parent + "." + k, "missing");
    return n;
  }
  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a string");
    return n.as<std::string>();
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a number");
    const std::string text = n.as<std::string>();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      fail(n, key, "must be a finite number, got \"" + text + "\"");
    return v;
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "must be a list of 3 numbers");
    return {number(n[0], key + ".0"), number(n[1], key + ".1"), number(n[2], key + ".2")};
  }
};

}  // namespace

DataError::DataError(std::string file, int line, int column, const std::string& message)
    : std::runtime_error(location(file, line, column) + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

std::size_t CsvTable::column(const std::string& name, const std::string& where) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  std::string list;
  for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
  throw DataError(file, 1, 0, "no column \"" + name + "\" (asked for at " + where + "); the columns are: " + list);
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path, 0, 0, "cannot read the file");
  CsvTable t;
  t.file = path;
  std::string line;
  if (!std::getline(in, line)) throw DataError(path, 1, 0, "empty file (a header line of column names is expected)");
  for (auto& name : split_commas(line)) t.columns.push_back(trim(name));
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (t.columns[c].empty()) throw DataError(path, 1, static_cast<int>(c + 1), "empty column name");
    for (std::size_t d = 0; d < c; ++d)
      if (t.columns[d] == t.columns[c])
        throw DataError(path, 1, static_cast<int>(c + 1), "column \"" + t.columns[c] + "\" appears twice");
  }
  t.values.assign(t.columns.size(), {});
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = split_commas(line);
    if (fields.size() != t.columns.size())
      throw DataError(path, number, 0,
                      std::to_string(fields.size()) + " fields, the header has " + std::to_string(t.columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string text = trim(fields[c]);
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      const std::string what = "column " + std::to_string(c + 1) + " (" + t.columns[c] + ")";
      if (text.empty()) throw DataError(path, number, static_cast<int>(c + 1), what + ": empty field");
      if (end == text.c_str() || *end != '\0' || errno == ERANGE)
        throw DataError(path, number, static_cast<int>(c + 1), what + ": not a number: \"" + text + "\"");
      if (!std::isfinite(v)) throw DataError(path, number, static_cast<int>(c + 1), what + ": " + text + " (not finite)");
      t.values[c].push_back(v);
    }
  }
  if (t.rows() == 0) throw DataError(path, 2, 0, "no data rows");
  return t;
}

const MarkerColumns* ChannelMap::find_marker(const std::string& name) const {
  for (const auto& m : markers)
    if (m.name == name) return &m;
  return nullptr;
}

ChannelMap load_channel_map(const std::string& path) {
  MapReader r{path};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw DataError(path, 0, 0, "cannot read the file");
  } catch (const YAML::Exception& e) {
    throw DataError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
  ChannelMap m;
  m.file = path;
  r.only_keys(root, "", {"time_column", "markers", "channel", "frame", "release"});
  if (const YAML::Node n = root["time_column"]) {
    m.time_column = r.string(n, "time_column");
    m.time_where = r.where(n);
  } else {
    m.time_where = path + " (default time_column)";
  }
  const YAML::Node markers = r.required(root, "", "markers");
  if (!markers.IsMap() || markers.size() == 0) r.fail(markers, "markers", "must be a mapping of marker names to [x, y, z] columns");
  for (const auto& kv : markers) {
    const std::string name = kv.first.as<std::string>();
    const std::string key = "markers." + name;
    if (!kv.second.IsSequence() || kv.second.size() != 3) r.fail(kv.second, key, "must be a list of 3 column names");
    MarkerColumns mc{name, {}, r.where(kv.second)};
    for (int c = 0; c < 3; ++c) mc.columns[c] = r.string(kv.second[c], key + "." + std::to_string(c));
    m.markers.push_back(mc);
  }
  const YAML::Node channel = r.required(root, "", "channel");
  r.only_keys(channel, "channel", {"marker", "probe", "components"});
  const YAML::Node marker = r.required(channel, "channel", "marker");
  m.channel_marker = r.string(marker, "channel.marker");
  if (!m.find_marker(m.channel_marker)) r.fail(marker, "channel.marker", "no marker \"" + m.channel_marker + "\" under markers");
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
      if (!m.find_marker(name)) r.fail(list[i], "frame.markers." + std::to_string(i), "no marker \"" + name + "\" under markers");
      const YAML::Node p = nominal[name];
      if (!p) r.fail(nominal, "frame.nominal." + name, "missing (every frame marker needs its nominal position)");
      m.frame_markers.push_back(name);
      m.nominal_m.push_back(r.vec3(p, "frame.nominal." + name));
    }
  }
  if (const YAML::Node n = frame["frames"]) {
    const double v = r.number(n, "frame.frames");
    if (v < 1 || v != std::floor(v)) r.fail(n, "frame.frames", "must be an integer >= 1");
    m.frame_fit_frames = static_cast<int>(v);
  }
  if (const YAML::Node n = frame["capture_gravity"]) {
    const Eigen::Vector3d g = r.vec3(n, "frame.capture_gravity");
    if (g.norm() == 0.0) r.fail(n, "frame.capture_gravity", "must not be the zero vector");
    m.capture_gravity = g.normalized();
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
    if (m.baseline_s <= 0.0) r.fail(n, "release.baseline_s", "must be > 0 s");
  }
  return m;
}

RigidTransform fit_rigid_transform(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size() || from.size() < 3)
    throw std::invalid_argument("rigid fit: needs at least 3 point pairs");
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    cf += from[i] / n;
    ct += to[i] / n;
  }
  // Cross-covariance H = sum (p_i - cp)(q_i - cq)^T = U S V^T; R = V diag(1, 1, d) U^T,
  // d = sign det(V U^T) (Kabsch 1976; Umeyama 1991, eq. 39-40).
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) H += (from[i] - cf) * (to[i] - ct).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (s[1] <= 1e-12 * std::max(s[0], 1e-300)) throw std::invalid_argument("rigid fit: the points are collinear");
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  RigidTransform t;
  t.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  t.translation = ct - t.rotation * cf;
  double sum = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) sum += (t.rotation * from[i] + t.translation - to[i]).squaredNorm();
  t.rms_m = std::sqrt(sum / n);
  return t;
}

MeasuredChannel read_measured_channel(const std::string& csv_path, const ChannelMap& map) {
  const CsvTable table = read_csv_table(csv_path);
  const std::vector<double>& time = table.values[table.column(map.time_column, map.time_where)];
  for (std::size_t k = 1; k < time.size(); ++k)
    if (!(time[k] > time[k - 1]))
      throw DataError(csv_path, static_cast<int>(k + 2), static_cast<int>(table.column(map.time_column, "") + 1),
                      map.time_column + " = " + std::to_string(time[k]) + " does not increase (previous row: " +
                          std::to_string(time[k - 1]) + ")");
  auto marker_series = [&](const MarkerColumns& mc) {
    std::array<const std::vector<double>*, 3> cols;
    for (int c = 0; c < 3; ++c) cols[c] = &table.values[table.column(mc.columns[c], mc.where)];
    return cols;
  };
  auto position = [](const std::array<const std::vector<double>*, 3>& cols, std::size_t k) {
    return Eigen::Vector3d((*cols[0])[k], (*cols[1])[k], (*cols[2])[k]);
  };
  const std::size_t rows = table.rows();

  MeasuredChannel out;
  out.file = csv_path;
  if (map.frame == ChannelMap::Frame::Rigid) {
    const std::size_t frames = std::min<std::size_t>(static_cast<std::size_t>(map.frame_fit_frames), rows);
    std::vector<Eigen::Vector3d> measured;
    for (const auto& name : map.frame_markers) {
      const auto cols = marker_series(*map.find_marker(name));
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < frames; ++k) mean += position(cols, k) / static_cast<double>(frames);
      measured.push_back(mean);
    }
    try {
      const RigidTransform t = fit_rigid_transform(measured, map.nominal_m);
      out.rotation = t.rotation;
      out.frame_fit_rms_m = t.rms_m;
    } catch (const std::invalid_argument& e) {
      throw DataError(map.file, 0, 0, std::string("frame: ") + e.what());
    }
    if (map.capture_gravity) out.gravity_in_scene = out.rotation * *map.capture_gravity;
  }

  // Rest position, release, displacement in the scene frame.
  const auto cols = marker_series(*map.find_marker(map.channel_marker));
  const double baseline_end = time.front() + map.baseline_s;
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  std::size_t rest_count = 0;
  for (std::size_t k = 0; k < rows && time[k] <= baseline_end; ++k, ++rest_count) rest += position(cols, k);
  rest /= static_cast<double>(rest_count);
  if (map.release == ChannelMap::Release::Time) {
    out.release_time_s = map.release_time_s;
  } else {
    std::size_t k = 0;
    while (k < rows && (position(cols, k) - rest).norm() <= map.release_threshold_m) ++k;
    if (k == rows)
      throw DataError(csv_path, 0, 0, "release not found: marker " + map.channel_marker + " never moves more than " +
                                          std::to_string(map.release_threshold_m) + " m from its rest position");
    // The last frame still within the threshold: the release happened after it.
    out.release_time_s = time[k > 0 ? k - 1 : 0];
  }
  if (out.release_time_s < baseline_end)
    throw DataError(map.file, 0, 0, "release at " + std::to_string(out.release_time_s) +
                                        " s falls inside the rest baseline (release.baseline_s = " +
                                        std::to_string(map.baseline_s) + " s): shorten baseline_s");
  out.components = map.components;
  out.time_s.resize(rows);
  out.displacement_m.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    out.time_s[k] = time[k] - out.release_time_s;
    const Eigen::Vector3d d = out.rotation * (position(cols, k) - rest);
    for (int c = 0; c < 3; ++c) out.displacement_m[k][static_cast<std::size_t>(c)] = map.components[static_cast<std::size_t>(c)] ? d[c] : 0.0;
  }
  return out;
}

}  // namespace cosim::app
