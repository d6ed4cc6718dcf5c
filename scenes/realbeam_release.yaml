# The real beam of scenes/realbeam.yaml held straight by a support that lets go slowly:
# every node but the clamp face's (x > -0.1) is held until 0.05 s, and the support's
# reaction (the beam's weight, 0.8975 N on the held nodes: the `release_reaction_N` of
# the run's --json summary) then fades out over release.duration_s = 50 ms as
# (1 + cos(pi tau / T)) / 2 (fe/supports.hpp). The beam thus feels its weight with a
# half-cosine rise instead of at once (simulation.gravity_history {shape: cosine} gives
# the same load on a free beam).
#
# What it does to the ring-down: the sag and the frequency are the baseline's, the
# first overshoot is smaller. A one-mode beam's residual amplitude after a half-cosine
# rise of T is |cos(w T / 2)| / |1 - (w T / pi)^2| of the instant release's: 0.876 for
# f1 = 7.54 Hz, T = 50 ms. Measured (marker m0's z, 2 s undamped, alpha = 0, this mesh):
#   baseline realbeam.yaml:   static sag 6.48 mm, f1 7.543 Hz, first peak 13.12 mm
#                             (6.65 mm past the sag)
#   this scene (T = 50 ms):   static sag 6.47 mm, f1 7.546 Hz, first peak 12.25 mm
#                             (5.78 mm past the sag: 0.871 of the baseline's overshoot)
# A record whose first overshoot is short of the model's by about this much points to
# a slow release rather than to more damping (which would also shorten the later peaks).
#
#   cosim run scenes/realbeam_release.yaml --out out/realbeam_release
#   cosim run scenes/realbeam_release.yaml --set release.duration_s=0.1 --out out/release100
description: the real beam held straight by a support that lets go over 50 ms (half-cosine), under gravity (rig effect)

parameters:
  load.mass_kg: 0.0        # weight on the free end (kg): 0 gravity case, 0.052 load52
  release.duration_s: 0.05 # the support's let-go time T (s); 0 = the baseline's instant release

simulation:
  end_time_s: 4.5
  gravity: [0, 0, -9.81]

fe_bodies:
  - name: beam
    mesh:
      box: {lengths_m: [0.1, 0.03, 0.03], divisions: [10, 3, 3], origin_m: [-0.1, 0, 0]}
    material: {model: neo-hookean, E: 263824, nu: 0.499, rho: 1070}
    damping: {alpha: 0}
    constraints:
      fixed: ["x<=-0.1"]
      # Every node but the clamp face's held until 0.05 s, its reaction then faded out
      # over release.duration_s as (1 + cos(pi tau / T)) / 2.
      release:
        - {node_set: "x>-0.1", start_s: 0.05, duration_s: "${release.duration_s}"}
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
