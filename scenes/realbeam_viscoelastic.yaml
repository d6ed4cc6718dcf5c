# The real-beam rig (scenes/realbeam.yaml; data/realbeam) with a viscoelastic beam: a
# Prony series on the silicone's isochoric stress (material.prony; Simo 1987, as
# LS-DYNA's MAT_077), E the instantaneous modulus. Two terms, set by hand to show the
# two things the measured record has and Rayleigh damping cannot give (not fitted):
#  - g = 0.15, tau = 0.02 s: a branch whose loss peaks near the ring-down (w tau = 1
#    at 8 Hz), so the damping ratio varies much less with frequency than mass-
#    proportional damping's zeta ~ 1 / w (loss factor 0.082 at the gravity case's
#    7.6 Hz, 0.072 at the 52 g case's 4.3 Hz; zeta about half of it);
#  - g = 0.04, tau = 1.5 s: a slow relaxation, the creep of the mean position after the
#    ring-down (the record sinks by about 3% between 0.3 s and 4.5 s).
# The long-term modulus is (1 - 0.19) E. Compare with the elastic beam:
#
#   cosim run scenes/realbeam_viscoelastic.yaml --out out/realbeam_ve
#   cosim run scenes/realbeam.yaml --out out/realbeam
#
description: the real-beam rig (scenes/realbeam.yaml) with a viscoelastic (Prony series) beam

parameters:
  load.mass_kg: 0.0        # weight on the free end (kg): 0 gravity case, 0.052 load52

simulation:
  end_time_s: 4.5
  gravity: [0, 0, -9.81]

fe_bodies:
  - name: beam
    mesh:
      box: {lengths_m: [0.1, 0.03, 0.03], divisions: [10, 3, 3], origin_m: [-0.1, 0, 0]}
    material:
      model: neo-hookean
      E: 263824          # instantaneous
      nu: 0.499
      rho: 1070
      prony:
        - {g: 0.15, tau_s: 0.02}
        - {g: 0.04, tau_s: 1.5}
    damping: {alpha: 0}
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
