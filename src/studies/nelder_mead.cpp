#include "src/studies/nelder_mead.hpp"

#include <algorithm>
#include <cmath>

namespace cosim::app {

std::vector<double> minimize_in_unit_box(const std::function<double(const std::vector<double>&)>& f,
                                         std::vector<double> x0, const std::function<bool()>& keep_going,
                                         int max_iterations) {
  const std::size_t n = x0.size();
  for (double& v : x0) v = std::clamp(v, 0.0, 1.0);
  std::vector<std::vector<double>> simplex{x0};
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> x = x0;
    x[i] += x[i] + 0.08 <= 1.0 ? 0.08 : -0.08;
    simplex.push_back(x);
  }
  std::vector<double> fx;
  for (const auto& x : simplex) fx.push_back(f(x));
  auto clamp_unit = [](std::vector<double> x) {
    for (double& v : x) v = std::clamp(v, 0.0, 1.0);
    return x;
  };
  for (int iteration = 0; keep_going() && iteration < max_iterations; ++iteration) {
    std::vector<std::size_t> order(n + 1);
    for (std::size_t i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return fx[a] < fx[c]; });
    std::vector<std::vector<double>> ps;
    std::vector<double> fs;
    for (std::size_t i : order) {
      ps.push_back(simplex[i]);
      fs.push_back(fx[i]);
    }
    simplex = ps;
    fx = fs;
    double size = 0.0;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 0; j < n; ++j) size = std::max(size, std::abs(simplex[i][j] - simplex[0][j]));
    if (size < 2e-3 && fx[n] - fx[0] <= 1e-4 * fx[0]) break;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) centroid[j] += simplex[i][j] / static_cast<double>(n);
    auto along = [&](double t) {
      std::vector<double> x(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = centroid[j] + t * (simplex[n][j] - centroid[j]);
      return clamp_unit(x);
    };
    const std::vector<double> xr = along(-1.0);
    const double fr = f(xr);
    if (fr < fx[0]) {
      const std::vector<double> xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr) {
        simplex[n] = xe;
        fx[n] = fe;
      } else {
        simplex[n] = xr;
        fx[n] = fr;
      }
    } else if (fr < fx[n - 1]) {
      simplex[n] = xr;
      fx[n] = fr;
    } else {
      const std::vector<double> xc = fr < fx[n] ? along(-0.5) : along(0.5);
      const double fc = f(xc);
      if (fc < std::min(fr, fx[n])) {
        simplex[n] = xc;
        fx[n] = fc;
      } else {
        for (std::size_t i = 1; i <= n; ++i) {
          for (std::size_t j = 0; j < n; ++j) simplex[i][j] = simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j]);
          fx[i] = f(simplex[i]);
        }
      }
    }
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(fx.begin(), fx.end()) - fx.begin());
  return simplex[best];
}

}  // namespace cosim::app
