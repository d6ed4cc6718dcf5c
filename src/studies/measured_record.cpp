#include "src/studies/measured_record.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "src/common/text.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {

namespace {

ErrorContext at(std::string file, int line, int column) {
  ErrorContext context;
  context.file = std::move(file);
  context.line = line;
  context.column = column;
  return context;
}

}  // namespace

DataError::DataError(std::string file, int line, int column, const std::string& message)
    : Error(at(std::move(file), line, column), message) {}

std::size_t CsvTable::column(const std::string& name, const std::string& where) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  std::string list;
  for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
  throw DataError(file, 1, 0, "no column \"" + name + "\" (asked for at " + where + "); the columns are: " + list);
}

CsvTable read_csv_table(const std::string& path) {
  std::error_code ec;  // an ifstream opens a directory and reads it as an empty file
  if (std::filesystem::is_directory(path, ec)) throw DataError(path, 0, 0, "is a directory, not a record file");
  std::ifstream in(path);
  if (!in) throw DataError(path, 0, 0, "cannot read the file");
  CsvTable t;
  t.file = path;
  std::string line;
  if (!std::getline(in, line)) throw DataError(path, 1, 0, "empty file (a header line of column names is expected)");
  for (auto& name : split(line, ',')) t.columns.push_back(trim(name));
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
    const std::vector<std::string> fields = split(line, ',');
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
      if (!std::isfinite(v))
        throw DataError(path, number, static_cast<int>(c + 1), what + ": " + text + " (not finite)");
      t.values[c].push_back(v);
    }
  }
  if (t.rows() == 0) throw DataError(path, 2, 0, "no data rows");
  return t;
}

RigidTransform fit_rigid_transform(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size() || from.size() < 3) throw StudyError("rigid fit: needs at least 3 point pairs");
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
  if (s[1] <= 1e-12 * std::max(s[0], 1e-300)) throw StudyError("rigid fit: the points are collinear");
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
                      map.time_column + " = " + std::to_string(time[k]) +
                          " does not increase (previous row: " + std::to_string(time[k - 1]) + ")");
  // A gap: a time step more than kGapFactor times the record's median step (a capture
  // that lost frames); the comparison would interpolate across it as if it were data.
  if (time.size() >= 3) {
    std::vector<double> steps(time.size() - 1);
    for (std::size_t k = 1; k < time.size(); ++k) steps[k - 1] = time[k] - time[k - 1];
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    const double median = steps[steps.size() / 2];
    for (std::size_t k = 1; k < time.size(); ++k)
      if (time[k] - time[k - 1] > kGapFactor * median)
        throw DataError(csv_path, static_cast<int>(k + 2), static_cast<int>(table.column(map.time_column, "") + 1),
                        map.time_column + " jumps from " + format_number(time[k - 1]) + " to " +
                            format_number(time[k]) + " s, " + format_number((time[k] - time[k - 1]) / median, 3) +
                            " times the record's median step (" + format_number(median) +
                            " s): frames are missing (a gap in the record)");
  }
  const std::vector<double> zeros(table.rows(), 0.0);  // a displacement component the record lacks
  auto marker_series = [&](const MarkerColumns& mc) {
    std::array<const std::vector<double>*, 3> cols;
    for (int c = 0; c < 3; ++c)
      cols[c] = mc.columns[c].empty() ? &zeros : &table.values[table.column(mc.columns[c], mc.where)];
    return cols;
  };
  auto position = [](const std::array<const std::vector<double>*, 3>& cols, std::size_t k) {
    return Eigen::Vector3d((*cols[0])[k], (*cols[1])[k], (*cols[2])[k]);
  };
  const std::size_t rows = table.rows();

  MeasuredChannel out;
  out.file = csv_path;
  if (map.frame == ChannelMap::Frame::Rigid) {
    const std::size_t frames = static_cast<std::size_t>(map.frame_fit_frames);
    std::vector<Eigen::Vector3d> measured;
    for (const auto& name : map.frame_markers) {
      const auto cols = marker_series(*map.find_marker(name));  // a missing column is named first
      // Averaging fewer frames than asked would change the fitted frame (and the fit)
      // without a word: refuse.
      if (frames > rows) {
        const std::string& where = map.frame_fit_frames_where.empty() ? map.file : map.frame_fit_frames_where;
        throw Error({}, where + ": frame.frames: " + std::to_string(frames) + " frames asked for the frame fit, but " +
                            csv_path + " has " + std::to_string(rows) + " rows; give at most " + std::to_string(rows));
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < frames; ++k) mean += position(cols, k) / static_cast<double>(frames);
      measured.push_back(mean);
    }
    try {
      std::vector<Eigen::Vector3d> nominal;
      for (const auto& p : map.nominal_m) nominal.emplace_back(p[0], p[1], p[2]);
      const RigidTransform t = fit_rigid_transform(measured, nominal);
      out.rotation = t.rotation;
      out.frame_fit_rms_m = t.rms_m;
    } catch (const StudyError& e) {
      throw DataError(map.file, 0, 0, std::string("frame: ") + e.what());
    }
    if (const auto& g = map.capture_gravity)
      out.gravity_in_scene = out.rotation * Eigen::Vector3d((*g)[0], (*g)[1], (*g)[2]);
  }

  // Rest position, release, displacement in the scene frame.
  const auto cols = marker_series(map.channel_is_displacement ? *map.find_displacement(map.channel_marker)
                                                               : *map.find_marker(map.channel_marker));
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
      throw DataError(csv_path, 0, 0,
                      "release not found: " + std::string(map.channel_is_displacement ? "displacement " : "marker ") +
                          map.channel_marker + " never moves more than " +
                          std::to_string(map.release_threshold_m) + " m from its rest position");
    // The last frame still within the threshold: the release happened after it.
    out.release_time_s = time[k > 0 ? k - 1 : 0];
  }
  if (out.release_time_s < baseline_end)
    throw DataError(map.file, 0, 0,
                    "release at " + std::to_string(out.release_time_s) +
                        " s falls inside the rest baseline (release.baseline_s = " + std::to_string(map.baseline_s) +
                        " s): shorten baseline_s");
  out.components = map.components;
  out.time_s.resize(rows);
  out.displacement_m.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    out.time_s[k] = time[k] - out.release_time_s;
    const Eigen::Vector3d d = out.rotation * (position(cols, k) - rest);
    for (int c = 0; c < 3; ++c)
      out.displacement_m[k][static_cast<std::size_t>(c)] = map.components[static_cast<std::size_t>(c)] ? d[c] : 0.0;
  }
  return out;
}

}  // namespace cosim::app
