# The paper's finger impulse test (Sec. III, Fig. 8, Table 6) as a scene: a 6-in
# (0.1524 m) SM-A-type finger (constant elliptical section, semi-axes 7.6 mm in the bending
# direction y and 12 mm; the SM-A recipe: 5 x 5 section, about 3.9 mm axial hexes, here
# 39 along the length) clamped at its root, with the sensor magnet (4 mm radius x
# 1.65 mm NdFeB, 0.62 g) as a point mass on the tip centre node. First bending mode
# with the magnet: about 7.1 Hz.
#
# The strike: a half-sine tip pulse of 0.005 N s over 1 ms on the tip centre node along
# -y (fe_bodies[].loads, as `cosim impulse`); parameters strike.* switch it to an initial
# velocity of the whole finger (strike.impulse_N_s=0, strike.velocity_m_s=0.15), which
# excites the first bending mode only. alpha_cr is the same for both (154.8 1/s for
# the 4.5-in finger): with mass-proportional damping every mode decays at alpha / 2.
#
# Damping: alpha = 15 1/s, the paper's identified value for this length (Table 6:
# alpha_cr = 90 1/s, underdamped).
#
#   cosim run scenes/finger_impulse_6in.yaml --out out/finger_impulse_6in --json
#   cosim damping critical --scene scenes/finger_impulse_6in.yaml --json
description: clamped 6-in SM-A finger with a tip magnet, struck at the tip (-y)

parameters:
  # The strike: a 1 ms half-sine pulse of 0.005 N s on the tip centre node along -y
  # (as `cosim impulse`), or, with strike.impulse_N_s=0 and strike.velocity_m_s=0.15, an
  # initial velocity of the whole finger (which excites the first mode only).
  strike.impulse_N_s: 0.005
  strike.duration_s: 1.0e-3
  strike.velocity_m_s: 0.0

simulation:
  end_time_s: 0.6
  gravity: [0, 0, 0]       # the bench test is horizontal: bending in y, gravity along z is left out

fe_bodies:
  - name: finger
    mesh:
      finger: {model: SM-A, length_m: 0.1524}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    damping: {alpha: 15}
    constraints:
      fixed: [root]
    point_masses:
      - {node_set: tip_center, mass_kg: 6.22e-4}
    loads:
      - {node_set: tip_center, impulse_N_s: [0, "${-strike.impulse_N_s}", 0], duration_s: "${strike.duration_s}"}
    initial_velocity_m_s: [0, "${-strike.velocity_m_s}", 0]

probes:
  - {name: tip, kind: finger_tip, body: finger}
  - {name: stress, kind: max_stress, body: finger}
  - {name: energy, kind: energies}

output:
  every_s: 1.0e-4
  fields: {every_s: 0.01, format: xdmf}
  plots: false
