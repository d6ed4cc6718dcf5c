#pragma once
// A simulated probe history compared with a measured channel (src/studies/
// measured_record.hpp) on the measured times: the misfit, the time offset t0 that
// aligns them (simulated time = measured time + t0), and the compared pair with both
// ring-downs. Shared by the damping fit and the sim-to-real diagnosis, so that both
// align and measure a gap the same way.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "src/studies/measured_record.hpp"
#include "src/studies/ring_down.hpp"

namespace cosim::app {

// A probe's displacement (m, scene frame) sampled at the first step end at or after
// each multiple of `every_s`.
struct ProbeHistory {
  std::vector<double> time_s;
  std::vector<std::array<double, 3>> displacement_m;
  std::int64_t steps = 0;
  double wall_s = 0.0;
};
// A compared pair: measured and simulated displacement on the measured times
// (t = 0 at the release, simulated time = t + t0).
struct ComparedRecord {
  std::vector<double> time_s;
  std::vector<std::array<double, 3>> measured_m, simulated_m;
  double rms_m = 0.0;  // sqrt(mean |d_sim - d_meas|^2)
  double t0_s = 0.0;
  RingDown measured_ring_down, simulated_ring_down;
};

// The measured samples from `before_release_s` before the release on, and the misfit
// of simulated histories against them in the compared components.
class RecordComparison {
 public:
  RecordComparison(const MeasuredChannel& record, double before_release_s);
  std::size_t samples() const { return time_.size(); }
  double end_time() const { return time_.back(); }
  const std::vector<double>& times() const { return time_; }
  const std::vector<std::array<double, 3>>& measured() const { return measured_; }

  // Sum over samples of |d_sim(t + t0) - d_meas(t)|^2 (m^2).
  double rss(const ProbeHistory& h, double t0) const;
  // Best t0 in [-t0_max, t0_max] and its rss: a grid at `step` (the misfit of an
  // oscillation has a local minimum every period, so a local search alone could lock
  // onto the wrong one), then golden-section search in the best grid cell.
  std::pair<double, double> best_offset(const ProbeHistory& h, double t0_max, double step) const;
  ComparedRecord compare(const ProbeHistory& h, double t0, const RingDownOptions& ring) const;
  // Lag-1 autocorrelation of the residual vectors, sum r_k . r_{k+1} / sum |r_k|^2.
  double lag1_autocorrelation(const ProbeHistory& h, double t0) const;

 private:
  // The simulated displacement in the compared components (0 in the others, as measured).
  std::array<double, 3> simulated(const ProbeHistory& h, double t) const;
  std::array<bool, 3> components_;
  std::vector<double> time_;
  std::vector<std::array<double, 3>> measured_;
};

// The pair as CSV: t_s, meas_x_m, meas_y_m, meas_z_m, sim_x_m, sim_y_m, sim_z_m.
std::string compared_csv(const ComparedRecord& pair);

// Linear interpolation of a sampled history at time t (before the first sample: the
// state at rest, 0; after the last: the last sample).
std::array<double, 3> displacement_at(const ProbeHistory& h, double t);

}  // namespace cosim::app
