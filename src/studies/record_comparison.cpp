#include "src/studies/record_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cosim::app {

std::array<double, 3> displacement_at(const ProbeHistory& h, double t) {
  if (t <= h.time_s.front()) return t < 0.0 ? std::array<double, 3>{0.0, 0.0, 0.0} : h.displacement_m.front();
  if (t >= h.time_s.back()) return h.displacement_m.back();
  const auto it = std::upper_bound(h.time_s.begin(), h.time_s.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - h.time_s.begin());
  const double w = (t - h.time_s[k - 1]) / (h.time_s[k] - h.time_s[k - 1]);
  std::array<double, 3> u;
  for (int c = 0; c < 3; ++c) u[c] = (1.0 - w) * h.displacement_m[k - 1][c] + w * h.displacement_m[k][c];
  return u;
}

RecordComparison::RecordComparison(const MeasuredChannel& record, double before_release_s)
    : components_(record.components) {
  for (std::size_t k = 0; k < record.time_s.size(); ++k)
    if (record.time_s[k] >= -before_release_s) {
      time_.push_back(record.time_s[k]);
      measured_.push_back(record.displacement_m[k]);
    }
}

double RecordComparison::rss(const ProbeHistory& h, double t0) const {
  double sum = 0.0;
  for (std::size_t k = 0; k < time_.size(); ++k) {
    const std::array<double, 3> s = simulated(h, time_[k] + t0);
    for (int c = 0; c < 3; ++c) sum += (s[c] - measured_[k][c]) * (s[c] - measured_[k][c]);
  }
  return sum;
}

std::pair<double, double> RecordComparison::best_offset(const ProbeHistory& h, double t0_max, double step) const {
  if (t0_max <= 0.0) return {0.0, rss(h, 0.0)};
  double best_t = 0.0, best = rss(h, 0.0);
  const int n = static_cast<int>(std::ceil(t0_max / step));
  for (int i = -n; i <= n; ++i) {
    const double t = std::clamp(i * step, -t0_max, t0_max);
    if (const double f = rss(h, t); f < best) {
      best = f;
      best_t = t;
    }
  }
  // Golden-section search (Kiefer 1953) in the grid cell around the best point.
  double a = std::max(-t0_max, best_t - step), b = std::min(t0_max, best_t + step);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = rss(h, c), fd = rss(h, d);
  for (int i = 0; i < 30; ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = rss(h, c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = rss(h, d);
    }
  }
  const double t = fc < fd ? c : d, f = std::min(fc, fd);
  return f < best ? std::pair{t, f} : std::pair{best_t, best};
}

ComparedRecord RecordComparison::compare(const ProbeHistory& h, double t0, const RingDownOptions& ring) const {
  ComparedRecord r;
  r.time_s = time_;
  r.measured_m = measured_;
  r.t0_s = t0;
  r.simulated_m.reserve(time_.size());
  for (double t : time_) r.simulated_m.push_back(simulated(h, t + t0));
  r.rms_m = std::sqrt(rss(h, t0) / static_cast<double>(time_.size()));
  r.measured_ring_down = analyse_ring_down(r.time_s, r.measured_m, ring);
  r.simulated_ring_down = analyse_ring_down(r.time_s, r.simulated_m, ring);
  return r;
}

double RecordComparison::lag1_autocorrelation(const ProbeHistory& h, double t0) const {
  double num = 0.0, den = 0.0;
  std::array<double, 3> previous{};
  for (std::size_t k = 0; k < time_.size(); ++k) {
    const std::array<double, 3> s = simulated(h, time_[k] + t0);
    std::array<double, 3> r;
    for (int c = 0; c < 3; ++c) r[c] = s[c] - measured_[k][c];
    den += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (k > 0) num += r[0] * previous[0] + r[1] * previous[1] + r[2] * previous[2];
    previous = r;
  }
  return den > 0.0 ? num / den : 0.0;
}

std::array<double, 3> RecordComparison::simulated(const ProbeHistory& h, double t) const {
  std::array<double, 3> u = displacement_at(h, t);
  for (std::size_t c = 0; c < 3; ++c)
    if (!components_[c]) u[c] = 0.0;
  return u;
}

std::string compared_csv(const ComparedRecord& c) {
  std::ostringstream csv;
  csv << "t_s,meas_x_m,meas_y_m,meas_z_m,sim_x_m,sim_y_m,sim_z_m\n";
  char line[256];
  for (std::size_t k = 0; k < c.time_s.size(); ++k) {
    std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", c.time_s[k], c.measured_m[k][0],
                  c.measured_m[k][1], c.measured_m[k][2], c.simulated_m[k][0], c.simulated_m[k][1],
                  c.simulated_m[k][2]);
    csv << line;
  }
  return csv.str();
}

}  // namespace cosim::app
