#pragma once
// The visits of the rig boundary conditions' keys (src/scene/visit.hpp's conventions):
// simulation.gravity_history, fe_bodies[].constraints.release and .elastic
// (fe/time_history.hpp, fe/supports.hpp). Kept apart so that visit.hpp stays short;
// visit.hpp includes this header.
#include <string>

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

}  // namespace cosim::app::scene_detail
