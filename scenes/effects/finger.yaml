# Effect library of the finger impulse rig (scenes/finger_impulse_*.yaml; records as
# data/finger/map.yaml says: the tip's y displacement against time from the strike)
# for `cosim diagnose`. At its baseline an effect sets nothing.
description: clamped finger with a tip magnet struck at the tip, tip displacement recorded

calibrate:
  - {name: E, set: "fe_bodies[finger].material.E", start: 6.1e6, min: 2.0e6, max: 2.0e7, scale: log}
  - {name: alpha, set: "fe_bodies[finger].damping.alpha", start: 180, min: 5, max: 600, scale: log}

effects:
  - name: tip_mass
    doc: the tip magnet's true mass differs from the stated 0.622 g
    parameters:
      - {name: mass_kg, set: "fe_bodies[finger].point_masses.0.mass_kg", baseline: 6.22e-4, min: 0, max: 2.0e-3}
  - name: damping_form
    doc: frequency-independent damping (a constant damping ratio over 5-200 Hz) beside the mass-proportional one
    parameters:
      - {name: zeta, set: "fe_bodies[finger].damping.frequency_range.zeta", baseline: 0, min: 0, max: 0.1}
    with:
      "fe_bodies[finger].damping.frequency_range.f_low_hz": 5
      "fe_bodies[finger].damping.frequency_range.f_high_hz": 200
  - name: creep
    doc: viscoelastic relaxation of the rubber (one Prony term, tau 0.05 s, on the deviatoric modulus)
    parameters:
      - {name: g, set: "fe_bodies[finger].material.prony", value: "[{g: {value}, tau_s: 0.05}]",
         baseline: 0, min: 0, max: 0.4}
  - name: root_compliance
    doc: the root mount gives a little (the root face on a rotational spring of compliance c = 1 / k_rot)
    parameters:
      - {name: c, set: "fe_bodies[finger].constraints.elastic",
         value: '[{node_set: root, k_N_m: 1.0e6, k_rot_N_m_rad: "${1 / {value}}"}]',
         baseline: 0, min: 0, max: 2}
    with:
      "fe_bodies[finger].constraints.fixed": []
  - name: sensor_lowpass
    doc: the tip sensor smooths the signal (a first-order low-pass of time constant tau)
    parameters:
      - {name: tau, set: "probes[tip].sensor.low_pass_hz", value: "${1 / (2 * pi * {value})}",
         baseline: 0, min: 0, max: 0.005}
