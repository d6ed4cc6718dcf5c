# The paper's modal study (Sec. III, Fig. 7) on our simplified finger: an 8-in
# (0.2032 m) SM-A-type finger (constant elliptical section, semi-axes 7.6 mm in the
# bending direction y and 12 mm in z; 5 x 5 section by round(203.2 / 3.93) = 52 axial
# hexes) clamped at its root, without the tip magnet (the paper's modal model has none).
#
#   cosim modal --scene scenes/finger_modal_8in.yaml --modes 10
#   cosim modal --scene scenes/finger_modal_8in.yaml --set fe_bodies.0.mesh.finger.model=SM-B
#   cosim run scenes/finger_modal_8in.yaml --out out/finger_8in    # free vibration, 0.5 s
#
# The run starts the finger with a uniform -0.05 m/s in y and no damping beyond the
# paper's 8-in alpha = 7.5 1/s (Table 6: underdamped), so the tip rings in its first
# bending mode.
description: clamped 8-in SM-A finger for modal analysis (paper Fig. 7)

simulation:
  end_time_s: 0.5
  gravity: [0, 0, 0]

fe_bodies:
  - name: finger
    mesh:
      finger: {model: SM-A, length_m: 0.2032}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    damping: {alpha: 7.5}
    constraints:
      fixed: [root]
    initial_velocity_m_s: [0, -0.05, 0]

probes:
  - {name: tip, kind: finger_tip, body: finger}
  - {name: energy, kind: energies}

output:
  every_s: 1.0e-4
  plots: false
