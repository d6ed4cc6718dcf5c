#include "fe/material.hpp"

#include <cmath>

#include "fe/error.hpp"

namespace cosim::fe {

const char* to_string(MaterialModel model) {
  return model == MaterialModel::LinearElastic ? "linear-elastic" : "neo-hookean";
}

MaterialModel parse_material_model(const std::string& name) {
  if (name == "linear-elastic") return MaterialModel::LinearElastic;
  if (name == "neo-hookean") return MaterialModel::NeoHookean;
  throw InvalidParameter("material.model", "unknown model '" + name + "' (expected linear-elastic or neo-hookean)");
}

void MaterialParameters::validate(const std::string& prefix) const {
  auto fmt = [](double v) { return std::to_string(v); };
  if (!std::isfinite(youngs_modulus) || !(youngs_modulus > 0.0))
    throw InvalidParameter(prefix + ".E", "Young's modulus must be > 0 Pa, got " + fmt(youngs_modulus));
  if (!std::isfinite(poisson_ratio) || !(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw InvalidParameter(prefix + ".nu", "Poisson's ratio must satisfy -1 < nu < 0.5, got " + fmt(poisson_ratio));
  if (!std::isfinite(density) || !(density > 0.0))
    throw InvalidParameter(prefix + ".rho", "density must be > 0 kg/m^3, got " + fmt(density));
}

}  // namespace cosim::fe
