# The real-beam rig (scenes/realbeam.yaml; data/realbeam) with frequency-range damping
# instead of mass-proportional damping: a damping ratio of 0.05 held nearly constant
# from 2 to 40 Hz (damping.frequency_range; a fitted relaxation series on the stress,
# fe/frequency_range_damping.hpp). The gravity case (7.6 Hz) and the 52 g case (4.3 Hz)
# then ring down with the same zeta, as the rig does more nearly (measured 0.049 and
# 0.062) than alpha (zeta ~ 1 / f: 0.068 and 0.119 with the fitted alpha = 6.5 1/s).
# The value is set by hand, not fitted.
#
#   cosim run scenes/realbeam_frequency_range.yaml --out out/realbeam_fr
#   cosim run scenes/realbeam_frequency_range.yaml --set load.mass_kg=0.052 --out out/realbeam_fr52
#
description: the real-beam rig (scenes/realbeam.yaml) with frequency-range damping (zeta 0.05, 2-40 Hz)

parameters:
  load.mass_kg: 0.0        # weight on the free end (kg): 0 gravity case, 0.052 load52

simulation:
  end_time_s: 4.5
  gravity: [0, 0, -9.81]

fe_bodies:
  - name: beam
    mesh:
      box: {lengths_m: [0.1, 0.03, 0.03], divisions: [10, 3, 3], origin_m: [-0.1, 0, 0]}
    material: {model: neo-hookean, E: 263824, nu: 0.499, rho: 1070}
    damping:
      alpha: 0
      frequency_range: {zeta: 0.05, f_low_hz: 2, f_high_hz: 40}
    constraints:
      fixed: ["x<=-0.1"]
    point_masses:
      - {node_set: "x>=0", mass_kg: "${load.mass_kg}"}

# The markers' nominal positions (m, beam frame); each probe is the mesh node nearest
# to its marker (markers stand a few mm off the surface).
probes:
  - {name: m0, kind: point, body: beam, nearest_to_m: [0, 0.015, 0.036]}
  - {name: m1, kind: point, body: beam, nearest_to_m: [0, -0.006, 0.024]}
  - {name: m2, kind: point, body: beam, nearest_to_m: [0, 0.036, 0.006]}
  - {name: m3, kind: point, body: beam, nearest_to_m: [-0.094, -0.01, -0.001]}
  - {name: m4, kind: point, body: beam, nearest_to_m: [-0.094, 0.04, 0.0275]}
  - {name: m5, kind: point, body: beam, nearest_to_m: [-0.094, 0.04, 0]}

output:
  every_s: 1.0e-3
  plots: false
