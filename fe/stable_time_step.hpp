#pragma once
// Critical time step of explicit central differences per element type, the paper's
// Table 1 (after Hallquist, LS-DYNA Theory Manual, sec. 19): dt_c = Le / c for beams
// and shells, dt_c = Le / (Q + sqrt(Q^2 + c^2)) for solids with bulk viscosity Q.
// Units: m, s, Pa, kg/m^3.
#include <cmath>

namespace cosim::fe {

enum class StableStepElement { Beam, ShellQuad, ShellTri, SolidHex, SolidTet };
const char* to_string(StableStepElement element);
// Parses beam, shell-quad, shell-tri, solid-hex, solid-tet; throws InvalidParameter.
StableStepElement parse_stable_step_element(const char* name);

// Wave speeds of Table 1.
double bar_wave_speed(double youngs_modulus, double density);                    // c_b = sqrt(E/rho)
double plate_wave_speed(double youngs_modulus, double density, double poisson);  // c_b / sqrt(1 - nu^2)
double dilatational_wave_speed(double youngs_modulus, double density, double poisson);
// sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho))
double wave_speed(StableStepElement element, double youngs_modulus, double density, double poisson);

// Characteristic lengths Le of Table 1 from node coordinates p[n][3].
double beam_characteristic_length(const double p[2][3]);        // element length
double shell_quad_characteristic_length(const double p[4][3]);  // A / max side
double shell_tri_characteristic_length(const double p[3][3]);   // A / (max side / 2) = 2 A / max side
double hex_characteristic_length(const double p[8][3]);         // V / largest face area
double tet_characteristic_length(const double p[4][3]);         // minimum altitude = 3 V / largest face

// Bulk viscosity coefficients (LS-DYNA *CONTROL_BULK_VISCOSITY defaults).
struct BulkViscosity {
  double quadratic = 1.5;  // C0 (Q1 in LS-DYNA)
  double linear = 0.06;    // C1 (Q2 in LS-DYNA)
};

// Q of Table 1: C1 c + C0 Le |tr(D)| in compression (tr D < 0), else 0 (1/s * m = m/s).
double bulk_viscosity_speed(double characteristic_length, double wave_speed, double volumetric_strain_rate,
                            const BulkViscosity& bulk);

// dt_c = Le / (Q + sqrt(Q^2 + c^2)); with Q = 0 this is Le / c.
inline double solid_critical_time_step(double characteristic_length, double wave_speed, double q) {
  return characteristic_length / (q + std::sqrt(q * q + wave_speed * wave_speed));
}

// Stable step of one element of the given type at rest (tr D = 0).
struct ElementStableStep {
  double characteristic_length;  // Le (m)
  double wave_speed;             // c (m/s)
  double critical_step;          // dt_c (s)
};
// Reference geometries of the `cosim timestep` command: beam of length a;
// shell-quad a x b rectangle; shell-tri right triangle with legs a, b;
// solid-hex a x b x c box; solid-tet the corner tet with legs a, b, c.
ElementStableStep reference_element_stable_step(StableStepElement element, double a, double b, double c,
                                                double youngs_modulus, double density, double poisson);

}  // namespace cosim::fe
