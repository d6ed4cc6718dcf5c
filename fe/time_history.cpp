#include "fe/time_history.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace cosim::fe {

double TimeHistory::at(double t) const {
  const double tau = t - start;
  if (shape == HistoryShape::Tabulated) {
    if (table.empty()) return 0.0;
    if (tau <= table.front()[0]) return table.front()[1];
    if (tau >= table.back()[0]) return table.back()[1];
    // Binary search for the segment [tau_k, tau_k+1] holding tau.
    std::size_t lo = 0, hi = table.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (table[mid][0] <= tau ? lo : hi) = mid;
    }
    const HistoryPoint& a = table[lo];
    const HistoryPoint& b = table[hi];
    return a[1] + (b[1] - a[1]) * (tau - a[0]) / (b[0] - a[0]);
  }
  if (tau < 0.0) return 0.0;
  const double T = duration;
  switch (shape) {
    case HistoryShape::Constant: return (T <= 0.0 || tau <= T) ? 1.0 : 0.0;
    case HistoryShape::HalfSine: return tau <= T ? std::sin(std::numbers::pi * tau / T) : 0.0;
    case HistoryShape::Ramp: return (T <= 0.0 || tau >= T) ? 1.0 : tau / T;
    case HistoryShape::Cosine: return (T <= 0.0 || tau >= T) ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * tau / T));
    case HistoryShape::Tabulated: break;
  }
  return 0.0;
}

double TimeHistory::integral() const {
  constexpr double never_ends = std::numeric_limits<double>::infinity();
  switch (shape) {
    case HistoryShape::Constant: return duration > 0.0 ? duration : never_ends;
    case HistoryShape::HalfSine: return 2.0 * duration / std::numbers::pi;
    case HistoryShape::Ramp:
    case HistoryShape::Cosine: return never_ends;
    case HistoryShape::Tabulated: {
      // Nonzero before the first point (held from t = -infinity on) or after the last
      // one never ends; otherwise the trapezoidal sum is exact for the linear pieces.
      if (table.empty()) return 0.0;
      if (table.front()[1] != 0.0 || table.back()[1] != 0.0) return never_ends;
      double sum = 0.0;
      for (std::size_t k = 1; k < table.size(); ++k)
        sum += 0.5 * (table[k][1] + table[k - 1][1]) * (table[k][0] - table[k - 1][0]);
      return sum;
    }
  }
  return never_ends;
}

std::string history_table_problem(std::span<const HistoryPoint> table) {
  if (table.empty()) return "needs at least one [t_s, factor] point";
  for (std::size_t k = 0; k < table.size(); ++k) {
    if (!std::isfinite(table[k][0]) || !std::isfinite(table[k][1]))
      return "point " + std::to_string(k) + " is not finite";
    if (k > 0 && !(table[k][0] > table[k - 1][0]))
      return "times must increase strictly (point " + std::to_string(k) + " is not after point " +
             std::to_string(k - 1) + ")";
  }
  return "";
}

}  // namespace cosim::fe
