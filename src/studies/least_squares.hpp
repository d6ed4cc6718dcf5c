#pragma once
// Bounded Levenberg-Marquardt on the unit box for fits whose every evaluation is a full
// explicit run (Levenberg 1944, Marquardt 1963; the scaled damping diag(J^T J) as in
// Nocedal & Wright, Numerical Optimization, 2006, sec. 10.3). It is built for a
// batching executor: every evaluation of one iteration (the finite-difference columns,
// the trial steps at several damping values) is handed over as one batch, so that
// worker processes run them side by side, where Nelder-Mead's evaluations come one at
// a time. Between fresh Jacobians the model is kept by Broyden's rank-one update
// J += (dr - J dx) dx^T / |dx|^2 (Broyden 1965; Nocedal & Wright sec. 11.1), which
// costs no run: a Jacobian the caller already has (a screening's signatures) starts it.
// Trial points are clamped into [0, 1]^n (a projected step). Deterministic: the batch
// order and every choice depend only on the values returned.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

namespace cosim::app {

// Residual vectors of a batch of points, in order; std::nullopt for a failed
// evaluation (a run a guard stopped). A residual must keep its length across points.
using BatchResiduals =
    std::function<std::vector<std::optional<Eigen::VectorXd>>(const std::vector<std::vector<double>>& points)>;

struct LeastSquaresOptions {
  int max_evaluations = 20;       // budget of points, the start included
  double difference_step = 0.1;   // forward difference in unit coordinates (toward the interior)
  int trial_steps = 2;            // damping values tried per iteration (lambda, 30 lambda, ...), in one batch
  double initial_damping = 1e-2;  // lambda of the first iteration (relative to diag(J^T J))
  double step_tolerance = 2e-3;   // stop when the accepted step is shorter (unit coordinates)
  double rss_tolerance = 1e-4;    // ... or the relative decrease of the RSS smaller
  // A Jacobian at x0 the caller already has (columns: d r / d u_i); none: differences.
  std::optional<Eigen::MatrixXd> initial_jacobian;
  // The residual at x0 if the caller has it (saves the first evaluation).
  std::optional<Eigen::VectorXd> initial_residual;
};

struct LeastSquaresResult {
  std::vector<double> x;                                          // the best point
  double rss = 0.0;                                               // |r|^2 there (+inf: nothing evaluated well)
  Eigen::MatrixXd jacobian;                                       // the last model's Jacobian (unit coordinates)
  int evaluations = 0;                                            // points evaluated (the start included)
  std::vector<std::pair<std::vector<double>, double>> evaluated;  // every (point, rss)
};

LeastSquaresResult least_squares_in_unit_box(const BatchResiduals& residuals, std::vector<double> x0,
                                             const LeastSquaresOptions& options);

}  // namespace cosim::app
