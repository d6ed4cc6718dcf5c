#pragma once
// The channel map of a measured record (YAML) as plain data: how one rig's motion
// capture records (src/studies/measured_record.hpp reads the CSV) correspond to a
// scene. Read here because YAML is the scene layer's format.
//
// The map (one per rig, so it serves every run of that rig):
//
//   time_column: t_s
//   markers:                       # measured points: their x, y, z columns (m)
//     m0: [m0_x_m, m0_y_m, m0_z_m]
//     ...
//   displacements:                 # optional (instead of or beside markers): columns that
//     tip: {y: tip_y_m}            # hold a displacement, any of x, y, z (m)
//   channel: {marker: m0, probe: m0, components: [z]}   # the compared marker, the scene
//                                  # probe it matches, and the compared scene-frame
//                                  # components of its displacement (default [x, y, z]);
//                                  # or {displacement: tip, probe: ...} (default: the
//                                  # components it has)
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
//     baseline_s: 0.3              # rest position = mean over the first baseline_s (0:
//                                  # the first frame)
//     time_s: 0.72                 # detect: time
//
// Errors are app::Error with `file:line:column`, the key and what is wrong (a missing
// or unknown key, a non-number, an unknown marker).
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace cosim::app {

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
  // Columns that hold a displacement directly (scene frame after the frame fit, m):
  // an empty column name is a component the record does not have.
  std::vector<MarkerColumns> displacements;
  bool channel_is_displacement = false;  // channel.displacement rather than channel.marker
  std::string channel_marker, channel_probe;  // channel_marker: the marker or displacement name
  std::string channel_probe_where;                   // file:line:col of channel.probe
  std::array<bool, 3> components{true, true, true};  // compared x, y, z (scene frame)
  enum class Frame { Rigid, Identity } frame = Frame::Rigid;
  std::vector<std::string> frame_markers;
  std::vector<std::array<double, 3>> nominal_m;  // per frame marker, scene frame (m)
  int frame_fit_frames = 1;
  std::string frame_fit_frames_where;                    // file:line:col of frame.frames ("" = the default)
  std::optional<std::array<double, 3>> capture_gravity;  // unit vector, CSV frame
  enum class Release { Displacement, Time } release = Release::Displacement;
  double release_threshold_m = 5e-4;
  double baseline_s = 0.3;
  double release_time_s = 0.0;

  const MarkerColumns* find_marker(const std::string& name) const;
  const MarkerColumns* find_displacement(const std::string& name) const;
};

// Reads and checks a map file (app::Error with file:line:column and the key).
ChannelMap load_channel_map(const std::string& path);

}  // namespace cosim::app
