# COMPLIANT_HEADER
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
