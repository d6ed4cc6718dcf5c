# The paper's finger impulse test (Sec. III, Fig. 8) as a scene: a 4.5-in SM-A finger
# (Table 5: 5 x 5 section, 29 axial hexes) clamped at its root, with the sensor magnet
# (4 mm radius x 1.65 mm NdFeB, 0.62 g) as a point mass on the tip centre node.
#
# The "strike": scene files have no impulse-loading key, so the blow is modelled as an
# initial velocity of the whole finger, -0.15 m/s along y (the bending direction); the
# clamped root nodes start at rest. That momentum, 0.033 kg x 0.15 m/s = 0.005 N s, is
# the impulse `cosim impulse` applies as a 1 ms half-sine tip pulse by default, but it
# is spread over the finger instead of concentrated at the tip, so the response is
# mostly the first bending mode (12.6 Hz) with less of the higher modes. For the
# tip-pulse version use `cosim impulse --length-in 4.5`.
#
# Damping: alpha = 180 1/s (the paper's value above alpha_cr = 160 1/s, Table 6):
# the tip should return without overshooting.
#
#   cosim run scenes/finger_impulse_4p5in.yaml --out out/finger_impulse --json
#   cosim run scenes/finger_impulse_4p5in.yaml --set fe_bodies.0.damping.alpha=40
description: clamped 4.5-in SM-A finger with a tip magnet, struck by an initial velocity (-y)

simulation:
  end_time_s: 0.3
  gravity: [0, 0, 0]       # the bench test is horizontal: bending in y, gravity along z is left out

fe_bodies:
  - name: finger
    mesh:
      finger: {model: SM-A, length_m: 0.1143}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    damping: {alpha: 180}
    constraints:
      fixed: [root]
    point_masses:
      - {node_set: tip_center, mass_kg: 6.22e-4}
    initial_velocity_m_s: [0, -0.15, 0]

probes:
  - {name: tip, kind: finger_tip, body: finger}
  - {name: stress, kind: max_stress, body: finger}
  - {name: energy, kind: energies}

output:
  every_s: 1.0e-4
  fields: {every_s: 0.01, format: xdmf}
  plots: false
