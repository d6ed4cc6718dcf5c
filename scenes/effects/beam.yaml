# Effect library of the clamped-beam rig (scenes/realbeam.yaml, data/realbeam) for
# `cosim diagnose`: the baseline's free parameters that the calibration fits, and the
# effects the baseline leaves out, each switched on by scene overrides; at its
# baseline value an effect sets nothing (the run is the baseline's exactly).
description: clamped beam released under gravity, motion capture at the free end

calibrate:
  - {name: E, set: "fe_bodies[beam].material.E", start: 263824, min: 1.0e5, max: 8.0e5, scale: log}
  - {name: alpha, set: "fe_bodies[beam].damping.alpha", start: 6.5, min: 0.5, max: 50, scale: log}

effects:
  - name: load_mass
    doc: the load's true mass differs from the stated one (true = stated x factor; no effect without a load)
    parameters:
      - {name: factor, set: load.mass_factor, baseline: 1, min: 0.7, max: 1.4}
  - name: damping_form
    doc: frequency-independent damping (a constant damping ratio over 1-40 Hz) beside the mass-proportional one
    parameters:
      - {name: zeta, set: "fe_bodies[beam].damping.frequency_range.zeta", baseline: 0, min: 0, max: 0.08}
    with:
      "fe_bodies[beam].damping.frequency_range.f_low_hz": 1
      "fe_bodies[beam].damping.frequency_range.f_high_hz": 40
  - name: creep
    doc: viscoelastic relaxation of the silicone (one Prony term, tau 0.5 s, on the deviatoric modulus)
    parameters:
      - {name: g, set: "fe_bodies[beam].material.prony", value: "[{g: {value}, tau_s: 0.5}]",
         baseline: 0, min: 0, max: 0.4}
  - name: release
    doc: the rig lets go of the beam over a finite time (gravity's load rises along a half-cosine over T)
    parameters:
      - {name: T, set: simulation.gravity_history, value: "{shape: cosine, start_s: 0, duration_s: {value}}",
         baseline: 0, min: 0, max: 0.15}
  - name: clamp_compliance
    doc: the clamp gives a little (the clamp face on a rotational spring of compliance c = 1 / k_rot)
    parameters:
      - {name: c, set: "fe_bodies[beam].constraints.elastic",
         value: '[{node_set: "x<=-0.1", k_N_m: 1.0e6, k_rot_N_m_rad: "${1 / {value}}"}]',
         baseline: 0, min: 0, max: 2}
    with:
      "fe_bodies[beam].constraints.fixed": []
  - name: sensor_lowpass
    doc: the motion capture smooths the marker (a first-order low-pass of time constant tau on the compared marker)
    parameters:
      - {name: tau, set: "probes[m0].sensor.low_pass_hz", value: "${1 / (2 * pi * {value})}",
         baseline: 0, min: 0, max: 0.03}
