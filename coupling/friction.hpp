#pragma once
// Coulomb friction of a penalty contact: the stick spring with static/dynamic
// coefficients (LS-DYNA *CONTACT FS, FD, DC), one step at a time, apart from the
// contact search (coupling/contact.hpp) that supplies N, v_t, k_t and dt.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <string>

#include "coupling/contact_error.hpp"

namespace cosim::coupling {

using Vec3 = Eigen::Vector3d;

// What the coefficients mean (`decay` = DC):
//   StickSlip  two states (today's behaviour, the default): the static limit mu_s N
//              while sticking; while slipping mu(|v_t|) N with
//              mu(v) = mu_d + (mu_s - mu_d) exp(-DC v), so DC = 0 gives mu_d.
//   LsDyna     one coefficient mu(|v_t|) = FD + (FS - FD) exp(-DC |v_t|) for the limit
//              in every state (LS-DYNA Keyword Manual, *CONTACT card 2; Theory
//              Manual, "Friction"): DC = 0 gives mu = FS throughout, mu_d unused.
enum class FrictionConvention { StickSlip, LsDyna };
const char* to_string(FrictionConvention convention);  // "stick_slip" | "lsdyna"
// Parses "stick_slip" or "lsdyna"; throws InvalidContactParameter naming `parameter`.
FrictionConvention parse_friction_convention(const std::string& name, const std::string& parameter);

// The paper uses mu_s / mu_d = 0.4 / 0.3 between rubber parts (Sec. IV).
struct FrictionLaw {
  double static_coefficient = 0.4;   // mu_s = FS (-), >= mu_d
  double dynamic_coefficient = 0.3;  // mu_d = FD (-), >= 0
  double decay = 0.0;                // DC (s/m), >= 0; see FrictionConvention
  FrictionConvention convention = FrictionConvention::StickSlip;
  // StickSlip: the stick band of Karnopp's model (D. Karnopp, "Computer simulation of
  // stick-slip friction in mechanical dynamic systems", J. Dyn. Syst. Meas. Control
  // 107, 1985): a contact slipping slower than this (m/s) is at rest, held to and
  // sliding at the static limit mu_s N. Measured: the nodes of a rubber pad resting
  // under a suddenly applied load reach 1.0e-3 m/s (penalty transient, vibration);
  // sliding in the grasp is 0.1 - 0.5 m/s. 0 turns the band off.
  double stick_speed = 3e-3;
  void validate(const std::string& prefix) const;  // 0 <= mu_d <= mu_s, DC >= 0, band >= 0
  // mu(v) of a slipping contact in either convention (the LS-DYNA decay form; with
  // DC = 0: mu_d for StickSlip, mu_s for LsDyna).
  double slip_coefficient(double slip_speed) const;
};

// Tangential state of a contact pair kept between steps (the elastic stick spring).
struct TangentialState {
  Vec3 force = Vec3::Zero();  // tangential force on the slave (N)
  bool slipping = false;
};

struct FrictionResult {
  TangentialState state;
  double dissipated = 0.0;  // friction work of this step (J), >= 0
};

// The old tangential force carried into the current tangent plane (normal n): its
// projection, rescaled to the old magnitude (LS-DYNA rotates the stored force with
// the segment). Zero stays zero.
Vec3 rotate_into_plane(const Vec3& force, const Vec3& normal);
// A force in the tangent plane turned by `angle` (rad) about the unit normal n
// (right-handed): the stick spring follows the pair's spin about the normal,
// angle = w_n dt (Rodrigues' formula for a vector normal to the axis).
Vec3 rotate_about_normal(const Vec3& force, const Vec3& normal, double angle);

// One step of the stick/slip law (elastic predictor, radial return; Wriggers,
// Computational Contact Mechanics, 2006, sec. 5.2.2 and 10.3):
//   trial  F* = F_old - k_t v_t dt                 (F_old already in the plane)
//   limit  StickSlip: mu_s N while sticking, mu(|v_t|) N while slipping;
//          LsDyna:    mu(|v_t|) N always
//   |F*| <= limit: stick, F = F*
//   else          slip,  F = mu(|v_t|) N F* / |F*|
// Dissipation of a slip step: the work of the relative motion on the stick spring,
// with the trapezoidal mean force, less the change of the spring's stored energy,
//   D = (|F_old|^2 - |F|^2) / (2 k_t) - (F_old + F) / 2 . v_t dt
//     = (1 - l) (F* . F_old + l |F*|^2) / (2 k_t) >= 0,  l = |F| / |F*|,
// which is zero for a stick step (F = F*), mu N |v_t| dt in steady sliding, and at
// breakaway from mu_s N to mu_d N also books the spring energy released,
// (|F*| - mu N)^2 / (2 k_t) to leading order: stored + dissipated then close exactly
// against the work of the relative motion.
// StickSlip, return to sticking: a slipping contact is held to the static limit
// again (a) when its tangential velocity reverses (v_t . F_old > 0: moving along its
// own friction force), (b) when its slip this step is within the stick spring's range
// between the two limits, k_t |v_t| dt <= (mu_s - mu(|v_t|)) N (too slow for the
// spring to resolve as sliding), or (c) inside the stick band |v_t| <= stick_speed
// (Karnopp 1985), where it also slides at mu_s N rather than mu(|v_t|) N: the band's
// friction is the static one, so a contact dragged slowly is held at mu_s N. Without
// (c) the law is bistable for mu_d < tan(theta) < mu_s: a rubber pad on such a slope
// under gravity applied at t = 0 is set slipping by the penalty transient (its nodes
// reach 1e-3 m/s while the normal force builds and swings by +-40%), feels mu_d from
// then on and, mu_d N < m g sin(theta), never stops (it slid at 0.47 m/s^2). With the
// band the slow slip sees mu_s N > m g sin(theta), decelerates and sticks. A body that
// slides faster than the band feels mu(|v_t|). `tangential_velocity` is v_t (slave
// minus master, in the plane).
FrictionResult coulomb_friction_update(const FrictionLaw& law, const TangentialState& old_state, double normal_force,
                                       const Vec3& tangential_velocity, double tangential_stiffness, double dt);

}  // namespace cosim::coupling
