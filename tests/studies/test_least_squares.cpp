// The bounded Levenberg-Marquardt of the diagnosis's fits (src/studies/least_squares.hpp)
// on problems with known minimisers: a ring-down's frequency and decay, a minimiser
// outside the box, failed evaluations, a supplied Jacobian and the budget.
#include <gtest/gtest.h>

#include <cmath>

#include "src/studies/least_squares.hpp"

namespace cosim::app {
namespace {

// A damped ring x(t) = exp(-z t) cos(w t) on 200 samples; u in [0, 1]^2 maps to
// w = 20 + 20 u0 rad/s and z = 0.5 + 2 u1 1/s. The data are the ring at u_true.
struct Ring {
  std::vector<double> u_true;
  int calls = 0, points = 0;
  std::size_t largest_batch = 0;
  static Eigen::VectorXd series(const std::vector<double>& u) {
    const double w = 20.0 + 20.0 * u[0], z = 0.5 + 2.0 * u[1];
    Eigen::VectorXd x(200);
    for (int i = 0; i < 200; ++i) {
      const double t = 0.005 * i;
      x[i] = std::exp(-z * t) * std::cos(w * t);
    }
    return x;
  }
  BatchResiduals residuals() {
    return [this](const std::vector<std::vector<double>>& batch) {
      ++calls;
      points += static_cast<int>(batch.size());
      largest_batch = std::max(largest_batch, batch.size());
      std::vector<std::optional<Eigen::VectorXd>> out;
      const Eigen::VectorXd data = series(u_true);
      for (const auto& u : batch) out.emplace_back(series(u) - data);
      return out;
    };
  }
};

TEST(LeastSquares, RecoversARingDownsFrequencyAndDecayInFewBatches) {
  Ring ring{{0.55, 0.3}};
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  o.difference_step = 0.03;
  const LeastSquaresResult r = least_squares_in_unit_box(ring.residuals(), {0.45, 0.45}, o);
  EXPECT_NEAR(r.x[0], 0.55, 1e-4);
  EXPECT_NEAR(r.x[1], 0.3, 1e-3);
  EXPECT_LT(r.rss, 1e-6);
  // Each call is one batch: the start, the 2 difference columns, or 2 trial steps.
  EXPECT_LE(ring.largest_batch, 2u);
  EXPECT_EQ(r.evaluations, ring.points);
  EXPECT_LE(r.evaluations, o.max_evaluations);
  EXPECT_EQ(r.evaluated.size(), static_cast<std::size_t>(r.evaluations));
}

TEST(LeastSquares, StopsOnTheBoundWhenTheMinimiserLiesOutsideTheBox) {
  // The true decay lies past u1 = 1: the best point in the box is on that face.
  Ring ring{{0.5, 1.3}};
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  const LeastSquaresResult r = least_squares_in_unit_box(ring.residuals(), {0.5, 0.6}, o);
  EXPECT_DOUBLE_EQ(r.x[1], 1.0);
  EXPECT_NEAR(r.x[0], 0.5, 2e-3);
  for (const auto& [u, rss] : r.evaluated)
    for (double v : u) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
}

TEST(LeastSquares, ASuppliedJacobianSavesTheDifferenceRuns) {
  Ring from_differences{{0.55, 0.3}}, from_jacobian{{0.55, 0.3}};
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  const std::vector<double> x0{0.5, 0.35};
  const LeastSquaresResult a = least_squares_in_unit_box(from_differences.residuals(), x0, o);
  // The Jacobian at x0 by central differences, handed over: no difference batch.
  Eigen::MatrixXd J(200, 2);
  for (int i = 0; i < 2; ++i) {
    std::vector<double> up = x0, down = x0;
    up[i] += 1e-6;
    down[i] -= 1e-6;
    J.col(i) = (Ring::series(up) - Ring::series(down)) / 2e-6;
  }
  o.initial_jacobian = J;
  const LeastSquaresResult b = least_squares_in_unit_box(from_jacobian.residuals(), x0, o);
  EXPECT_NEAR(b.x[0], 0.55, 1e-4);
  EXPECT_NEAR(b.x[1], 0.3, 1e-3);
  // The difference runs' batch is skipped: the first batch after the start is the
  // trial steps, which no difference point of x0 is.
  ASSERT_GE(b.evaluated.size(), 2u);
  EXPECT_NE(b.evaluated[1].first, (std::vector<double>{0.5 + o.difference_step, 0.35}));
  EXPECT_EQ(a.evaluated[1].first, (std::vector<double>{0.5 + o.difference_step, 0.35}));
  EXPECT_LT(a.rss, 1e-4);
}

TEST(LeastSquares, AFailedEvaluationIsNeverTheAnswerAndTheBudgetHolds) {
  // Runs with u0 > 0.6 fail (a guard stopped them): the fit stays where runs succeed,
  // and a budget of 7 points is never exceeded.
  Ring ring{{0.55, 0.3}};
  BatchResiduals failing = [&](const std::vector<std::vector<double>>& batch) {
    auto out = ring.residuals()(batch);
    for (std::size_t i = 0; i < batch.size(); ++i)
      if (batch[i][0] > 0.6) out[i].reset();
    return out;
  };
  LeastSquaresOptions o;
  o.max_evaluations = 7;
  const LeastSquaresResult r = least_squares_in_unit_box(failing, {0.2, 0.8}, o);
  EXPECT_LE(r.evaluations, 7);
  EXPECT_LE(r.x[0], 0.6);
  EXPECT_TRUE(std::isfinite(r.rss));
  double best = INFINITY;
  for (const auto& [u, rss] : r.evaluated) best = std::min(best, rss);
  EXPECT_DOUBLE_EQ(r.rss, best);
  // A start whose own run fails gives no answer (+inf), not a guess.
  const LeastSquaresResult none = least_squares_in_unit_box(failing, {0.9, 0.5}, o);
  EXPECT_FALSE(std::isfinite(none.rss));
  EXPECT_EQ(none.evaluations, 1);
}

TEST(LeastSquares, SpendsNoRunsOnStepsBelowTheTolerance) {
  // The data carry a small misfit no parameter removes (a model-form error); from the
  // converged point a restart makes one difference batch and one trial batch, then stops.
  Ring ring{{0.55, 0.3}};
  BatchResiduals offset = [&](const std::vector<std::vector<double>>& batch) {
    auto out = ring.residuals()(batch);
    for (auto& r : out) r->array() += 1e-3;
    return out;
  };
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  const LeastSquaresResult first = least_squares_in_unit_box(offset, {0.45, 0.45}, o);
  EXPECT_LT(first.evaluations, 40);
  const LeastSquaresResult again = least_squares_in_unit_box(offset, first.x, o);
  EXPECT_LE(again.evaluations, 1 + 2 + 2);
  EXPECT_LE(again.rss, first.rss);
}

}  // namespace
}  // namespace cosim::app
