#pragma once
// Non-ideal drives of commanded rigid motions. A motion profile (motion_profile.hpp)
// is the command w_c(t) (a rate: rad/s for a rotation, m/s for a translation); the
// drive turns it into the actual motion q(t), w(t) = q'(t) of the body's coordinate
// (the angle about the axis, or the travel along the direction):
//   Ideal    q = integral of w_c: the profile itself (the drive is not used).
//   Lag      tau w' = w_c - w: a motor with its speed controller as one first-order
//            lag (time constant tau). A velocity source: the load does not slow it.
//   PiTorque I w' = T_m + T_load,  T_m = clamp(kp e + ki z, -T_max, T_max),
//            e = w_c - w, z' = e: a PI speed controller on a torque-limited motor
//            driving the inertia I (drum plus motor), loaded two-way by T_load, the
//            moment about the axis of what the coupling puts on the body (contacts,
//            attached FE nodes). Anti-windup by conditional integration (clamping):
//            z is frozen while the motor is saturated and e would drive it further
//            into saturation (Astrom & Hagglund, "Advanced PID Control", ISA 2006,
//            sec. 3.5 "Integrator windup", conditional integration).
// For a translation read force for torque and mass for inertia.
//
// Time integration, one step [t_n, t_n + dt] at a time (advance()):
//   Lag: the exact solution for the command's mean rate over the step
//     w_m = (Q_c(t_n + dt) - Q_c(t_n)) / dt (Q_c the profile's integral):
//       w(t_n + s) = w_m + (w_n - w_m) exp(-s / tau)
//       q(t_n + s) = q_n + w_m s + (w_n - w_m) tau (1 - exp(-s / tau))
//     (exact for a command constant over each step, e.g. a step command that switches
//     on a step boundary; second order in dt otherwise); unconditionally stable.
//   PiTorque: semi-implicit (symplectic) Euler like the dynamic bodies' Bullet step,
//     the torques evaluated at the step start:
//       w_{n+1} = w_n + dt (T_m(e_n, z_n) + T_load,n) / I,  q(t_n + s) = q_n + s w_{n+1}
//       z_{n+1} = z_n + dt e_n (unless frozen, see above),  e_n = w_c(t_n) - w_n
//     First order in dt. A constant net torque gives w exactly and q with the error
//     a t dt / 2 (a = net torque / I). Linear stability (Euler on the PI loop):
//     kp dt / I < 2 and ki dt^2 / I small; the coupled stability condition against
//     the FE roots is the caller's (coupling/cosimulation.hpp).
// Within the step the motion is known at any time (pose queries at t_n + dt, or at
// t_n + dt / 2, before the world's clock reaches them). Evaluation and advance()
// allocate nothing.
#include <limits>

#include "rigid/motion_profile.hpp"

namespace cosim::state {
class StateArchive;
}

namespace cosim::rigid {

enum class DriveModel { Ideal, Lag, PiTorque };
const char* to_string(DriveModel model);

// Plain-data description (what a scene file holds).
struct DriveSpec {
  DriveModel model = DriveModel::Ideal;
  double time_constant = 0.0;  // tau (s), > 0 for Lag
  double inertia = 0.0;        // I (kg m^2, or kg for a translation), > 0 for PiTorque
  double kp = 0.0;             // proportional gain (N m s/rad or N s/m), >= 0
  double ki = 0.0;             // integral gain (N m/rad or N/m), >= 0
  double effort_limit = std::numeric_limits<double>::infinity();  // T_max (N m or N), > 0
};

class Drive {
 public:
  // An ideal drive (the profile itself).
  Drive() = default;
  // Validates the spec; throws InvalidParameter naming "time_constant", "inertia",
  // "kp", "ki" or "effort_limit".
  explicit Drive(const DriveSpec& spec);

  const DriveSpec& spec() const { return spec_; }
  bool ideal() const { return spec_.model == DriveModel::Ideal; }

  // Starts on the command: position the command's integral at t, rate its value
  // (at t = 0 its initial value, the rate before any level: a step at 0 is a step
  // response from it). The body is added at t.
  void start(const MotionProfile& command, double t);
  // Advances from the world time `t` (the step start) by `dt` with the command
  // profile and the load (torque or force on the body along the drive's axis, at t).
  // An ideal drive ignores it.
  void advance(const MotionProfile& command, double t, double dt, double load);

  // Actual position (rad or m) and rate (rad/s or m/s) at t: the profile's for an
  // ideal drive; otherwise within the last step advanced to, t >= its start (later
  // times extrapolate the last step's law).
  double position_at(const MotionProfile& command, double t) const;
  double rate_at(const MotionProfile& command, double t) const;

  // The last step's motor effort T_m and load (N m or N; 0 for ideal and Lag drives'
  // motor, whose effort is not modelled) and the controller's integral z (rad or m).
  double motor_effort() const { return motor_effort_; }
  double load() const { return load_; }
  double integral() const { return integral_; }

  // Checkpoint state (state/state_archive.hpp): the step start, position and rate
  // there, the step's rate law and the controller; nothing for an ideal drive.
  void visit_state(state::StateArchive& archive);

 private:
  DriveSpec spec_;
  double start_time_ = 0.0;      // t_n
  double start_position_ = 0.0;  // q_n
  double start_rate_ = 0.0;      // w_n (Lag: the rate at t_n)
  double step_rate_ = 0.0;       // Lag: w_m; PiTorque: w_{n+1}
  double integral_ = 0.0;        // z
  double motor_effort_ = 0.0, load_ = 0.0;
};

}  // namespace cosim::rigid
