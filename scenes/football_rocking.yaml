description: >-
  The grasp's deformable football (lbts.yaml: half ellipsoid 244 x 132 x 132 mm, 500
  hexes, rubber E 6.1 MPa, nu 0.49, 0.425 kg, the grasp's Prony damping) set down on a
  static plane tilted by 8 degrees about its short axis, as the fingers leave it after
  release: it lands and rocks about its contact line (a 0.45 s rocking period).
  Rolling resistance on the contact (the grasp's eta = 8 mm) stops the rocking within
  its first swing: the plane carries the weight within 2% from 0.25 s on (to 1e-3 from
  0.4 s). Without it (--set football.rolling_resistance_m=0) the football still rocks
  at 1 s (force 1.2 to 3.3 N, its centre swinging 15 mm) and loses a few percent a
  cycle only (README: Starting from rest).
parameters:
  football.a_m: 0.122
  football.b_m: 0.066
  football.mass_kg: 0.425
  football.rho: ${football.mass_kg / (4 / 3 * pi * football.a_m * football.b_m * football.b_m)}
  football.divisions: 10
  football.prony_g: 0.5           # the grasp's Prony term (lbts.yaml, reading 8)
  football.prony_tau_s: 0.002
  football.rolling_resistance_m: 0.008   # the grasp's (lbts.yaml, reading 9)
  tilt.angle_deg: 8
  tilt.gap_m: 0.002               # lowest point above the plane at t = 0
simulation:
  end_time_s: 1.5
  gravity: [0, -9.80665, 0]
fe_bodies:
  - name: football
    mesh: {ellipsoid: {semi_axes_m: ["${football.a_m}", "${football.b_m}", "${football.b_m}"],
                       divisions: "${football.divisions}", half: "-z"}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: "${football.rho}",
               prony: [{g: "${football.prony_g}", tau_s: "${football.prony_tau_s}"}]}
    # the centre at the height where the tilted ellipse's lowest point is tilt.gap_m up
    placement:
      rotation: {axis: [0, 0, 1], angle_deg: "${tilt.angle_deg}"}
      translation_m: [0, "${sqrt((football.a_m * sin(tilt.angle_deg * pi / 180))^2 + (football.b_m * cos(tilt.angle_deg * pi / 180))^2) + tilt.gap_m}", 0]
    constraints:
      symmetry_planes: [{normal: z, at_m: 0, tolerance_m: 1.0e-6}]
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
contacts:
  - {name: ground, pair: [football, ground], mu_static: 0.4, mu_dynamic: 0.3,
     rolling_resistance_m: "${football.rolling_resistance_m}"}
probes:
  - {name: football, kind: body_center, body: football}
  - {name: contact_ground, kind: contact_force, pair: [football, ground]}
  - {name: energy, kind: energies}
analysis:
  # at rest: the plane carries the football's weight within 2%
  rest: {body: football, support: ground, tolerance: 0.02}
output:
  every_s: 5.0e-4
  plots: false
