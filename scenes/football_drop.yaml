description: >-
  The grasp's deformable football (lbts.yaml: half ellipsoid 244 x 132 x 132 mm, 500
  hexes, rubber E 6.1 MPa, nu 0.49, 0.425 kg, the same damping) dropped from 20 mm onto a
  static plane: how long it takes to come to rest (README: Starting from rest)
parameters:
  football.a_m: 0.122
  football.b_m: 0.066
  football.mass_kg: 0.425
  football.rho: ${football.mass_kg / (4 / 3 * pi * football.a_m * football.b_m * football.b_m)}
  football.divisions: 10
  football.alpha: 0               # the grasp's value (lbts.yaml); relative to its own rigid motion
  football.contact_damping: 0.0   # the grasp's football-pallet contact has none
  football.prony_g: 0.5           # the grasp's Prony term (lbts.yaml, reading 8)
  football.prony_tau_s: 0.002
  drop.height_m: 0.02
simulation:
  end_time_s: 1.0
  gravity: [0, -9.80665, 0]
fe_bodies:
  - name: football
    mesh: {ellipsoid: {semi_axes_m: ["${football.a_m}", "${football.b_m}", "${football.b_m}"],
                       divisions: "${football.divisions}", half: "-z"}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: "${football.rho}",
               prony: [{g: "${football.prony_g}", tau_s: "${football.prony_tau_s}"}]}
    damping: {alpha: "${football.alpha}", alpha_relative_to: self}
    placement: {translation_m: [0, "${football.b_m + drop.height_m}", 0]}
    constraints:
      symmetry_planes: [{normal: z, at_m: 0, tolerance_m: 1.0e-6}]
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
contacts:
  - {name: ground, pair: [football, ground], mu_static: 0.4, mu_dynamic: 0.3,
     damping_ratio: "${football.contact_damping}"}
probes:
  - {name: football, kind: body_center, body: football}
  - {name: contact_ground, kind: contact_force, pair: [football, ground]}
  - {name: energy, kind: energies}
output:
  every_s: 5.0e-4
  plots: false
