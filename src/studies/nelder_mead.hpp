#pragma once
// Nelder-Mead on the unit box (Nelder & Mead 1965; coefficients 1, 2, 1/2, 1/2 as in
// Lagarias et al. 1998), trial points clamped into [0, 1]^n: the derivative-free
// search of the studies' fits, each evaluation a full explicit run. The first simplex
// is x0 and x0 + 0.08 e_i (or - 0.08 at the upper bound). Stops when the simplex is
// smaller than 2e-3 and its values agree within 1e-4 relative, when `keep_going()`
// turns false (an evaluation budget), or after `max_iterations` (a simplex collapsed
// onto a bound, whose clamped points are all cached by the caller, costs no runs).
#include <functional>
#include <vector>

namespace cosim::app {

// The best point found. `f` may return +infinity for a failed evaluation.
std::vector<double> minimize_in_unit_box(const std::function<double(const std::vector<double>&)>& f,
                                         std::vector<double> x0, const std::function<bool()>& keep_going,
                                         int max_iterations);

}  // namespace cosim::app
