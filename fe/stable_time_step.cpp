#include "fe/stable_time_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "fe/error.hpp"
#include "fe/geometry.hpp"

namespace cosim::fe {

const char* to_string(StableStepElement element) {
  switch (element) {
    case StableStepElement::Beam: return "beam";
    case StableStepElement::ShellQuad: return "shell-quad";
    case StableStepElement::ShellTri: return "shell-tri";
    case StableStepElement::SolidHex: return "solid-hex";
    case StableStepElement::SolidTet: return "solid-tet";
  }
  return "unknown";
}

StableStepElement parse_stable_step_element(const char* name) {
  for (auto e : {StableStepElement::Beam, StableStepElement::ShellQuad, StableStepElement::ShellTri,
                 StableStepElement::SolidHex, StableStepElement::SolidTet})
    if (std::strcmp(name, to_string(e)) == 0) return e;
  throw InvalidParameter("--element", std::string("unknown element '") + name +
                                          "' (expected beam, shell-quad, shell-tri, solid-hex, solid-tet)");
}

double bar_wave_speed(double youngs_modulus, double density) { return std::sqrt(youngs_modulus / density); }

double plate_wave_speed(double youngs_modulus, double density, double poisson) {
  return bar_wave_speed(youngs_modulus, density) / std::sqrt(1.0 - poisson * poisson);
}

double dilatational_wave_speed(double youngs_modulus, double density, double poisson) {
  return std::sqrt(youngs_modulus * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson) * density));
}

double wave_speed(StableStepElement element, double youngs_modulus, double density, double poisson) {
  switch (element) {
    case StableStepElement::Beam: return bar_wave_speed(youngs_modulus, density);
    case StableStepElement::ShellQuad:
    case StableStepElement::ShellTri: return plate_wave_speed(youngs_modulus, density, poisson);
    case StableStepElement::SolidHex:
    case StableStepElement::SolidTet: return dilatational_wave_speed(youngs_modulus, density, poisson);
  }
  return 0.0;
}

double beam_characteristic_length(const double p[2][3]) {
  double d[3];
  sub3(p[1], p[0], d);
  return norm3(d);
}

namespace {
double longest_side(const double (*p)[3], int n) {
  double longest = 0.0;
  for (int i = 0; i < n; ++i) {
    double d[3];
    sub3(p[(i + 1) % n], p[i], d);
    longest = std::max(longest, norm3(d));
  }
  return longest;
}
}  // namespace

double shell_quad_characteristic_length(const double p[4][3]) {
  return quad_area(p[0], p[1], p[2], p[3]) / longest_side(p, 4);
}

double shell_tri_characteristic_length(const double p[3][3]) {
  return triangle_area(p[0], p[1], p[2]) / (longest_side(p, 3) / 2.0);
}

double hex_characteristic_length(const double p[8][3]) { return hex8_volume(p) / hex8_max_face_area(p); }

double tet_characteristic_length(const double p[4][3]) { return 3.0 * tet4_volume(p) / tet4_max_face_area(p); }

double bulk_viscosity_speed(double characteristic_length, double wave_speed, double volumetric_strain_rate,
                            const BulkViscosity& bulk) {
  if (volumetric_strain_rate >= 0.0) return 0.0;
  return bulk.linear * wave_speed + bulk.quadratic * characteristic_length * std::abs(volumetric_strain_rate);
}

ElementStableStep reference_element_stable_step(StableStepElement element, double a, double b, double c,
                                                double youngs_modulus, double density, double poisson) {
  ElementStableStep out{};
  out.wave_speed = wave_speed(element, youngs_modulus, density, poisson);
  switch (element) {
    case StableStepElement::Beam: {
      const double p[2][3] = {{0, 0, 0}, {a, 0, 0}};
      out.characteristic_length = beam_characteristic_length(p);
      break;
    }
    case StableStepElement::ShellQuad: {
      const double p[4][3] = {{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}};
      out.characteristic_length = shell_quad_characteristic_length(p);
      break;
    }
    case StableStepElement::ShellTri: {
      const double p[3][3] = {{0, 0, 0}, {a, 0, 0}, {0, b, 0}};
      out.characteristic_length = shell_tri_characteristic_length(p);
      break;
    }
    case StableStepElement::SolidHex: {
      const double p[8][3] = {{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}, {0, 0, c}, {a, 0, c}, {a, b, c}, {0, b, c}};
      out.characteristic_length = hex_characteristic_length(p);
      break;
    }
    case StableStepElement::SolidTet: {
      const double p[4][3] = {{0, 0, 0}, {a, 0, 0}, {0, b, 0}, {0, 0, c}};
      out.characteristic_length = tet_characteristic_length(p);
      break;
    }
  }
  out.critical_step = out.characteristic_length / out.wave_speed;
  return out;
}

}  // namespace cosim::fe
