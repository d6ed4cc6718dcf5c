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
    truth: {doc: the true magnet mass on the finer mesh, set: "fe_bodies[finger].point_masses.0.mass_kg",
            min: 1.0e-3, max: 2.0e-3}
  - name: damping_form
    doc: frequency-independent damping (a constant damping ratio over 5-200 Hz) beside the mass-proportional one
    parameters:
      - {name: zeta, set: "fe_bodies[finger].damping.frequency_range.zeta", baseline: 0, min: 0, max: 0.1}
    with:
      "fe_bodies[finger].damping.frequency_range.f_low_hz": 5
      "fe_bodies[finger].damping.frequency_range.f_high_hz": 200
    truth:
      doc: a constant damping ratio over a wider band (2-400 Hz) than the fitted one
      set: "fe_bodies[finger].damping.frequency_range.zeta"
      min: 0.02
      max: 0.08
      with: {"fe_bodies[finger].damping.frequency_range.f_low_hz": 2, "fe_bodies[finger].damping.frequency_range.f_high_hz": 400}
  - name: creep
    doc: viscoelastic relaxation of the rubber (one Prony term, tau 0.05 s, on the deviatoric modulus)
    parameters:
      - {name: g, set: "fe_bodies[finger].material.prony", value: "[{g: {value}, tau_s: 0.05}]",
         baseline: 0, min: 0, max: 0.4}
    truth:
      doc: two Prony terms (tau 0.02 s and 0.1 s, 60 / 40 of g) where the library fits one at 0.05 s
      set: "fe_bodies[finger].material.prony"
      value: '[{g: "${0.6 * {value}}", tau_s: 0.02}, {g: "${0.4 * {value}}", tau_s: 0.1}]'
      min: 0.05
      max: 0.3
  - name: root_compliance
    doc: the root mount gives a little (the root face on a rotational spring of compliance c = 1 / k_rot)
    parameters:
      - {name: c, set: "fe_bodies[finger].constraints.elastic",
         value: '[{node_set: root, k_N_m: 1.0e6, k_rot_N_m_rad: "${1 / {value}}"}]',
         baseline: 0, min: 0, max: 2}
    with:
      "fe_bodies[finger].constraints.fixed": []
    truth:
      doc: the root mount gives in translation too (k 3e5 N/m where the library holds 1e6) with rotational compliance c
      set: "fe_bodies[finger].constraints.elastic"
      value: '[{node_set: root, k_N_m: 3.0e5, k_rot_N_m_rad: "${1 / {value}}"}]'
      min: 0.3
      max: 1.5
      with: {"fe_bodies[finger].constraints.fixed": []}
  - name: sensor_lowpass
    doc: the tip sensor smooths the signal (a first-order low-pass of time constant tau)
    parameters:
      - {name: tau, set: "probes[tip].sensor.low_pass_hz", value: "${1 / (2 * pi * {value})}",
         baseline: 0, min: 0, max: 0.005}
    truth: {doc: two first-order low-passes in cascade (each tau / 2) on the written record, post: lowpass2,
            min: 0.001, max: 0.005}

# How `cosim blind make` builds synthetic records of this rig (template:
# data/finger/blind_template/records.yaml): the truth model is the finger with 37
# elements along it (SM-A has 29: never the mesh the diagnosis fits), E and alpha drawn within
# 10% of the calibration's start, noise 2 um (a laser displacement sensor's).
blind:
  set: {"fe_bodies[finger].mesh.finger.divisions_length": 37}
  calibrate_spread: 0.1
  noise_m: 2.0e-6
  shares: {none: 0.15, out_of_library: 0.15}
  out_of_library:
    - {name: second_resonance, doc: a 90 Hz ring from 10 ms (the test stand's own mode),
       post: resonance, f_hz: 90, zeta: 0.02, onset_s: 0.01, min: 2.0e-5, max: 6.0e-5}
    - {name: sensor_drift, doc: the sensor's reading creeps (thermal drift of the mount),
       post: drift, min: 2.0e-5, max: 6.0e-5}
