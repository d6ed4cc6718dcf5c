#include "src/run/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace cosim::app {

RunStatisticsObserver::RunStatisticsObserver(const SceneModel& model) : SampledObserver(model.spec().output.every_s) {
  const SceneSpec& spec = model.spec();
  const std::size_t bodies = static_cast<std::size_t>(model.num_fe_bodies());
  stats_.contact_impulse_Ns.assign(spec.contacts.size(), 0.0);
  stats_.peak_normal_force_N.assign(spec.contacts.size(), 0.0);
  stats_.in_contact_at_end.assign(spec.contacts.size(), 0);
  stats_.peak_von_mises_Pa.assign(bodies, 0.0);
  stats_.body_peak_internal_J.assign(bodies, 0.0);
  stats_.body_peak_hourglass_J.assign(bodies, 0.0);
  if (spec.analysis.lift) {
    const std::string& name = spec.analysis.lift->body;
    lift_fe_ = model.fe_index(name);
    lift_rigid_ = lift_fe_ < 0 ? model.rigid_index(name) : -1;
    if (lift_fe_ < 0 && lift_rigid_ < 0) throw SceneRuntimeError("analysis.lift.body", "no body \"" + name + "\"");
    stats_.has_lift = true;
  }
  if (const auto& rest = spec.analysis.rest) {
    const int fe = model.fe_index(rest->body);
    const int rigid = fe < 0 ? model.rigid_index(rest->body) : -1;
    if (fe < 0 && rigid < 0) throw SceneRuntimeError("analysis.rest.body", "no body \"" + rest->body + "\"");
    for (std::size_t c = 0; c < spec.contacts.size(); ++c)
      if (spec.contacts[c].name == rest->support) rest_pair_ = static_cast<int>(c);
    if (rest_pair_ < 0) throw SceneRuntimeError("analysis.rest.support", "no contact \"" + rest->support + "\"");
    const double mass = fe >= 0 ? model.fe_model(fe).total_mass() : model.world().mass(rigid::BodyId{rigid});
    const Vec3d& g = spec.simulation.gravity;
    stats_.rest_weight_N = mass * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    stats_.has_rest = true;
  }
  for (const std::string& name : spec.analysis.release_contacts)
    for (std::size_t c = 0; c < spec.contacts.size(); ++c)
      if (spec.contacts[c].name == name) release_pairs_.push_back(static_cast<int>(c));
}

void RunStatisticsObserver::sample(const SceneModel& model, StopToken& /*stop*/) {
  ++stats_.samples;
  for (std::size_t b = 0; b < stats_.peak_von_mises_Pa.size(); ++b)
    stats_.peak_von_mises_Pa[b] =
        std::max(stats_.peak_von_mises_Pa[b], model.fe_model(static_cast<int>(b)).max_von_mises());
}

void RunStatisticsObserver::visit_state(state::StateArchive& a) {
  SampledObserver::visit_state(a);
  RunStatistics& s = stats_;
  a.value("steps", s.steps);
  a.value("samples", s.samples);
  a.value("initial_dt_s", s.initial_dt_s);
  a.value("min_dt_s", s.min_dt_s);
  a.value("max_dt_s", s.max_dt_s);
  a.value("max_abs_balance_error_J", s.max_abs_balance_error_J);
  a.value("peak_energy_J", s.peak_energy_J);
  a.value("peak_internal_J", s.peak_internal_J);
  a.value("peak_hourglass_J", s.peak_hourglass_J);
  a.value("max_penetration_m", s.max_penetration_m);
  a.vector("contact_impulse_Ns", s.contact_impulse_Ns);
  a.vector("peak_normal_force_N", s.peak_normal_force_N);
  a.bytes("in_contact_at_end",
          std::span(reinterpret_cast<unsigned char*>(s.in_contact_at_end.data()), s.in_contact_at_end.size()));
  a.vector("peak_von_mises_Pa", s.peak_von_mises_Pa);
  a.vector("body_peak_internal_J", s.body_peak_internal_J);
  a.vector("body_peak_hourglass_J", s.body_peak_hourglass_J);
  a.value("lift_rest_m", s.lift_rest_m);
  a.value("lift_max_m", s.lift_max_m);
  a.value("lift_duration_s", s.lift_duration_s);
  a.value("lift_start_s", s.lift_start_s);
  a.value("lift_end_s", s.lift_end_s);
  a.value("release_time_s", s.release_time_s);
  a.value("rest_steady_from_start_s", s.rest_steady_from_start_s);
  a.value("rest_from_s", s.rest_from_s);
  a.value("rest_force_min_N", s.rest_force_min_N);
  a.value("rest_force_max_N", s.rest_force_max_N);
  a.value("rest_left_band", rest_left_band_);
  a.value("lift_rested", lift_rested_);
  a.value("lift_above_since", lift_above_since_);
}

void RunStatisticsObserver::on_step(const SceneModel& model, StopToken& stop) {
  const coupling::CoSimulation& s = model.simulation();
  const coupling::CoSimEnergy& E = s.energies();
  const double dt = s.last_time_step();
  if (stats_.steps == 0) {
    stats_.initial_dt_s = stats_.min_dt_s = stats_.max_dt_s = dt;
  } else {
    stats_.min_dt_s = std::min(stats_.min_dt_s, dt);
    stats_.max_dt_s = std::max(stats_.max_dt_s, dt);
  }
  stats_.steps = s.step_count();
  stats_.max_abs_balance_error_J = std::max(stats_.max_abs_balance_error_J, std::abs(E.balance_error()));
  stats_.peak_energy_J = E.peak;
  stats_.peak_internal_J = std::max(stats_.peak_internal_J, E.fe_internal);
  stats_.peak_hourglass_J = std::max(stats_.peak_hourglass_J, E.fe_hourglass);
  for (std::size_t b = 0; b < stats_.body_peak_internal_J.size(); ++b) {
    const fe::EnergyReport& e = model.fe_model(static_cast<int>(b)).energies();
    stats_.body_peak_internal_J[b] = std::max(stats_.body_peak_internal_J[b], e.internal);
    stats_.body_peak_hourglass_J[b] = std::max(stats_.body_peak_hourglass_J[b], e.hourglass);
  }
  const auto& outputs = s.pair_outputs();
  for (std::size_t c = 0; c < outputs.size() && c < stats_.contact_impulse_Ns.size(); ++c) {
    // The forces of step n act over that step's dt (they were applied before it).
    stats_.contact_impulse_Ns[c] += outputs[c].normal_force * dt;
    stats_.peak_normal_force_N[c] = std::max(stats_.peak_normal_force_N[c], outputs[c].normal_force);
    stats_.max_penetration_m = std::max(stats_.max_penetration_m, outputs[c].max_penetration);
    stats_.in_contact_at_end[c] = outputs[c].normal_force > 0.0;
  }
  update_analysis(model);
  SampledObserver::on_step(model, stop);
}

// analysis.rest, every step: the force of step n acts over it, so an in-band step
// counts up to its end time t.
void RunStatisticsObserver::update_rest(double t, double dt, double force, double tolerance) {
  const double weight = stats_.rest_weight_N;
  const bool in_band = std::abs(force - weight) <= tolerance * weight;
  if (!rest_left_band_) {
    if (in_band) {
      stats_.rest_force_min_N = stats_.rest_steady_from_start_s > 0.0 ? std::min(stats_.rest_force_min_N, force) : force;
      stats_.rest_force_max_N = stats_.rest_steady_from_start_s > 0.0 ? std::max(stats_.rest_force_max_N, force) : force;
      stats_.rest_steady_from_start_s = t;
    } else {
      rest_left_band_ = true;
    }
  }
  if (!in_band)
    stats_.rest_from_s = -1.0;
  else if (stats_.rest_from_s < 0.0)
    stats_.rest_from_s = t - dt;
}

// analysis: the lift of the lifted body and the release time, every step.
void RunStatisticsObserver::update_analysis(const SceneModel& model) {
  const double t = model.time();
  const auto& outputs = model.simulation().pair_outputs();
  for (int c : release_pairs_)
    if (outputs[static_cast<std::size_t>(c)].normal_force > 0.0) stats_.release_time_s = t;
  if (rest_pair_ >= 0)
    update_rest(t, model.simulation().last_time_step(), outputs[static_cast<std::size_t>(rest_pair_)].normal_force,
                model.spec().analysis.rest->tolerance);
  if (!stats_.has_lift) return;
  const LiftAnalysisSpec& spec = *model.spec().analysis.lift;
  const double height = model.body_center(lift_fe_, lift_rigid_)[spec.axis];
  if (!lift_rested_) {
    if (t < spec.rest_time_s * (1.0 - 1e-12)) return;
    lift_rested_ = true;
    stats_.lift_rest_m = height;
  }
  const double rise = height - stats_.lift_rest_m;
  stats_.lift_max_m = std::max(stats_.lift_max_m, rise);
  if (rise > spec.threshold_m) {
    if (lift_above_since_ < 0.0) lift_above_since_ = t;
    if (t - lift_above_since_ > stats_.lift_duration_s) {
      stats_.lift_duration_s = t - lift_above_since_;
      stats_.lift_start_s = lift_above_since_;
      stats_.lift_end_s = t;
    }
  } else {
    lift_above_since_ = -1.0;
  }
}

}  // namespace cosim::app
