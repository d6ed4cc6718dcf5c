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
    truth: {doc: the true factor on the finer mesh, set: load.mass_factor, min: 0.75, max: 1.35}
  - name: damping_form
    doc: frequency-independent damping (a constant damping ratio over 1-40 Hz) beside the mass-proportional one
    parameters:
      - {name: zeta, set: "fe_bodies[beam].damping.frequency_range.zeta", baseline: 0, min: 0, max: 0.08}
    with:
      "fe_bodies[beam].damping.frequency_range.f_low_hz": 1
      "fe_bodies[beam].damping.frequency_range.f_high_hz": 40
    truth:
      doc: a constant damping ratio over a wider band (0.5-60 Hz) than the fitted one
      set: "fe_bodies[beam].damping.frequency_range.zeta"
      min: 0.015
      max: 0.06
      with: {"fe_bodies[beam].damping.frequency_range.f_low_hz": 0.5, "fe_bodies[beam].damping.frequency_range.f_high_hz": 60}
  - name: creep
    doc: viscoelastic relaxation of the silicone (one Prony term, tau 0.5 s, on the deviatoric modulus)
    parameters:
      - {name: g, set: "fe_bodies[beam].material.prony", value: "[{g: {value}, tau_s: 0.5}]",
         baseline: 0, min: 0, max: 0.4}
    truth:
      doc: two Prony terms (tau 0.3 s and 1.2 s, 60 / 40 of g) where the library fits one at 0.5 s
      set: "fe_bodies[beam].material.prony"
      value: '[{g: "${0.6 * {value}}", tau_s: 0.3}, {g: "${0.4 * {value}}", tau_s: 1.2}]'
      min: 0.05
      max: 0.3
  - name: release
    doc: the rig lets go of the beam over a finite time (gravity's load rises along a half-cosine over T)
    parameters:
      - {name: T, set: simulation.gravity_history, value: "{shape: cosine, start_s: 0, duration_s: {value}}",
         baseline: 0, min: 0, max: 0.15}
    truth:
      doc: gravity's load rises along a linear ramp over T (the library fits a half-cosine)
      set: simulation.gravity_history
      value: "{shape: ramp, start_s: 0, duration_s: {value}}"
      min: 0.03
      max: 0.12
  - name: clamp_compliance
    doc: the clamp gives a little (the clamp face on a rotational spring of compliance c = 1 / k_rot)
    parameters:
      - {name: c, set: "fe_bodies[beam].constraints.elastic",
         value: '[{node_set: "x<=-0.1", k_N_m: 1.0e6, k_rot_N_m_rad: "${1 / {value}}"}]',
         baseline: 0, min: 0, max: 2}
    with:
      "fe_bodies[beam].constraints.fixed": []
    truth:
      doc: the clamp gives in translation too (k 3e5 N/m where the library holds 1e6) with rotational compliance c
      set: "fe_bodies[beam].constraints.elastic"
      value: '[{node_set: "x<=-0.1", k_N_m: 3.0e5, k_rot_N_m_rad: "${1 / {value}}"}]'
      min: 0.3
      max: 1.5
      with: {"fe_bodies[beam].constraints.fixed": []}
  - name: sensor_lowpass
    doc: the motion capture smooths the marker (a first-order low-pass of time constant tau on the compared marker)
    parameters:
      - {name: tau, set: "probes[m0].sensor.low_pass_hz", value: "${1 / (2 * pi * {value})}",
         baseline: 0, min: 0, max: 0.03}
    truth: {doc: two first-order low-passes in cascade (each tau / 2) on the written record, post: lowpass2,
            min: 0.008, max: 0.03}

# How `cosim blind make` builds synthetic records of this rig: the truth model is the
# scene on a finer mesh (12 x 3 x 3 hexes: never the model the diagnosis fits), its
# calibrated parameters drawn within 10% of the calibration's start, and effects the
# library lacks drawn beside the library's.
blind:
  set: {"fe_bodies[beam].mesh.box.divisions": "[12, 3, 3]"}
  calibrate_spread: 0.1
  shares: {none: 0.15, out_of_library: 0.15}
  out_of_library:
    - {name: second_resonance, doc: a 22 Hz component from 0.3 s (a fixture resonance the model lacks),
       post: resonance, f_hz: 22, zeta: 0.01, onset_s: 0.3, min: 2.0e-4, max: 6.0e-4}
    - {name: sensor_drift, doc: the marker's reading creeps (a slow drift of the capture or the mount),
       post: drift, min: 3.0e-4, max: 1.0e-3}
