// Rolling resistance of a contact pair (ContactSolver, coupling/contact.hpp): a moment
// that resists the relative rolling of the pair's two bodies. It stands for what a
// node-to-surface penalty contact leaves out when a rubber body rolls or rocks: the
// hysteresis of the strain wave that runs through the contact zone, which puts the
// normal pressure's resultant a length eta ahead of the contact centre (the rolling
// resistance coefficient times the rolling radius). The law is the rigid limit of
// Ai, Chen, Rotter & Ooi's models ("Assessment of rolling resistance models in
// discrete element simulations", Powder Technology 206, 2011, model type A, as in
// Chrono's SMC contact): a constant moment eta N against the rolling direction,
// regularised below a rolling rate w_band to a viscous moment (Karnopp's band, as for
// the tangential friction's stick_speed). A spring model (Ai's type C) was tried and
// left: the spring has to rebuild each time the pair's faceted surface lifts off a
// node and it stores an energy |M|^2 / (2 k_r) whose stiffness jumps with the number
// of nodes in contact; the stateless law has neither problem.
//
// Per definition with eta > 0 and per step, over the pair's active contacts:
//   N = sum N_i (the normal forces), n = the unit mean normal (sum N_i n_i, towards
//   a), x_c = sum N_i x_i / N the centre of pressure;
//   w = w_a - w_b the relative angular velocity of the two bodies at t_{n-1/2} (an FE
//   body's mean rigid motion, fe::nodal_rigid_body: w = I_cm^-1 L_cm; a rigid body's
//   own), and its rolling part w_r = w - (w . n) n (the spin about n is not resisted);
//   M = -eta N w_r / max(|w_r|, w_b), w_b = max(w_band, eta N dt / I_r): |M| = eta N
//   while the body rolls faster than the band, viscous below it. I_r is the moment of
//   inertia about the rolling axis u = w_r / |w_r| through x_c (u . I_cm u +
//   m |(x_c - x_cm) x u|^2 of each FE body, I_a I_b / (I_a + I_b) when both are), so
//   that the viscous moment's c = eta N / w_b keeps c dt / I_r <= 1: the explicit
//   update of the rotation stays stable and does not reverse it within a step.
// The moment acts on a and -M on b, on each body's rigid motion: an FE body takes the
// nodal forces f_i = m_i (I_cm^-1 M) x (x_i - x_cm) (they sum to zero, their moment
// is M and their power is exactly M . w; fe/nodal_rigid_body.hpp), a kinematic rigid
// body the torque as a reaction, a static one nothing.
// Energy: the moment's work on the bodies (in work_on_fe / work_on_rigid, at the
// mid-step velocities) is dissipated, -M . w_r,mid dt, booked with the contact
// damping work (the same quadrature), so the interface balance closes to rounding.
// Limits: the moment acts on the rigid motion; a body held by constraints (a finger
// root) takes it on its free nodes only in proportion to their mass, and a
// half-symmetric body (a symmetry plane) takes it correctly when its rolling axis is
// the plane's normal (the football rocking on the pallet) and its inertia has no
// product with that axis. Rigid-rigid pairs and a dynamic rigid body b are refused
// (ContactSolver::add_pair, initialize).
#include <algorithm>
#include <cmath>

#include "coupling/contact.hpp"
#include "fe/nodal_rigid_body.hpp"

namespace cosim::coupling {

namespace {

// Angular velocity of a rigid body from its point velocities: v(p + e) - v(p) = w x e
// for a rigid motion, so with the unit axes w_x = (v(p + e_y) - v(p)) . e_z,
// w_y = (v(p + e_z) - v(p)) . e_x and w_z = (v(p + e_x) - v(p)) . e_y.
Vec3 rigid_angular_velocity(const RigidSystem& rigid, std::size_t body) {
  const Vec3 p = rigid.pose(body).translation;
  const Vec3 v0 = rigid.point_velocity(body, p);
  return {(rigid.point_velocity(body, p + Vec3::UnitY()) - v0).z(),
          (rigid.point_velocity(body, p + Vec3::UnitZ()) - v0).x(),
          (rigid.point_velocity(body, p + Vec3::UnitX()) - v0).y()};
}

// The rolling rate: the relative angular velocity without its spin about n.
Vec3 rolling_rate(const Vec3& w_a, const Vec3& w_b, const Vec3& n) {
  const Vec3 w = w_a - w_b;
  return w - w.dot(n) * n;
}

}  // namespace

ContactSolver::BodyRotation ContactSolver::body_rotation(const BodyRef& ref) const {
  BodyRotation out;
  if (ref.kind == BodyRef::Kind::Fe) {
    const fe::NodalRigidBody body = fe::nodal_rigid_body(*fe_[static_cast<std::size_t>(ref.index)].model);
    out.fe = true;
    out.invertible = body.invertible;
    out.angular = body.velocity.angular;
    out.centre = body.velocity.centre;
    out.inertia = body.inertia;
    out.mass = body.mass;
  } else {
    out.angular = rigid_angular_velocity(*rigid_, static_cast<std::size_t>(ref.index));
    out.centre = rigid_->pose(static_cast<std::size_t>(ref.index)).translation;
  }
  return out;
}

void ContactSolver::add_body_torque(const BodyRef& ref, const BodyRotation& rotation, const Vec3& torque) {
  if (ref.kind == BodyRef::Kind::Fe) {
    if (!rotation.invertible) return;  // all nodes on a line: no rigid rotation to act on
    const fe::Model& model = *fe_[static_cast<std::size_t>(ref.index)].model;
    const Vec3 alpha = rotation.inertia.ldlt().solve(torque);
    const auto& x = model.positions();
    const std::vector<double>& m = model.nodal_mass();
    for (fe::Index i = 0; i < model.num_nodes(); ++i) {
      const Vec3 r = Vec3(x[0][i], x[1][i], x[2][i]) - rotation.centre;
      add_node_force(ref.index, i, m[i] * alpha.cross(r));
    }
    return;
  }
  const std::size_t rb = static_cast<std::size_t>(ref.index);
  if (rigid_->motion(rb) == RigidMotion::Static) return;  // nothing moves it
  rigid_->add_torque(rb, torque);
  rigid_torques_.push_back({ref.index, torque, rotation.angular});
}

void ContactSolver::apply_rolling_resistance(double dt) {
  for (RollingPair& r : rolling_) {
    r.normal_force = 0.0;
    r.normal_sum.setZero();
    r.point_sum.setZero();
    r.contacts = 0;
    r.moment.setZero();
  }
  for (const ActiveContact& c : contacts_) {
    RollingPair& r = rolling_[static_cast<std::size_t>(c.pair)];
    if (!r.enabled) continue;
    const bool slave_is_a = c.slave_body == body_id(definitions_[static_cast<std::size_t>(c.pair)].a);
    r.normal_sum += (slave_is_a ? c.normal_force : -c.normal_force) * c.normal;
    r.normal_force += c.normal_force;
    r.point_sum += c.normal_force * c.point;
    ++r.contacts;
  }
  for (std::size_t p = 0; p < definitions_.size(); ++p) {
    RollingPair& r = rolling_[p];
    if (!r.enabled || r.contacts == 0 || !(r.normal_force > 0.0) || !(r.normal_sum.squaredNorm() > 0.0)) continue;
    const ContactPairDefinition& d = definitions_[p];
    const double limit = d.parameters.rolling_resistance * r.normal_force;
    const Vec3 n = r.normal_sum.normalized();
    const Vec3 centre = r.point_sum / r.normal_force;
    const BodyRotation rot_a = body_rotation(d.a), rot_b = body_rotation(d.b);
    const Vec3 rate = rolling_rate(rot_a.angular, rot_b.angular, n);
    r.normal = n;
    r.rate_before = rate;
    const double rate_norm = rate.norm();
    if (!(rate_norm > 0.0)) continue;
    const Vec3 u = rate / rate_norm;
    auto inertia_about_axis = [&](const BodyRotation& b) {
      return u.dot(b.inertia * u) + b.mass * (centre - b.centre).cross(u).squaredNorm();
    };
    const double i_a = inertia_about_axis(rot_a);
    const double i_r = rot_b.fe ? i_a * inertia_about_axis(rot_b) / (i_a + inertia_about_axis(rot_b)) : i_a;
    if (!(i_r > 0.0)) continue;
    const double band = std::max(d.parameters.rolling_band, limit * dt / i_r);
    r.moment = -limit / std::max(rate_norm, band) * rate;
    add_body_torque(d.a, rot_a, r.moment);
    add_body_torque(d.b, rot_b, -r.moment);
    outputs_[p].rolling_moment = r.moment.norm();
  }
}

void ContactSolver::accumulate_rolling_work(double dt_avg, double& dissipated, double& work_rigid,
                                            double& work_driven) {
  for (std::size_t p = 0; p < rolling_.size(); ++p) {
    const RollingPair& r = rolling_[p];
    if (!r.enabled || r.moment.squaredNorm() == 0.0) continue;
    const ContactPairDefinition& d = definitions_[p];
    const Vec3 rate_after = rolling_rate(body_rotation(d.a).angular, body_rotation(d.b).angular, r.normal);
    dissipated += -r.moment.dot(0.5 * (r.rate_before + rate_after)) * dt_avg;
  }
  for (const RigidTorque& t : rigid_torques_) {
    const Vec3 w_after = rigid_angular_velocity(*rigid_, static_cast<std::size_t>(t.body));
    const double w = t.torque.dot(0.5 * (t.angular_before + w_after)) * dt_avg;
    work_rigid += w;
    work_driven += w;  // only static and kinematic bodies take rolling torques
  }
}

}  // namespace cosim::coupling
