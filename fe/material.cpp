#include "fe/material.hpp"

#include <cmath>
#include <cstdio>

#include "fe/error.hpp"

namespace cosim::fe {

const char* to_string(MaterialModel model) {
  switch (model) {
    case MaterialModel::LinearElastic: return "linear-elastic";
    case MaterialModel::NeoHookean: return "neo-hookean";
    case MaterialModel::MooneyRivlin: return "mooney-rivlin";
  }
  return "?";
}

MaterialModel parse_material_model(const std::string& name) {
  for (MaterialModel m : {MaterialModel::LinearElastic, MaterialModel::NeoHookean, MaterialModel::MooneyRivlin})
    if (name == to_string(m)) return m;
  throw InvalidParameter("material.model",
                         "unknown model '" + name + "' (expected linear-elastic, neo-hookean or mooney-rivlin)");
}

void MaterialParameters::validate(const std::string& prefix) const {
  auto fmt = [](double v) { return std::to_string(v); };
  if (!std::isfinite(density) || !(density > 0.0))
    throw InvalidParameter(prefix + ".rho", "density must be > 0 kg/m^3, got " + fmt(density));
  validate_prony(prefix);
  if (model == MaterialModel::MooneyRivlin) {
    // C10 > 0, C01 >= 0: the energy is then polyconvex, so stable in every deformation
    // (Holzapfel 2000, sec. 6.5); a fit with C01 < 0 can lose stability at large strain.
    if (!std::isfinite(mooney_c10) || !(mooney_c10 > 0.0))
      throw InvalidParameter(prefix + ".C10", "must be > 0 Pa, got " + fmt(mooney_c10));
    if (!std::isfinite(mooney_c01) || !(mooney_c01 >= 0.0))
      throw InvalidParameter(prefix + ".C01", "must be >= 0 Pa (stable in every deformation), got " + fmt(mooney_c01));
    if (!std::isfinite(mooney_kappa) || !(mooney_kappa > 0.0))
      throw InvalidParameter(prefix + ".K", "the bulk modulus must be > 0 Pa, got " + fmt(mooney_kappa));
    return;
  }
  if (!std::isfinite(youngs_modulus) || !(youngs_modulus > 0.0))
    throw InvalidParameter(prefix + ".E", "Young's modulus must be > 0 Pa, got " + fmt(youngs_modulus));
  if (!std::isfinite(poisson_ratio) || !(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw InvalidParameter(prefix + ".nu", "Poisson's ratio must satisfy -1 < nu < 0.5, got " + fmt(poisson_ratio));
  // In range, E, nu and rho can still give a Lame constant or a dilatational wave
  // speed c = sqrt((lambda + 2 mu) / rho) outside double precision (E = 1e308 with
  // nu = 0.49: lambda = E nu / ((1 + nu)(1 - 2 nu)) = 1.6e309 = inf; rho = 1e-300:
  // c = inf), which the kernels would meet as a non-finite force.
  const double lambda = youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  const double mu = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  const double c = std::sqrt((lambda + 2.0 * mu) / density);
  if (!std::isfinite(lambda) || !std::isnormal(c)) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "E = %g Pa, nu = %g and rho = %g kg/m^3 give lambda = %g Pa and a wave speed of %g m/s, outside "
                  "double precision; use values nearer 1 in SI units",
                  youngs_modulus, poisson_ratio, density, lambda, c);
    throw InvalidParameter(prefix + ".E", text);
  }
}

void MaterialParameters::validate_prony(const std::string& prefix) const {
  if (prony.empty()) return;
  if (model == MaterialModel::LinearElastic)
    throw InvalidParameter(prefix + ".prony", "a Prony series needs a hyperelastic law (neo-hookean or mooney-rivlin)");
  if (prony.size() > static_cast<std::size_t>(kMaxPronyTerms))
    throw InvalidParameter(prefix + ".prony",
                           "at most " + std::to_string(kMaxPronyTerms) + " terms, got " + std::to_string(prony.size()));
  double sum = 0.0;
  for (std::size_t i = 0; i < prony.size(); ++i) {
    const std::string key = prefix + ".prony[" + std::to_string(i) + "]";
    if (!std::isfinite(prony[i].g) || !(prony[i].g >= 0.0))
      throw InvalidParameter(key + ".g", "must be >= 0 (0: the term is off), got " + std::to_string(prony[i].g));
    if (!std::isfinite(prony[i].tau) || !(prony[i].tau > 0.0))
      throw InvalidParameter(key + ".tau_s", "must be > 0 s, got " + std::to_string(prony[i].tau));
    sum += prony[i].g;
  }
  // sum g < 1 keeps a positive long-term modulus (1 - sum g) E.
  if (!(sum < 1.0))
    throw InvalidParameter(prefix + ".prony",
                           "the relative moduli must sum to < 1 (the long-term modulus is (1 - sum g) "
                           "times the instantaneous one), got " +
                               std::to_string(sum));
}

}  // namespace cosim::fe
