# A rubber box dropped onto a static ground plane (a quick end-to-end scene).
#
# The box is 20 x 10 x 20 mm (4 x 2 x 4 one-point hexes with hourglass control),
# paper rubber (Neo-Hookean, E 6.1 MPa, nu 0.49, rho 1000 kg/m^3: 4 g), released at
# rest 2 mm above the plane y = 0 under gravity -Y. Mass-proportional damping
# (alpha = 300 1/s, acting on absolute velocities, i.e. also as air drag) and contact
# damping (zeta_c = 0.5) let it settle on the plane within the 0.2 s run; Coulomb
# friction 0.4 / 0.3 holds it (friction_convention stick_slip, the default: mu_s while
# sticking and inside the 3 mm/s stick band, mu_d while sliding). At rest its centre
# sits at y = 5 mm (half its height; the self-weight compression and the penalty
# penetration are below a micrometre).
#
#   cosim run scenes/block_drop.yaml --out out/block_drop --json
#   cosim run scenes/block_drop.yaml --set fe_bodies.0.damping.alpha=100
description: rubber box dropped on a static plane with friction (gravity -Y, 0.2 s)

simulation:
  end_time_s: 0.2
  gravity: [0, -9.81, 0]

fe_bodies:
  - name: box
    mesh:
      box:
        lengths_m: [0.02, 0.01, 0.02]
        divisions: [4, 2, 4]
        origin_m: [-0.01, 0.0, -0.01]   # local frame: bottom face at y = 0
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    hourglass: {stiffness: 1.0}
    damping: {alpha: 300}
    placement:
      translation_m: [0, 0.002, 0]      # released 2 mm above the ground

rigid_bodies:
  - name: ground
    type: static
    shape:
      plane: {}                         # y = 0, solid below

contacts:
  - pair: [box, ground]
    mu_static: 0.4
    mu_dynamic: 0.3
    penalty_scale: 0.1
    damping_ratio: 0.5

probes:
  - {name: box_center, kind: body_center, body: box}
  - {name: top_corner, kind: point, body: box, nearest_to_m: [0.01, 0.01, 0.01]}
  - {name: ground_force, kind: contact_force, pair: [box, ground]}
  - {name: box_stress, kind: max_stress, body: box}
  - {name: energy, kind: energies}

output:
  every_s: 1.0e-3
  plots: false
