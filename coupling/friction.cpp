#include "coupling/friction.hpp"

#include <cmath>

namespace cosim::coupling {

namespace {

void require(bool ok, const std::string& parameter, const std::string& reason) {
  if (!ok) throw InvalidContactParameter(parameter, reason);
}

// A trial force below this (N) has no direction to return along.
constexpr double kTiny = 1e-300;

}  // namespace

const char* to_string(FrictionConvention convention) {
  return convention == FrictionConvention::LsDyna ? "lsdyna" : "stick_slip";
}

FrictionConvention parse_friction_convention(const std::string& name, const std::string& parameter) {
  if (name == "stick_slip") return FrictionConvention::StickSlip;
  if (name == "lsdyna") return FrictionConvention::LsDyna;
  throw InvalidContactParameter(parameter,
                                "unknown friction convention '" + name + "' (expected stick_slip or lsdyna)");
}

void FrictionLaw::validate(const std::string& prefix) const {
  require(std::isfinite(static_coefficient) && static_coefficient >= 0.0, prefix + ".static_coefficient",
          "must be >= 0");
  require(std::isfinite(dynamic_coefficient) && dynamic_coefficient >= 0.0, prefix + ".dynamic_coefficient",
          "must be >= 0");
  require(dynamic_coefficient <= static_coefficient, prefix + ".dynamic_coefficient",
          "must not exceed the static coefficient (" + std::to_string(static_coefficient) + ")");
  require(std::isfinite(decay) && decay >= 0.0, prefix + ".decay", "must be >= 0 s/m");
  require(std::isfinite(stick_speed) && stick_speed >= 0.0, prefix + ".stick_speed", "must be >= 0 m/s");
}

// LS-DYNA *CONTACT: mu = FD + (FS - FD) exp(-DC |v_rel|); DC = 0 means FS there, mu_d
// in the two-state convention (FrictionConvention).
double FrictionLaw::slip_coefficient(double slip_speed) const {
  if (decay <= 0.0) return convention == FrictionConvention::LsDyna ? static_coefficient : dynamic_coefficient;
  return dynamic_coefficient + (static_coefficient - dynamic_coefficient) * std::exp(-decay * slip_speed);
}

Vec3 rotate_into_plane(const Vec3& force, const Vec3& normal) {
  const double magnitude = force.norm();
  if (magnitude <= 0.0) return Vec3::Zero();
  const Vec3 in_plane = force - force.dot(normal) * normal;
  const double m = in_plane.norm();
  if (m <= 1e-12 * magnitude) return Vec3::Zero();  // old force along the new normal
  return in_plane * (magnitude / m);
}

Vec3 rotate_about_normal(const Vec3& force, const Vec3& normal, double angle) {
  if (angle == 0.0) return force;
  return std::cos(angle) * force + std::sin(angle) * normal.cross(force);
}

FrictionResult coulomb_friction_update(const FrictionLaw& law, const TangentialState& old_state, double normal_force,
                                       const Vec3& tangential_velocity, double k_t, double dt) {
  FrictionResult out;
  const Vec3 trial = old_state.force - k_t * dt * tangential_velocity;
  const double trial_norm = trial.norm();
  const double slip_speed = tangential_velocity.norm();
  const double static_limit = law.static_coefficient * normal_force;
  // Karnopp's stick band (friction.hpp): slower than stick_speed the contact is at
  // rest and its friction is the static one, sliding included.
  const bool in_band = law.convention == FrictionConvention::StickSlip && slip_speed <= law.stick_speed;
  const double slip_limit = in_band ? static_limit : law.slip_coefficient(slip_speed) * normal_force;
  double limit = slip_limit;
  if (law.convention == FrictionConvention::StickSlip) {
    const bool reversed = tangential_velocity.dot(old_state.force) > 0.0;
    const bool at_rest = in_band || k_t * slip_speed * dt <= static_limit - slip_limit;
    limit = !old_state.slipping || reversed || at_rest ? static_limit : slip_limit;
  }
  if (trial_norm <= limit) {
    out.state.force = trial;
    out.state.slipping = false;
    return out;
  }
  // Radial return onto the slip cone. Dissipated: the work of the relative motion on
  // the stick spring (trapezoidal mean force) less the change of its stored energy.
  out.state.slipping = true;
  out.state.force = trial_norm > kTiny ? Vec3(trial * (slip_limit / trial_norm)) : Vec3(Vec3::Zero());
  const Vec3& f0 = old_state.force;
  const Vec3& f1 = out.state.force;
  out.dissipated = (f0.squaredNorm() - f1.squaredNorm()) / (2.0 * k_t) - 0.5 * dt * tangential_velocity.dot(f0 + f1);
  out.dissipated = std::max(0.0, out.dissipated);  // >= 0 up to round-off (header)
  return out;
}

}  // namespace cosim::coupling
