#pragma once
// Scalar motion profiles for commanded rigid motions (conveyor/pallet speed, drum
// angular rate). A profile gives, in closed form at any time t:
//   value(t)      the commanded rate (m/s or rad/s),
//   integral(t)   its integral from 0 to t (position m or angle rad),
//   derivative(t) its time derivative (acceleration m/s^2 or rad/s^2),
//   jerk(t)       the second derivative (m/s^3 or rad/s^3).
// The command is a list of levels (t_start, value): the rate switches to `value` at
// `t_start`; before the first level it is `initial_value`. How it switches:
//   Step         instantly (the paper's step commands, Table 7: conveyor 0.457 m/s
//                from 0 s, 0.254 m/s from 1.19 s; drums 20 rpm from 0.75 s). The
//                derivative is the regular part only (0): the Dirac impulses at the
//                switches are not represented.
//   Trapezoidal  a linear ramp with |acceleration| = a_max starting at t_start.
//   SCurve       a jerk-limited ramp starting at t_start: jerk +-j_max up to the
//                acceleration limit, constant a_max, jerk back to zero (the
//                acceleration half of the classic 7-segment profile, e.g. Biagiotti &
//                Melchiorri, "Trajectory Planning for Automatic Machines and Robots",
//                Springer 2008, sec. 3.4 "double S"). When |dv| < a_max^2/j_max the
//                constant-acceleration phase vanishes and the peak acceleration is
//                sqrt(|dv| j_max).
// Each ramp must end before the next level starts (checked); both ramp shapes are
// point-symmetric about their midpoint, so a ramp from v0 to v1 lasting T covers
// (v0 + v1) T / 2 exactly.
// Evaluation is allocation-free: a binary search over the levels and a polynomial.
#include <cstddef>
#include <vector>

namespace cosim::rigid {

// 1 rpm = 2 pi / 60 rad/s.
constexpr double rpm_to_rad_per_s(double rpm) { return rpm * (2.0 * 3.14159265358979323846 / 60.0); }
constexpr double rad_per_s_to_rpm(double rad_per_s) { return rad_per_s * (60.0 / (2.0 * 3.14159265358979323846)); }

enum class ProfileKind { Step, Trapezoidal, SCurve };
const char* to_string(ProfileKind kind);

struct ProfileLevel {
  double t_start = 0.0;  // s, >= 0, strictly increasing along the list
  double value = 0.0;    // rate in effect from t_start (after the ramp, if any)
};

// Plain-data description (what a scene file holds).
struct MotionProfileSpec {
  ProfileKind kind = ProfileKind::Step;
  std::vector<ProfileLevel> levels;
  double a_max = 0.0;          // > 0 for Trapezoidal and SCurve (unused by Step)
  double j_max = 0.0;          // > 0 for SCurve (unused otherwise)
  double initial_value = 0.0;  // rate before the first level's t_start
};

class MotionProfile {
 public:
  struct Sample {
    double integral = 0.0;
    double value = 0.0;
    double derivative = 0.0;
    double jerk = 0.0;
  };

  // Constant zero.
  MotionProfile();
  // Validates the spec; throws InvalidParameter naming the field ("levels[2].t_start",
  // "a_max", "j_max", "initial_value", ...).
  explicit MotionProfile(MotionProfileSpec spec);

  static MotionProfile constant(double value);
  static MotionProfile steps(std::vector<ProfileLevel> levels, double initial_value = 0.0);
  static MotionProfile trapezoidal(std::vector<ProfileLevel> levels, double a_max, double initial_value = 0.0);
  static MotionProfile s_curve(std::vector<ProfileLevel> levels, double a_max, double j_max,
                               double initial_value = 0.0);

  ProfileKind kind() const { return spec_.kind; }
  const std::vector<ProfileLevel>& levels() const { return spec_.levels; }
  double a_max() const { return spec_.a_max; }
  double j_max() const { return spec_.j_max; }
  double initial_value() const { return spec_.initial_value; }
  const MotionProfileSpec& spec() const { return spec_; }

  double value(double t) const { return sample(t).value; }
  double integral(double t) const { return sample(t).integral; }  // from 0 to t
  double derivative(double t) const { return sample(t).derivative; }
  double jerk(double t) const { return sample(t).jerk; }
  // All of them with one search.
  Sample sample(double t) const;

  // Duration of the ramp that starts at levels[i].t_start (0 for Step).
  double ramp_duration(std::size_t i) const { return ramps_.at(i).duration; }

 private:
  struct Ramp {
    double t0 = 0.0;        // start (= levels[i].t_start)
    double v0 = 0.0;        // rate before
    double v1 = 0.0;        // rate after
    double x0 = 0.0;        // integral from 0 to t0
    double t_jerk = 0.0;    // SCurve: duration of each jerk phase
    double t_accel = 0.0;   // duration of the constant-acceleration phase
    double duration = 0.0;  // total ramp duration
    double accel = 0.0;     // signed acceleration of the constant phase (peak for SCurve)
    double jerk = 0.0;      // signed jerk of the first SCurve phase
  };
  MotionProfileSpec spec_;
  std::vector<Ramp> ramps_;
};

}  // namespace cosim::rigid
