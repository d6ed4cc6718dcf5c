// ContactSolver::visit_state (coupling/contact.hpp): apart from contact.cpp, which is
// the search and the force law, so that each stays below the project's file size.
#include "coupling/contact.hpp"
#include "state/state_archive.hpp"

namespace cosim::coupling {

void ContactSolver::visit_state(state::StateArchive& a) {
  if (!initialized_) throw ContactError("ContactSolver: initialize() must be called before visit_state()");
  // The active contacts of the last step: the next detect() keeps them as the history
  // its contacts are matched against (key, stiffness for a spring that is dropped,
  // tangential force and state), and every other field for whoever reads contacts().
  // The restored list stays within the capacity initialize() reserved while it is
  // below it (the same model made it), so stepping on allocates no more than before.
  const std::size_t n = a.size("active_contacts", contacts_.size());
  if (a.reading()) contacts_.resize(n);
  {
    state::StateGroup group(a, "active_contacts");
    std::vector<ActiveContact>& c = contacts_;
    state::member_array(a, "slave_body", c, &ActiveContact::slave_body);
    state::member_array(a, "slave_node", c, &ActiveContact::slave_node);
    state::member_array(a, "master", c, &ActiveContact::master);
    state::member_array(a, "pair", c, &ActiveContact::pair);
    state::member_array(a, "face", c, &ActiveContact::face);
    state::member_array(a, "master_nodes", c, &ActiveContact::master_nodes);
    state::member_array(a, "weights", c, &ActiveContact::weights);
    state::member_array(a, "normal", c, &ActiveContact::normal);
    state::member_array(a, "point", c, &ActiveContact::point);
    state::member_array(a, "gap", c, &ActiveContact::gap);
    state::member_array(a, "stiffness", c, &ActiveContact::stiffness);
    state::member_array(a, "mass", c, &ActiveContact::mass);
    state::member_array(a, "normal_force", c, &ActiveContact::normal_force);
    state::member_array(a, "damping_force", c, &ActiveContact::damping_force);
    state::member_array(a, "master_velocity", c, &ActiveContact::master_velocity);
    state::member_array(a, "slave_velocity", c, &ActiveContact::slave_velocity);
    // The friction history: the stick spring and whether it was slipping.
    std::vector<TangentialState> tangential(n);
    for (std::size_t i = 0; i < n; ++i) tangential[i] = c[i].tangential;
    state::member_array(a, "tangential_force", tangential, &TangentialState::force);
    state::member_array(a, "slipping", tangential, &TangentialState::slipping);
    if (a.reading())
      for (std::size_t i = 0; i < n; ++i) c[i].tangential = tangential[i];
  }
  {
    state::StateGroup group(a, "pair_outputs");
    std::vector<ContactPairOutput>& o = outputs_;
    state::member_array(a, "active", o, &ContactPairOutput::active);
    state::member_array(a, "sticking", o, &ContactPairOutput::sticking);
    state::member_array(a, "slipping", o, &ContactPairOutput::slipping);
    state::member_array(a, "normal_force", o, &ContactPairOutput::normal_force);
    state::member_array(a, "tangential_force", o, &ContactPairOutput::tangential_force);
    state::member_array(a, "force_on_a", o, &ContactPairOutput::force_on_a);
    state::member_array(a, "max_penetration", o, &ContactPairOutput::max_penetration);
    state::member_array(a, "min_time_step", o, &ContactPairOutput::min_time_step);
  }
  a.value("energy_penalty", energy_.penalty);
  a.value("energy_stick", energy_.stick);
  a.value("energy_friction_work", energy_.friction_work);
  a.value("energy_damping_work", energy_.damping_work);
  a.value("energy_work_on_fe", energy_.work_on_fe);
  a.value("energy_work_on_rigid", energy_.work_on_rigid);
  a.value("energy_work_on_driven_rigid", energy_.work_on_driven_rigid);
  a.value("work_fe", work_fe_);
  a.value("work_rigid", work_rigid_);
  a.value("work_driven", work_driven_);
  a.value("friction", friction_);
  a.value("damping", damping_);
  a.value("step_friction", step_friction_);
  a.value("previous_dt", previous_dt_);
  a.value("steps", steps_);
  a.value("min_contact_dt", min_dt_);
  a.value("candidate_pairs", candidates_);
  // Stamps only have to differ from every stamp stored in the per-node scratch; the
  // counters are restored so that the search sees the numbers it would have seen.
  a.value("stamp", stamp_);
  a.value("detect_stamp", detect_stamp_);
}

}  // namespace cosim::coupling
