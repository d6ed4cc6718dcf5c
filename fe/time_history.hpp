#pragma once
// A scalar time history g(t) (-), the one vocabulary of the scene's load histories
// (fe_bodies[].loads[]) and of the gravity history (simulation.gravity_history). With
// tau = t - start and T = duration:
//   constant:  g = 1 from start on; with T > 0 only over [start, start + T], 0 after
//   half_sine: g = sin(pi tau / T) over [start, start + T], 0 outside
//   ramp:      g = tau / T over [start, start + T], then 1 (T = 0: a step to 1)
//   cosine:    g = (1 - cos(pi tau / T)) / 2 over [start, start + T], then 1 (a
//              half-cosine rise with zero slope at both ends; T = 0: a step to 1)
//   tabulated: piecewise linear through the table's (tau_k, g_k) points, the first
//              value before the first point, the last one held after the last point
// and g = 0 before start for every shape but tabulated (whose table says what it is).
// Built once (the table is copied then); at() does not allocate.
#include <array>
#include <span>
#include <string>
#include <vector>

namespace cosim::fe {

enum class HistoryShape { Constant, HalfSine, Ramp, Cosine, Tabulated };

// One point of a tabulated history: {tau (s), g (-)}.
using HistoryPoint = std::array<double, 2>;

struct TimeHistory {
  HistoryShape shape = HistoryShape::Constant;
  double start = 0.0;               // (s)
  double duration = 0.0;            // (s), >= 0
  std::vector<HistoryPoint> table;  // tabulated only: times relative to start

  // g at time t (s).
  double at(double t) const;
  // Integral of g over all time (s); +infinity for a history that does not end (ramp,
  // cosine, constant with T = 0, a table whose last value is not 0).
  double integral() const;
};

// Why a table cannot serve as a history ("" when it can): at least one point, finite
// values, strictly increasing times.
std::string history_table_problem(std::span<const HistoryPoint> table);

}  // namespace cosim::fe
