#pragma once
// Measured records for sim-to-real comparisons: a numeric CSV (motion capture) and a
// channel map (YAML, read by the scene layer) that says how one rig's records
// correspond to a scene.
//
// The CSV: one header line of column names, then one line per frame of numbers
// separated by commas; the time column must increase strictly, without a gap (a step
// more than kGapFactor times the median step); NaN, infinities and empty fields are
// errors.
//
// The channel map (how one rig's records correspond to a scene) is
// src/scene/channel_map.hpp.
//
// Errors are DataError with `file:line` (and `:column` where there is one) and what
// is wrong: a missing column, a non-number, NaN, a time that does not increase.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/common/error.hpp"
#include "src/scene/channel_map.hpp"

namespace cosim::app {

// An error in a measured record: app::Error with the file, line and column.
// A time step this many times the record's median step is a gap (frames lost).
inline constexpr double kGapFactor = 5.0;

class DataError : public Error {
 public:
  // line and column 1-based, 0 when not known.
  DataError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return context().file; }
  int line() const { return context().line; }
  int column() const { return context().column; }
};

// A numeric table: columns[c] names values[c] (one value per data row).
struct CsvTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  // column-major
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  // Index of `name`; DataError naming `where` (the map key that asks for it) if absent.
  std::size_t column(const std::string& name, const std::string& where) const;
};

CsvTable read_csv_table(const std::string& path);

// One measured channel in the scene frame, time 0 at the release.
struct MeasuredChannel {
  std::string file;
  std::vector<double> time_s;                              // file time - release_time_s
  std::vector<std::array<double, 3>> displacement_m;       // R (p(t) - p_rest), scene frame; 0
                                                           // in the components not compared
  std::array<bool, 3> components{true, true, true};        // the map's channel.components
  double release_time_s = 0.0;                             // in the file's time
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // measurement -> scene frame
  double frame_fit_rms_m = 0.0;                            // Kabsch residual (RMS over markers)
  std::optional<Eigen::Vector3d> gravity_in_scene;         // unit, when capture_gravity is given
};

MeasuredChannel read_measured_channel(const std::string& csv_path, const ChannelMap& map);

// Rotation R and translation t minimising sum |R p_i + t - q_i|^2 (Kabsch 1976, with
// the reflection guard det R = +1; Umeyama 1991 without scale). At least 3 points,
// not collinear (StudyError, src/studies/study_input.hpp, otherwise).
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_m = 0.0;  // sqrt(mean |R p_i + t - q_i|^2)
};
RigidTransform fit_rigid_transform(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

}  // namespace cosim::app
