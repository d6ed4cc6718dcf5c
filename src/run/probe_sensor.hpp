#pragma once
// What a real sensor (a motion-capture marker, an encoder, a laser triangulator)
// records of a position probe: the probe's `sensor` keys (SensorSpec in
// src/scene/spec.hpp). The chain, for a signal x(t) of k components:
//
//   1. measured x: the probe's value, or the marker point `stand_off_m` away from the
//      probe's nodes, turned with them (MarkerGeometry below), in the capture frame
//      q = R_f p + t_f when `frame` is given (then a position, not a displacement).
//   2. low-pass: first order, y' = (x - y) / tau, tau = 1 / (2 pi f_c), integrated
//      exactly for an input held over each step (zero-order hold):
//      y_n = y_{n-1} + (1 - exp(-dt_n / tau)) (x_n - y_{n-1})
//      (Franklin, Powell & Workman, Digital Control of Dynamic Systems, sec. 4.3),
//      at every engine step, so the record does not depend on the sampling. Starts at
//      rest on the initial value (y_0 = x_0). f_c = 0: y = x.
//   3. latency: the value recorded at t is y(t - latency), linearly interpolated
//      between the step ends around it (a ring buffer of the last step ends, sized at
//      the start for the latency over half the first step); before t = latency, y_0.
//   4. sampling: at the history's samples (rate_hz = 0) or at t_k = k / rate_hz on the
//      sensor's own time axis, interpolated between the step ends around t_k.
//   5. noise: zero-mean Gaussian of standard deviation noise_m added to each component
//      at each sample: std::mt19937_64 (seeded with `seed`, default the FNV-1a hash of
//      the probe name) through the Box-Muller transform written out here (Box & Muller
//      1958, z = sqrt(-2 ln u1) cos(2 pi u2)), so records are the same with every
//      standard library (std::normal_distribution's algorithm is not specified).
//
// All defaults are the identity: no filter, no delay, no noise, no offset, the scene
// frame; then the recorded value is the probe's value bit for bit.
// The state (filter, buffer, generator, own clock and own record) goes through
// visit_state, so a restarted run records what an uninterrupted one does.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "src/common/error.hpp"
#include "src/model/probes.hpp"
#include "src/scene/spec.hpp"
#include "state/state_archive.hpp"

namespace cosim::app {

class SceneModel;

// The signal processing of one sensor, on a signal given step by step.
struct SensorSettings {
  std::size_t components = 3;
  double rate_hz = 0.0;
  double latency_s = 0.0;
  double low_pass_hz = 0.0;
  double noise_std = 0.0;
  std::uint64_t seed = 0;
};

class SensorSignal {
 public:
  static constexpr std::size_t kMaxComponents = ProbeValues::kMaxColumns;
  // `first_step_s` and `end_time_s` size the latency buffer and the own-rate record, so
  // that a run allocates nothing after the start.
  SensorSignal(const SensorSettings& settings, double first_step_s, double end_time_s);

  // The measured signal at a step end t (the first call: the initial state). With an own
  // rate, takes the samples t_k in (previous t, t] into record().
  void advance(double t, std::span<const double> x);
  // The sample at time t (the history's sampling, rate_hz = 0): the delayed filtered
  // signal plus noise; draws from the generator.
  void sample(double t, std::span<double> out);
  // The delayed filtered signal y(t - latency), no noise.
  void delayed(double t, std::span<double> out) const;
  // The filtered signal now.
  std::span<const double> filtered() const { return {y_.data(), settings_.components}; }

  bool own_rate() const { return settings_.rate_hz > 0.0; }
  const std::vector<double>& record_time() const { return record_time_; }
  const std::vector<double>& record_values() const { return record_values_; }  // rows x components

  void visit_state(state::StateArchive& archive);

  // One standard normal draw (Box-Muller on two 53-bit uniforms).
  static double standard_normal(std::mt19937_64& generator);

 private:
  struct Entry {
    double t = 0.0;
    std::array<double, kMaxComponents> y{};
  };
  const Entry& entry(std::size_t age) const;  // 0 = newest
  void take(double t, std::span<double> out);

  SensorSettings settings_;
  double filter_tau_s_ = 0.0;  // 0 = no filter
  std::array<double, kMaxComponents> y_{};
  std::array<double, kMaxComponents> initial_{};
  std::vector<Entry> ring_;            // the last step ends, newest at head_
  std::size_t head_ = 0, stored_ = 0;  // stored_ <= ring_.size()
  bool initial_dropped_ = false;       // the initial entry was overwritten
  bool started_ = false;
  std::mt19937_64 generator_;
  double next_sample_index_ = 0.0;  // own rate: k of the next t_k
  std::vector<double> record_time_, record_values_;
};

// Where a sensor's marker is, from the model: the probe's value moved by the stand-off
// and put into the capture frame (step 1 above). The stand-off turns with the best-fit
// rotation (Kabsch: the polar factor of H = sum_j (x_j - x_c)(X_j - X_c)^T, by SVD) of
// the probe nodes' neighbourhood: every node of the elements that hold a probe node.
class MarkerGeometry {
 public:
  MarkerGeometry(const SceneModel& model, std::size_t probe);
  // The measured signal now (its components: columns()).
  void measure(const SceneModel& model, std::span<double> out) const;
  // The columns recorded: the probe's, or x, y, z (m) in a capture frame.
  std::vector<Column> columns() const { return columns_; }

 private:
  std::size_t probe_;
  bool fe_nodes_ = false;  // a point / finger_tip probe
  bool has_offset_ = false, has_frame_ = false;
  int fe_body_ = -1;
  std::vector<fe::Index> neighbours_;
  Eigen::Vector3d reference_centroid_ = Eigen::Vector3d::Zero();  // of the neighbourhood
  Eigen::Vector3d reference_probe_ = Eigen::Vector3d::Zero();     // mean reference position of the probe nodes
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();              // world frame at t = 0
  Eigen::Matrix3d frame_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d frame_translation_ = Eigen::Vector3d::Zero();
  std::vector<Column> columns_;
};

// The settings of probe `probe`'s sensor (its seed resolved: the key, or the FNV-1a hash
// of the name).
SensorSettings sensor_settings(const ProbeSpec& probe, std::size_t components);
std::uint64_t name_seed(const std::string& name);

}  // namespace cosim::app
