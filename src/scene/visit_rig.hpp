#pragma once
// The visits of the rig's keys (src/scene/visit.hpp's conventions):
// simulation.gravity_history, fe_bodies[].constraints.release and .elastic
// (fe/time_history.hpp, fe/supports.hpp), simulation.equilibrium (the initial
// equilibrium stage) and rigid_bodies[].motion.rotation.drive (rigid/drive.hpp). Kept
// apart so that visit.hpp stays short; visit.hpp includes this header.
#include <string>

#include "rigid/drive.hpp"
#include "src/scene/archive.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app::scene_detail {

template <class A>
void visit(A& a, HistorySpec& h) {
  a.enumeration("shape", h.shape, HistorySpec::kShapeNames,
                Meta("",
                     "history of the factor: constant, half_sine (sin(pi tau / T)), ramp (tau / T, then 1), cosine "
                     "((1 - cos(pi tau / T)) / 2, then 1), tabulated (linear in table)"));
  a.field("start_s", h.start_s, Meta("s", "time the history starts (the factor is 0 before, but for tabulated)").ge(0));
  a.field("duration_s", h.duration_s, Meta("s", "T of the shape (0: a step at start_s)").ge(0));
  const bool tabulated = h.shape == fe::HistoryShape::Tabulated;
  a.field("table", h.table,
          Meta("-",
               "tabulated: [[tau_s, factor], ...] from start_s, strictly increasing; first value before, last "
               "value after it")
              .only_for(tabulated, "shape: tabulated")
              .required_for(tabulated, "shape: tabulated"));
  a.check([&](const Check& c) {
    if (h.shape == fe::HistoryShape::HalfSine && !(h.duration_s > 0.0))
      c.fail("duration_s", "a half_sine history needs duration_s > 0");
  });
}

template <class A>
void visit(A& a, ReleaseSpec& r) {
  a.field("node_set", r.node_set, Meta("", "held nodes: set name or predicate").required());
  a.field("start_s", r.start_s, Meta("s", "the nodes are held (velocity zero) until this time").ge(0));
  a.field(
      "duration_s", r.duration_s,
      Meta("s", "the held reaction fades out as (1 + cos(pi tau / T)) / 2 over this time; 0 = let go at once").ge(0));
}

template <class A>
void visit(A& a, ElasticSupportSpec& e) {
  a.field("node_set", e.node_set, Meta("", "supported nodes: set name or predicate").required());
  a.field("k_N_m", e.k_N_m, Meta("N/m", "spring on the set's weighted mean translation (isotropic)").ge(0));
  a.field("k_rot_N_m_rad", e.k_rot_N_m_rad,
          Meta("N m/rad", "spring on the set's weighted mean small rotation (isotropic)").ge(0));
  a.field("c_N_s_m", e.c_N_s_m, Meta("N s/m", "dashpot on the mean translation").ge(0));
  a.field("c_rot_N_m_s_rad", e.c_rot_N_m_s_rad, Meta("N m s/rad", "dashpot on the mean rotation").ge(0));
  a.field("body", e.body,
          Meta("",
               "rigid body the springs tie the set to (its reference carried by the body's motion; the body takes the "
               "opposite forces: a dynamic one moves, a pi_torque drive feels them); none = the ground")
              .name());
}

// The initial equilibrium stage (coupling/cosimulation.hpp, EquilibriumStageOptions), one block.
template <class A>
void visit(A& a, EquilibriumSpec& s) {
  a.field("enabled", s.enabled,
          Meta("", "relax the scene in damped pseudo-time before t = 0 (LS-DYNA *CONTROL_DYNAMIC_RELAXATION)"));
  a.field("max_time_s", s.max_time_s,
          Meta("s", "pseudo-time limit: a stage still moving then is an error naming the body that moves").gt(0));
  a.field("damping_alpha", s.damping_alpha,
          Meta("1/s",
               "mass-proportional pseudo-damping on absolute velocities, v *= exp(-alpha dt) each step; about 2 w "
               "of the slowest mode to settle damps it critically")
              .ge(0));
  a.field("kinetic_energy_tolerance", s.kinetic_energy_tolerance,
          Meta("-", "converged at FE kinetic energy <= this fraction of its peak in the stage (LS-DYNA DRTOL)")
              .gt(0)
              .lt(1));
  a.field("hold_time_s", s.hold_time_s,
          Meta("s", "the kinetic energy must stay below the tolerance this long (an oscillation passes zero)").ge(0));
  a.check([&](const Check& c) {
    if (s.enabled && !(s.hold_time_s < s.max_time_s)) c.fail("hold_time_s", "must be below max_time_s");
  });
}

// ---- drives of commanded rotations (rigid/drive.hpp), one block ----
template <class A>
void visit(A& a, DriveSpec& d) {
  a.enumeration("model", d.model, kDriveModelNames,
                Meta("",
                     "ideal: the profile itself; lag: tau w' = w_cmd - w (motor + controller lag, a velocity source); "
                     "pi_torque: I w' = clamp(kp e + ki int e, +-torque_limit) + T_load, e = w_cmd - w, loaded by "
                     "the contacts and attached FE roots"));
  const bool lag = d.model == rigid::DriveModel::Lag, pi = d.model == rigid::DriveModel::PiTorque;
  const std::string model = rigid::to_string(d.model), lags = "lag drives", pis = "pi_torque drives";
  a.field("tau_s", d.tau_s,
          Meta("s", "time constant of the lag").gt(0).only_for(lag, lags, model).required_for(lag, lags));
  a.field("inertia_kg_m2", d.inertia_kg_m2,
          Meta("kg m^2", "drum + motor inertia about the axis (at least the attached roots' nodal m r^2)")
              .gt(0)
              .only_for(pi, pis, model)
              .required_for(pi, pis));
  a.field("kp_N_m_s_rad", d.kp_N_m_s_rad, Meta("N m s/rad", "proportional gain").ge(0).only_for(pi, pis, model));
  a.field("ki_N_m_rad", d.ki_N_m_rad, Meta("N m/rad", "integral gain").ge(0).only_for(pi, pis, model));
  a.field(
      "torque_limit_N_m", d.torque_limit_N_m,
      Meta("N m", "motor torque limit (conditional-integration anti-windup); 0 = none").ge(0).only_for(pi, pis, model));
  a.check([&](const Check& c) {
    if (pi && !(d.kp_N_m_s_rad > 0.0 || d.ki_N_m_rad > 0.0))
      c.fail("kp_N_m_s_rad", "a pi_torque drive needs kp_N_m_s_rad > 0 or ki_N_m_rad > 0");
  });
}

}  // namespace cosim::app::scene_detail
