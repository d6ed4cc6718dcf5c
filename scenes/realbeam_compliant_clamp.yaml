# The real beam of scenes/realbeam.yaml on a clamp that gives a little: the clamp face
# (x = -0.1) is not fixed but tied to the ground by an elastic support (fe/supports.hpp),
# its tributary-area-weighted mean translation on k = 1e5 N/m (stiff: P / k = 0.01 mm)
# and its mean rotation on k_rot = clamp.k_rot_N_m_rad = 1.78 N m/rad = 10 EI / L
# (EI = E a^4 / 12 = 0.0178 N m^2). Released under gravity at t = 0 like the baseline.
#
# What it does to the ring-down: more sag and a lower frequency, the same overshoot
# ratio (the springs are undamped). Euler-Bernoulli with a rotational root spring,
# R = k_rot L / EI = 10: tip sag 1 + 4 / R = 1.40 times, f1 (lambda / 1.8751)^2 = 0.844
# times the clamped beam's. Measured (marker m0's z, 2 s undamped, alpha = 0, this mesh):
#   baseline realbeam.yaml:  static sag 6.48 mm, f1 7.543 Hz, first peak 13.12 mm
#   this scene:              static sag 10.07 mm (1.55x), f1 6.065 Hz (0.804x),
#                            first peak 20.20 mm (10.13 mm past the sag, 1.01 of it)
# The stubby beam (L / a = 3.3) departs from Euler-Bernoulli: the coupling leaves the
# clamp face free to warp and shear near the root adds to the bending. A record with a
# lower frequency AND a larger sag than the model, at the same E, points to the clamp.
#
#   cosim run scenes/realbeam_compliant_clamp.yaml --out out/realbeam_compliant_clamp
#   cosim run scenes/realbeam_compliant_clamp.yaml --set clamp.k_rot_N_m_rad=5 --out out/clamp5
description: the real beam on a clamp that gives a little (elastic root, k_rot stated), released under gravity (rig effect)

parameters:
  load.mass_kg: 0.0        # weight on the free end (kg): 0 gravity case, 0.052 load52
  clamp.k_rot_N_m_rad: 1.78  # the clamp's rotational stiffness (N m/rad): 10 EI / L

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
      # The clamp face on springs instead of fixed: its mean translation on k, its mean
      # rotation on k_rot (tributary-area weights over the face).
      elastic:
        - {node_set: "x<=-0.1", k_N_m: 1.0e5, k_rot_N_m_rad: "${clamp.k_rot_N_m_rad}"}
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
