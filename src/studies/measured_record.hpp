#pragma once
// Measured records for sim-to-real comparisons: a numeric CSV (motion capture) and a
// channel map (YAML) that says how one rig's records correspond to a scene.
//
// The CSV: one header line of column names, then one line per frame of numbers
// separated by commas; the time column must increase strictly; NaN, infinities and
// empty fields are errors.
//
// The map (one per rig, so it serves every run of that rig):
//
//   time_column: t_s
//   markers:                       # measured points: their x, y, z columns (m)
//     m0: [m0_x_m, m0_y_m, m0_z_m]
//     ...
//   channel: {marker: m0, probe: m0, components: [z]}   # the compared marker, the scene
//                                  # probe it matches, and the compared scene-frame
//                                  # components of its displacement (default [x, y, z])
//   frame:                         # measurement frame -> scene frame
//     fit: rigid                   # rigid: Kabsch fit of `markers` at rest onto `nominal`;
//                                  # identity: the CSV is already in the scene frame
//     markers: [m0, m1, m2, m3, m4, m5]
//     nominal: {m0: [0, 0.015, 0.036], ...}   # scene-frame positions at rest (m)
//     frames: 1                    # leading frames averaged for the fit (>= 1)
//     capture_gravity: [-1, 0, 0]  # optional: gravity's direction in the CSV frame, to
//                                  # report it in the scene frame (a check of the fit)
//   release:                       # the time origin of the comparison
//     detect: displacement         # displacement: first frame whose channel is more than
//                                  # threshold_m from its rest position; time: at time_s
//     threshold_m: 0.0005
//     baseline_s: 0.3              # rest position = mean over the first baseline_s
//     time_s: 0.72                 # detect: time
//
// Errors are DataError with `file:line` (and `:column` where there is one) and what
// is wrong: a missing column, a non-number, NaN, a time that does not increase, an
// unknown marker, a malformed map key.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim::app {

class DataError : public std::runtime_error {
 public:
  // line and column 1-based, 0 when not known.
  DataError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_, column_;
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

struct MarkerColumns {
  std::string name;
  std::array<std::string, 3> columns;
  std::string where;  // "map.yaml:5:7", for errors about these columns
};

struct ChannelMap {
  std::string file;
  std::string time_column = "t_s";
  std::string time_where;
  std::vector<MarkerColumns> markers;
  std::string channel_marker, channel_probe;
  std::string channel_probe_where;  // file:line:col of channel.probe
  std::array<bool, 3> components{true, true, true};  // compared x, y, z (scene frame)
  enum class Frame { Rigid, Identity } frame = Frame::Rigid;
  std::vector<std::string> frame_markers;
  std::vector<Eigen::Vector3d> nominal_m;  // per frame marker, scene frame (m)
  int frame_fit_frames = 1;
  std::optional<Eigen::Vector3d> capture_gravity;
  enum class Release { Displacement, Time } release = Release::Displacement;
  double release_threshold_m = 5e-4;
  double baseline_s = 0.3;
  double release_time_s = 0.0;

  const MarkerColumns* find_marker(const std::string& name) const;
};

// Reads and checks a map file (DataError with file:line:column).
ChannelMap load_channel_map(const std::string& path);

// One measured channel in the scene frame, time 0 at the release.
struct MeasuredChannel {
  std::string file;
  std::vector<double> time_s;                           // file time - release_time_s
  std::vector<std::array<double, 3>> displacement_m;    // R (p(t) - p_rest), scene frame; 0
                                                        // in the components not compared
  std::array<bool, 3> components{true, true, true};     // the map's channel.components
  double release_time_s = 0.0;                          // in the file's time
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // measurement -> scene frame
  double frame_fit_rms_m = 0.0;                         // Kabsch residual (RMS over markers)
  std::optional<Eigen::Vector3d> gravity_in_scene;      // unit, when capture_gravity is given
};

MeasuredChannel read_measured_channel(const std::string& csv_path, const ChannelMap& map);

// Rotation R and translation t minimising sum |R p_i + t - q_i|^2 (Kabsch 1976, with
// the reflection guard det R = +1; Umeyama 1991 without scale). At least 3 points,
// not collinear (std::invalid_argument otherwise).
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_m = 0.0;  // sqrt(mean |R p_i + t - q_i|^2)
};
RigidTransform fit_rigid_transform(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

}  // namespace cosim::app
