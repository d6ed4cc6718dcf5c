#include "rigid/motion_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "rigid/error.hpp"

namespace cosim::rigid {

const char* to_string(ProfileKind kind) {
  switch (kind) {
    case ProfileKind::Step: return "step";
    case ProfileKind::Trapezoidal: return "trapezoidal";
    case ProfileKind::SCurve: return "s_curve";
  }
  return "unknown";
}

MotionProfile::MotionProfile() = default;

MotionProfile::MotionProfile(MotionProfileSpec spec) : spec_(std::move(spec)) {
  const auto level_name = [](std::size_t i, const char* field) { return "levels[" + std::to_string(i) + "]." + field; };
  if (!std::isfinite(spec_.initial_value)) {
    throw InvalidParameter("initial_value", "must be finite");
  }
  const bool ramps = spec_.kind != ProfileKind::Step;
  if (ramps && !(std::isfinite(spec_.a_max) && spec_.a_max > 0.0)) {
    throw InvalidParameter("a_max", std::string("must be finite and > 0 for a ") + to_string(spec_.kind) +
                                        " profile, got " + std::to_string(spec_.a_max));
  }
  if (spec_.kind == ProfileKind::SCurve && !(std::isfinite(spec_.j_max) && spec_.j_max > 0.0)) {
    throw InvalidParameter("j_max",
                           "must be finite and > 0 for an s_curve profile, got " + std::to_string(spec_.j_max));
  }
  for (std::size_t i = 0; i < spec_.levels.size(); ++i) {
    const ProfileLevel& level = spec_.levels[i];
    if (!std::isfinite(level.t_start) || level.t_start < 0.0) {
      throw InvalidParameter(level_name(i, "t_start"), "must be finite and >= 0, got " + std::to_string(level.t_start));
    }
    if (i > 0 && !(level.t_start > spec_.levels[i - 1].t_start)) {
      throw InvalidParameter(level_name(i, "t_start"),
                             "times must increase strictly: " + std::to_string(level.t_start) + " s after " +
                                 std::to_string(spec_.levels[i - 1].t_start) + " s");
    }
    if (!std::isfinite(level.value)) {
      throw InvalidParameter(level_name(i, "value"), "must be finite");
    }
  }

  ramps_.resize(spec_.levels.size());
  double v_before = spec_.initial_value;
  for (std::size_t i = 0; i < spec_.levels.size(); ++i) {
    Ramp& r = ramps_[i];
    r.t0 = spec_.levels[i].t_start;
    r.v0 = v_before;
    r.v1 = spec_.levels[i].value;
    const double dv = r.v1 - r.v0;
    const double adv = std::abs(dv);
    const double sign = dv < 0.0 ? -1.0 : 1.0;
    if (spec_.kind == ProfileKind::Trapezoidal && adv > 0.0) {
      // Constant acceleration a_max: T = |dv| / a_max.
      r.t_accel = adv / spec_.a_max;
      r.accel = sign * spec_.a_max;
      r.duration = r.t_accel;
    } else if (spec_.kind == ProfileKind::SCurve && adv > 0.0) {
      const double a = spec_.a_max, j = spec_.j_max;
      if (adv * j >= a * a) {
        // Acceleration reaches a_max: jerk phases a/j each, constant phase |dv|/a - a/j
        // (Biagiotti & Melchiorri 2008, eq. 3.30 with the velocity as the moved quantity).
        r.t_jerk = a / j;
        r.t_accel = adv / a - r.t_jerk;
        r.accel = sign * a;
      } else {
        // Triangular acceleration: peak sqrt(|dv| j), jerk phases sqrt(|dv|/j) each.
        r.t_jerk = std::sqrt(adv / j);
        r.t_accel = 0.0;
        r.accel = sign * std::sqrt(adv * j);
      }
      r.jerk = sign * j;
      r.duration = 2.0 * r.t_jerk + r.t_accel;
    }
    if (i + 1 < spec_.levels.size() && r.t0 + r.duration > spec_.levels[i + 1].t_start) {
      throw InvalidParameter(level_name(i + 1, "t_start"),
                             "the " + std::string(to_string(spec_.kind)) + " ramp from " + std::to_string(r.v0) +
                                 " to " + std::to_string(r.v1) + " starting at " + std::to_string(r.t0) + " s lasts " +
                                 std::to_string(r.duration) +
                                 " s and must end before the next level starts (raise a_max/j_max or delay it)");
    }
    // Integral from 0 to t0: the previous ramp covered (v0 + v1) T / 2 (both ramp shapes
    // are point-symmetric about their midpoint), then the level held.
    if (i == 0) {
      r.x0 = spec_.initial_value * r.t0;
    } else {
      const Ramp& p = ramps_[i - 1];
      r.x0 = p.x0 + 0.5 * (p.v0 + p.v1) * p.duration + p.v1 * (r.t0 - p.t0 - p.duration);
    }
    v_before = r.v1;
  }
}

MotionProfile MotionProfile::constant(double value) {
  MotionProfileSpec spec;
  spec.initial_value = value;
  return MotionProfile(std::move(spec));
}

MotionProfile MotionProfile::steps(std::vector<ProfileLevel> levels, double initial_value) {
  MotionProfileSpec spec;
  spec.kind = ProfileKind::Step;
  spec.levels = std::move(levels);
  spec.initial_value = initial_value;
  return MotionProfile(std::move(spec));
}

MotionProfile MotionProfile::trapezoidal(std::vector<ProfileLevel> levels, double a_max, double initial_value) {
  MotionProfileSpec spec;
  spec.kind = ProfileKind::Trapezoidal;
  spec.levels = std::move(levels);
  spec.a_max = a_max;
  spec.initial_value = initial_value;
  return MotionProfile(std::move(spec));
}

MotionProfile MotionProfile::s_curve(std::vector<ProfileLevel> levels, double a_max, double j_max,
                                     double initial_value) {
  MotionProfileSpec spec;
  spec.kind = ProfileKind::SCurve;
  spec.levels = std::move(levels);
  spec.a_max = a_max;
  spec.j_max = j_max;
  spec.initial_value = initial_value;
  return MotionProfile(std::move(spec));
}

MotionProfile::Sample MotionProfile::sample(double t) const {
  Sample s;
  // Last ramp with t0 <= t.
  const auto it =
      std::upper_bound(ramps_.begin(), ramps_.end(), t, [](double time, const Ramp& r) { return time < r.t0; });
  if (it == ramps_.begin()) {
    s.value = spec_.initial_value;
    s.integral = spec_.initial_value * t;
    return s;
  }
  const Ramp& r = *(it - 1);
  const double tau = t - r.t0;
  const double x_end = r.x0 + 0.5 * (r.v0 + r.v1) * r.duration;
  if (tau >= r.duration) {  // level reached (always, for Step)
    s.value = r.v1;
    s.integral = x_end + r.v1 * (tau - r.duration);
    return s;
  }
  if (tau < r.t_jerk) {
    // Phase 1, jerk J: a = J tau, v = v0 + J tau^2/2, x = x0 + v0 tau + J tau^3/6.
    s.jerk = r.jerk;
    s.derivative = r.jerk * tau;
    s.value = r.v0 + 0.5 * r.jerk * tau * tau;
    s.integral = r.x0 + r.v0 * tau + r.jerk * tau * tau * tau / 6.0;
  } else if (tau < r.t_jerk + r.t_accel) {
    // Phase 2, constant acceleration A from the end of phase 1.
    const double tj = r.t_jerk;
    const double v1e = r.v0 + 0.5 * r.jerk * tj * tj;
    const double x1e = r.x0 + r.v0 * tj + r.jerk * tj * tj * tj / 6.0;
    const double u = tau - tj;
    s.derivative = r.accel;
    s.value = v1e + r.accel * u;
    s.integral = x1e + v1e * u + 0.5 * r.accel * u * u;
  } else {
    // Phase 3, jerk -J, written backwards from the ramp end (point symmetry):
    // with q = T - tau: a = J q, v = v1 - J q^2/2, x = x_end - v1 q + J q^3/6.
    const double q = r.duration - tau;
    s.jerk = -r.jerk;
    s.derivative = r.jerk * q;
    s.value = r.v1 - 0.5 * r.jerk * q * q;
    s.integral = x_end - r.v1 * q + r.jerk * q * q * q / 6.0;
  }
  return s;
}

}  // namespace cosim::rigid
