#include "rigid/drive.hpp"

#include <algorithm>
#include <cmath>

#include "rigid/error.hpp"
#include "state/state_archive.hpp"

namespace cosim::rigid {

const char* to_string(DriveModel model) {
  switch (model) {
    case DriveModel::Ideal: return "ideal";
    case DriveModel::Lag: return "lag";
    case DriveModel::PiTorque: return "pi_torque";
  }
  return "unknown";
}

Drive::Drive(const DriveSpec& spec) : spec_(spec) {
  auto finite_non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (spec_.model == DriveModel::Lag && !(std::isfinite(spec_.time_constant) && spec_.time_constant > 0.0))
    throw InvalidParameter("time_constant", "a lag drive needs a finite time constant > 0 s");
  if (spec_.model == DriveModel::PiTorque) {
    if (!(std::isfinite(spec_.inertia) && spec_.inertia > 0.0))
      throw InvalidParameter("inertia", "a pi_torque drive needs a finite inertia > 0");
    if (!finite_non_negative(spec_.kp)) throw InvalidParameter("kp", "must be finite and >= 0");
    if (!finite_non_negative(spec_.ki)) throw InvalidParameter("ki", "must be finite and >= 0");
    if (!(spec_.kp > 0.0 || spec_.ki > 0.0))
      throw InvalidParameter("kp", "a pi_torque drive needs kp > 0 or ki > 0 (no gain: the motor never acts)");
    if (!(spec_.effort_limit > 0.0)) throw InvalidParameter("effort_limit", "must be > 0 (infinite: no limit)");
  }
}

void Drive::start(const MotionProfile& command, double t) {
  start_time_ = t;
  start_position_ = command.integral(t);
  // The rate just before t: at t = 0 the command's initial value (a step at 0 starts
  // the drive from it, not on the step).
  start_rate_ = step_rate_ = t > 0.0 ? command.value(t) : command.initial_value();
  integral_ = motor_effort_ = load_ = 0.0;
}

void Drive::advance(const MotionProfile& command, double t, double dt, double load) {
  if (ideal()) return;
  if (!(dt > 0.0 && std::isfinite(dt))) throw InvalidParameter("dt", "drive step must be > 0 s");
  // Close the step ending at t: its law gives the state there.
  start_position_ = position_at(command, t);
  start_rate_ = rate_at(command, t);
  start_time_ = t;
  load_ = load;
  if (spec_.model == DriveModel::Lag) {
    step_rate_ = (command.integral(t + dt) - command.integral(t)) / dt;  // mean command rate w_m
    motor_effort_ = 0.0;
    return;
  }
  // PiTorque, semi-implicit Euler (drive.hpp).
  const double e = command.value(t) - start_rate_;
  const double u = spec_.kp * e + spec_.ki * integral_;
  const double limit = spec_.effort_limit;
  const double effort = std::clamp(u, -limit, limit);
  // Conditional integration: freeze z while saturated and e pushes further out.
  const bool saturated_further = (u > limit && e > 0.0) || (u < -limit && e < 0.0);
  if (!saturated_further) integral_ += dt * e;
  motor_effort_ = effort;
  step_rate_ = start_rate_ + dt * (effort + load) / spec_.inertia;
}

double Drive::position_at(const MotionProfile& command, double t) const {
  if (ideal()) return command.integral(t);
  const double s = t - start_time_;
  if (spec_.model == DriveModel::Lag) {
    const double tau = spec_.time_constant;
    // tau (1 - exp(-s / tau)) = -tau expm1(-s / tau): no cancellation for s << tau.
    return start_position_ + step_rate_ * s - (start_rate_ - step_rate_) * tau * std::expm1(-s / tau);
  }
  return start_position_ + s * step_rate_;
}

double Drive::rate_at(const MotionProfile& command, double t) const {
  if (ideal()) return command.value(t);
  if (spec_.model == DriveModel::Lag) {
    const double s = t - start_time_;
    return step_rate_ + (start_rate_ - step_rate_) * std::exp(-s / spec_.time_constant);
  }
  return step_rate_;
}

void Drive::visit_state(state::StateArchive& a) {
  if (ideal()) return;
  a.value("drive_start_time", start_time_);
  a.value("drive_start_position", start_position_);
  a.value("drive_start_rate", start_rate_);
  a.value("drive_step_rate", step_rate_);
  a.value("drive_integral", integral_);
  a.value("drive_motor_effort", motor_effort_);
  a.value("drive_load", load_);
}

}  // namespace cosim::rigid
