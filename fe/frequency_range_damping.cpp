#include "fe/frequency_range_damping.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fe/error.hpp"

namespace cosim::fe {

void FrequencyRangeDamping::validate(const std::string& prefix) const {
  if (!std::isfinite(zeta) || zeta < 0.0 || zeta > 0.25)
    throw InvalidParameter(prefix + ".zeta", "the damping ratio must be in [0, 0.25], got " + std::to_string(zeta));
  if (!enabled()) return;
  if (!std::isfinite(f_low_hz) || !(f_low_hz > 0.0))
    throw InvalidParameter(prefix + ".f_low_hz", "must be > 0 Hz, got " + std::to_string(f_low_hz));
  if (!std::isfinite(f_high_hz) || !(f_high_hz > f_low_hz))
    throw InvalidParameter(prefix + ".f_high_hz", "must be above f_low_hz (" + std::to_string(f_low_hz) + " Hz), got " +
                                                      std::to_string(f_high_hz));
  if (f_high_hz > 1000.0 * f_low_hz)
    throw InvalidParameter(prefix + ".f_high_hz",
                           "the band may span at most 1000:1, got " + std::to_string(f_high_hz / f_low_hz) + ":1");
}

double series_storage_modulus(const std::vector<PronyTerm>& terms, double omega) {
  double s = 1.0;
  for (const PronyTerm& t : terms) s -= t.g / (1.0 + omega * omega * t.tau * t.tau);
  return s;
}

double series_loss_modulus(const std::vector<PronyTerm>& terms, double omega) {
  double l = 0.0;
  for (const PronyTerm& t : terms) l += t.g * omega * t.tau / (1.0 + omega * omega * t.tau * t.tau);
  return l;
}

namespace {

// min |A x - b| subject to x >= 0: Lawson & Hanson's active-set algorithm (NNLS,
// "Solving Least Squares Problems", 1974, ch. 23). Small dense problems only.
Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tolerance = 1e-12 * A.norm() * std::max(1.0, b.norm());
  for (int outer = 0; outer < 3 * n; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w[j] > tolerance && (best < 0 || w[j] > w[best])) best = j;
    if (best < 0) break;
    passive[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 3 * n; ++inner) {
      std::vector<Eigen::Index> set;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)]) set.push_back(j);
      Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(set.size()));
      for (std::size_t k = 0; k < set.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(set[k]);
      const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
      bool feasible = true;
      for (Eigen::Index k = 0; k < zp.size(); ++k) feasible = feasible && zp[k] > 0.0;
      if (feasible) {
        x.setZero();
        for (std::size_t k = 0; k < set.size(); ++k) x[set[k]] = zp[static_cast<Eigen::Index>(k)];
        break;
      }
      // Step from x towards z as far as feasibility allows; drop the variables that hit 0.
      double step = 1.0;
      for (std::size_t k = 0; k < set.size(); ++k) {
        const double z = zp[static_cast<Eigen::Index>(k)], xk = x[set[k]];
        if (z <= 0.0) step = std::min(step, xk / (xk - z));
      }
      for (std::size_t k = 0; k < set.size(); ++k) {
        const Eigen::Index j = set[k];
        x[j] += step * (zp[static_cast<Eigen::Index>(k)] - x[j]);
        if (x[j] <= 1e-15) {
          x[j] = 0.0;
          passive[static_cast<std::size_t>(j)] = false;
        }
      }
    }
  }
  return x;
}

}  // namespace

FrequencyRangeSeries frequency_range_series(const FrequencyRangeDamping& damping, int max_terms,
                                            const std::string& prefix) {
  damping.validate(prefix);
  FrequencyRangeSeries out;
  if (!damping.enabled()) return out;
  const double two_pi = 2.0 * std::numbers::pi;
  const double w_low = two_pi * damping.f_low_hz, w_high = two_pi * damping.f_high_hz;
  // Relaxation times 1 / w from half a decade above the band to half a decade below it,
  // two per decade (a term's loss peak is about a decade wide, so the ripple between
  // neighbours stays small).
  const double tau_min = 1.0 / (w_high * std::sqrt(10.0)), tau_max = std::sqrt(10.0) / w_low;
  const double decades = std::log10(tau_max / tau_min);
  const int n = static_cast<int>(std::ceil(2.0 * decades)) + 1;
  if (n > max_terms)
    throw InvalidParameter(prefix + ".f_high_hz", "a " + std::to_string(damping.f_high_hz / damping.f_low_hz) +
                                                      ":1 band needs " + std::to_string(n) + " relaxation terms, " +
                                                      std::to_string(max_terms) +
                                                      " are left beside the material's own series; narrow the band");
  std::vector<double> tau(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    tau[static_cast<std::size_t>(k)] = tau_min * std::pow(tau_max / tau_min, k / double(n - 1));

  const int samples = 48;
  const double target = 2.0 * damping.zeta;
  Eigen::MatrixXd A(samples, n);
  Eigen::VectorXd b = Eigen::VectorXd::Constant(samples, target);
  std::vector<double> omega(samples);
  for (int i = 0; i < samples; ++i) {
    const double w = w_low * std::pow(w_high / w_low, i / double(samples - 1));
    omega[static_cast<std::size_t>(i)] = w;
    for (int k = 0; k < n; ++k) {
      const double wt = w * tau[static_cast<std::size_t>(k)];
      A(i, k) = (wt + target) / (1.0 + wt * wt);
    }
  }
  const Eigen::VectorXd g = non_negative_least_squares(A, b);
  double g_sum = 0.0;
  for (int k = 0; k < n; ++k)
    if (g[k] > 0.0) {
      out.terms.push_back(PronyTerm{g[k], tau[static_cast<std::size_t>(k)], true});
      g_sum += g[k];
    }
  if (!(g_sum < 0.95))
    throw InvalidParameter(prefix + ".zeta", "zeta " + std::to_string(damping.zeta) + " over a " +
                                                 std::to_string(damping.f_high_hz / damping.f_low_hz) +
                                                 ":1 band needs relaxing moduli summing to " + std::to_string(g_sum) +
                                                 " (>= 0.95); lower zeta or narrow the band");
  out.modulus_scale = 1.0 / series_storage_modulus(out.terms, std::sqrt(w_low * w_high));
  for (double w : omega) {
    const double zeta = 0.5 * series_loss_modulus(out.terms, w) / series_storage_modulus(out.terms, w);
    out.largest_zeta_error = std::max(out.largest_zeta_error, std::abs(zeta / damping.zeta - 1.0));
  }
  return out;
}

}  // namespace cosim::fe
