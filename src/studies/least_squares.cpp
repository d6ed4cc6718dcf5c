#include "src/studies/least_squares.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cosim::app {

namespace {

std::vector<double> clamped(const Eigen::VectorXd& u) {
  std::vector<double> out(static_cast<std::size_t>(u.size()));
  for (Eigen::Index i = 0; i < u.size(); ++i) out[static_cast<std::size_t>(i)] = std::clamp(u[i], 0.0, 1.0);
  return out;
}

Eigen::VectorXd as_vector(const std::vector<double>& u) {
  return Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
}

// The index of the residual below `rss` with the smallest |r|^2 and the right length;
// rs.size() when none is.
std::size_t best_below(const std::vector<std::optional<Eigen::VectorXd>>& rs, Eigen::Index length, double rss) {
  std::size_t best = rs.size();
  for (std::size_t i = 0; i < rs.size(); ++i)
    if (rs[i] && rs[i]->size() == length && rs[i]->squaredNorm() < rss) {
      best = i;
      rss = rs[i]->squaredNorm();
    }
  return best;
}

}  // namespace

LeastSquaresResult least_squares_in_unit_box(const BatchResiduals& residuals, std::vector<double> x0,
                                             const LeastSquaresOptions& o) {
  const auto n = static_cast<Eigen::Index>(x0.size());
  for (double& v : x0) v = std::clamp(v, 0.0, 1.0);
  LeastSquaresResult out;
  out.x = x0;
  out.rss = std::numeric_limits<double>::infinity();
  if (n == 0) return out;

  // Every evaluation goes through here: the budget, the record of (point, rss).
  auto evaluate = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::optional<Eigen::VectorXd>> rs = residuals(points);
    rs.resize(points.size());
    out.evaluations += static_cast<int>(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      out.evaluated.emplace_back(points[i], rs[i] ? rs[i]->squaredNorm() : std::numeric_limits<double>::infinity());
    return rs;
  };
  const auto budget_left = [&] { return o.max_evaluations - out.evaluations; };

  Eigen::VectorXd x = as_vector(x0), r;
  if (o.initial_residual) {
    r = *o.initial_residual;
    out.evaluated.emplace_back(x0, r.squaredNorm());
  } else {
    const auto rs = evaluate({x0});
    if (!rs[0]) return out;
    r = *rs[0];
  }
  out.rss = r.squaredNorm();
  if (!std::isfinite(out.rss)) return out;

  // Forward differences toward the box's interior, the n points in one batch. A column
  // whose run failed (or changed the residual's length) stays zero: no direction there.
  auto difference_jacobian = [&](const Eigen::VectorXd at,
                                 const Eigen::VectorXd r_at) -> std::optional<Eigen::MatrixXd> {
    if (budget_left() < n) return std::nullopt;
    std::vector<std::vector<double>> points;
    std::vector<double> steps;
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<double> u = clamped(at);
      const double h =
          u[static_cast<std::size_t>(i)] + o.difference_step <= 1.0 ? o.difference_step : -o.difference_step;
      u[static_cast<std::size_t>(i)] += h;
      points.push_back(u);
      steps.push_back(h);
    }
    const auto rs = evaluate(points);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(r_at.size(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& ri = rs[static_cast<std::size_t>(i)];
      if (ri && ri->size() == r_at.size()) J.col(i) = (*ri - r_at) / steps[static_cast<std::size_t>(i)];
    }
    // A difference point better than x becomes the iterate: J holds its secant exactly
    // (the column through it), so the model stays consistent and no run is wasted.
    if (const std::size_t best = best_below(rs, r_at.size(), out.rss); best < points.size()) {
      x = as_vector(points[best]);
      r = *rs[best];
      out.rss = r.squaredNorm();
      out.x = points[best];
    }
    return J;
  };

  Eigen::MatrixXd J;
  bool fresh = false;  // J from differences at x (not a Broyden model)
  if (o.initial_jacobian && o.initial_jacobian->rows() == r.size() && o.initial_jacobian->cols() == n) {
    J = *o.initial_jacobian;
  } else {
    const auto Jd = difference_jacobian(x, r);
    if (!Jd) return out;
    J = *Jd;
    fresh = true;
  }

  double lambda = o.initial_damping;
  while (budget_left() > 0) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    if (!(g.squaredNorm() > 0.0) || !A.allFinite()) break;
    // Marquardt's scaling, floored so that a parameter the records barely see still moves.
    Eigen::VectorXd scale = A.diagonal();
    const double floor = 1e-9 * std::max(scale.maxCoeff(), std::numeric_limits<double>::min());
    for (Eigen::Index i = 0; i < n; ++i) scale[i] = std::max(scale[i], floor);
    const int trials = std::min(std::max(o.trial_steps, 1), budget_left());
    std::vector<std::vector<double>> points;
    std::vector<double> lambdas;
    for (int t = 0; t < trials; ++t) {
      const double l = lambda * std::pow(30.0, t);  // spread: nearly equal steps would waste a run
      Eigen::MatrixXd M = A;
      M.diagonal() += l * scale;
      const Eigen::VectorXd d = M.ldlt().solve(-g);
      if (!d.allFinite()) continue;
      std::vector<double> u = clamped(x + d);
      if ((as_vector(u) - x).norm() < 1e-12) continue;  // pinned at a bound: nothing new
      if (std::find(points.begin(), points.end(), u) != points.end()) continue;
      points.push_back(std::move(u));
      lambdas.push_back(l);
    }
    if (points.empty()) break;
    const auto rs = evaluate(points);
    const std::size_t best = best_below(rs, r.size(), out.rss);
    if (best == points.size()) {
      // The model failed. Steps already shorter than the tolerance: x is the minimiser
      // as far as runs can tell. Otherwise a Broyden model is refreshed from
      // differences at x; a fresh one is damped harder (the step shortens toward
      // steepest descent).
      double longest = 0.0;
      for (const std::vector<double>& u : points) longest = std::max(longest, (as_vector(u) - x).norm());
      if (longest < o.step_tolerance) break;
      if (!fresh) {
        const auto Jd = difference_jacobian(x, r);
        if (!Jd) break;
        J = *Jd;
        fresh = true;
      } else {
        lambda = lambdas.back() * 10.0;
        if (lambda > 1e8) break;
      }
      continue;
    }
    const Eigen::VectorXd x_new = as_vector(points[best]);
    const Eigen::VectorXd dx = x_new - x, dr = *rs[best] - r;
    const double best_rss = rs[best]->squaredNorm(), decrease = (out.rss - best_rss) / out.rss;
    J += (dr - J * dx) * dx.transpose() / dx.squaredNorm();  // Broyden's rank-one update
    fresh = false;
    x = x_new;
    r = *rs[best];
    out.rss = best_rss;
    out.x = points[best];
    lambda = std::max(lambdas[best] / 10.0, 1e-8);
    if (dx.norm() < o.step_tolerance || decrease < o.rss_tolerance) break;
  }
  out.jacobian = J;
  return out;
}

}  // namespace cosim::app
