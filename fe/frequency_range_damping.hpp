#pragma once
// Frequency-independent damping over a band: a nearly constant damping ratio zeta for
// every mode between f_low and f_high (the purpose of LS-DYNA's
// *DAMPING_FREQUENCY_RANGE), built as a material relaxation rather than a velocity
// filter: a Prony series on the whole elastic stress (fe/viscoelastic.hpp, terms with
// `volumetric`) whose relaxation times are spread log-uniformly over the band and
// half a decade beyond, two per decade, with moduli g_k fitted so that the loss
// factor is 2 zeta across the band. This is the "constant Q" generalised standard
// linear solid of seismology (Liu, Anderson & Kanamori 1976, Geophys. J. R. astr. Soc.
// 47:41; Emmerich & Korn 1987, Geophysics 52:1252).
//
// Why a relaxation and not Rayleigh: mass-proportional damping gives zeta = alpha /
// (2 w), stiffness-proportional zeta = beta w / 2, and Rayleigh fitted to two
// frequencies dips between them (to 2 sqrt(r) / (1 + r) of zeta at the centre of an
// r:1 band: 0.35 at 30:1). A relaxation damps in proportion to the strain-rate history
// of each element, so modes are damped by their frequency alone, whatever the mass
// distribution (the same zeta with and without a tip mass), and it acts on the
// deformation only (rigid motions carry no damping), as rubber's hysteresis does.
//
// Fit: for the series (g_k, tau_k), at w the storage and loss moduli relative to the
// instantaneous one are (Ferry 1980, ch. 3)
//   S(w) = 1 - sum g_k / (1 + (w tau_k)^2),   L(w) = sum g_k w tau_k / (1 + (w tau_k)^2),
// and the loss factor eta = L / S = 2 zeta is linear in g:
//   sum g_k (w tau_k + 2 zeta) / (1 + (w tau_k)^2) = 2 zeta,
// solved for g >= 0 by non-negative least squares (Lawson & Hanson 1974, ch. 23) on 48
// frequencies log-spaced over the band. The moduli are then scaled so that the storage
// modulus at the band's geometric centre is the material's: a mode at the centre keeps
// its frequency, and the others move by the dispersion S(w) / S(w_c) that any causal
// damping of constant loss has (Kramers-Kronig: about (2 / pi) 2 zeta ln(w / w_c)):
// 0.90 to 1.12 over a 4-120 Hz band at zeta 0.05, so frequencies within -5% / +6% at
// the band's ends. Cost: the instantaneous modulus is 1 / S(w_c) times the material's,
// so the stable step shrinks by sqrt(S(w_c)): 0.88 for that band (sum g = 0.40).
#include <string>
#include <vector>

#include "fe/material.hpp"

namespace cosim::fe {

struct FrequencyRangeDamping {
  double zeta = 0.0;       // damping ratio over the band (-); 0 = off
  double f_low_hz = 0.0;   // band (Hz), 0 < f_low < f_high
  double f_high_hz = 0.0;  //
  bool enabled() const { return zeta > 0.0; }
  // Throws InvalidParameter naming `prefix`.zeta / .f_low_hz / .f_high_hz unless
  // 0 <= zeta <= 0.25 and, when zeta > 0, 0 < f_low < f_high <= 1000 f_low.
  void validate(const std::string& prefix = "damping.frequency_range") const;
};

struct FrequencyRangeSeries {
  std::vector<PronyTerm> terms;     // volumetric terms, relative to the instantaneous modulus
  double modulus_scale = 1.0;       // instantaneous / material modulus = 1 / S(w_c)
  double largest_zeta_error = 0.0;  // max |zeta(w) / zeta - 1| over the band
};

// At most `max_terms` terms (fewer than two per decade is refused). Throws
// InvalidParameter (`prefix`.zeta) when the band and zeta need sum g >= 0.95.
FrequencyRangeSeries frequency_range_series(const FrequencyRangeDamping& damping, int max_terms,
                                            const std::string& prefix = "damping.frequency_range");

// S(w) and L(w) of a series, relative to its instantaneous modulus.
double series_storage_modulus(const std::vector<PronyTerm>& terms, double omega);
double series_loss_modulus(const std::vector<PronyTerm>& terms, double omega);

}  // namespace cosim::fe
