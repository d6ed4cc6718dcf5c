# The paper's live-bird transfer grasp (Sec. IV, Tables 4, 7 and 8): a football on a
# conveyor pallet is swept up by the compliant fingers A to E of a hand (a drum turning
# about the vertical), lifted for about a second and put down again. Half-symmetric:
# one hand and the symmetry plane z = 0.184 m through the conveyor centre line.
#
#   cosim run scenes/lbts.yaml --out out/lbts --json
#   cosim run scenes/lbts.yaml --set football.model=rigid      # rigid (Bullet) football
#   cosim run scenes/lbts.yaml --set A.model=SM-B --set hand.rpm=25
#
# Units SI, angles in degrees, Y up (gravity -Y), the conveyor runs along -X.
#
# The paper's figures are missing and its text leaves the geometry open, so these are
# our readings; each is a parameter below (README "The grasp scene" says why):
#  1. Drum axis at world (X, Z) = (0, 0). The finger heights h_f of Table 4 are world
#     Y: 76.2 = 50.8 + 25.4 mm (A, B one inch above the football's centre height),
#     25.4 (C, E one inch below) and 19 (D). Then the short fingers' reach, drum
#     radius 108 + length 76 = 184 mm, is exactly the centre line Z = 184 mm, and the
#     long ones (83 + 114 = 197 mm) overlap it by 13 mm.
#  2. Table 4 "angle about global Y" is each finger's azimuth on the drum, measured
#     from the drum's reference direction. The hand turns clockwise seen from above
#     (about -Y), so its fingers sweep in towards the centre line and then along -X
#     with the football; the negative angles (A, C) lead. The hand's initial position
#     (the paper's Fig. 6a) is not given: the reference direction starts 35 degrees
#     from +X, away from the conveyor, so that with Table 7's start time the first
#     finger (C) reaches the football's side just after the pallet slows down (1.19 s).
#     Earlier, the football still runs at 0.457 m/s, faster than the fingers, and their
#     friction stops it (at 0 degrees they meet its front end; at 30 it falls off the
#     pallet's back); at 45 they strike its back and push it off the front.
#  3. "Finger x-axis" is a twist about the finger's own axis and "finger z-axis" an
#     elevation (positive up), applied in that order to a finger whose thin (bending)
#     direction is horizontal: the fingers bend as they sweep and carry the weight on
#     their stiff direction. Then the azimuth about global Y.
#  4. Hands at 20 rpm from t = 0.75 s (Table 7; the text says they start when the
#     pallet slows down at X = 0.142 m, which Table 7 puts at t = 1.19 s: the two
#     disagree and we follow Table 7). Pallet at 0.457 m/s until 1.19 s, then 0.254
#     m/s, step commands as in the paper; the football starts with the pallet's speed.
#  5. Football: an ellipsoid 244 x 132 x 132 mm with its long axis along the conveyor,
#     0.425 kg, resting on the pallet (its centre 50.8 mm up, so the pallet's top is at
#     Y = -15.2 mm). Its density is mass / volume = 191 kg/m^3 (assumption 1 of the
#     paper; its Table 8 prints 275, which would make it 0.61 kg). The half model
#     carries half of it: the rigid body 0.2125 kg with uz, rx, ry locked; the FE body
#     the half ellipsoid z <= 0 (500 hexes) with the symmetry plane.
#  6. Pallet: a kinematic box 200 x 50 mm (5 mm thick) centred under the football
#     (pallet.offset_x_m moves it along X); drums:
#     kinematic cylinders, r = 83 mm at the A/B height and 108 mm at C/D/E; a static
#     floor 25 mm under the pallet's top catches a football that misses the pallet.
#  7. Damping: alpha = 180 1/s for the 4.5-in fingers A, B and 600 1/s for the 3-in
#     fingers C, D, E (Table 6's identified values), relative to the drum's rigid
#     motion so that it damps bending, not the carried motion.
description: >-
  Live-bird transfer grasp (paper Sec. IV): half-symmetric hand with fingers A-E on a
  drum at 20 rpm from 0.75 s, football on a pallet at 0.457 / 0.254 m/s, 3 s

parameters:
  football.model: deformable      # deformable (FE, 500 hexes) | rigid (Bullet)
  finger.model: SM-A              # default finger model: SM-A | SM-B | SM-C | DM
  # The fingers' section grid: graded (the recipe's boundary, the inner rings graded: the
  # smallest cell's step 1.24 times the elliptical grid's, the grasp within 1% of it,
  # README) or elliptical-grid (the recipes' own, as Table 5 is reproduced).
  finger.section_map: graded
  A.model: ${finger.model}
  B.model: ${finger.model}
  C.model: ${finger.model}
  D.model: ${finger.model}
  E.model: ${finger.model}
  # hand (reading 1, 2, 4)
  hand.axis_x_m: 0.0
  hand.axis_z_m: 0.0
  hand.height_origin_m: 0.0       # h_f is measured from this Y
  hand.initial_angle_deg: 35.0    # drum reference direction at t = 0, from +X (reading 2)
  hand.start_s: 0.75
  hand.rpm: 20
  finger.base_twist_deg: 90       # local y (thin, bending) horizontal (reading 3)
  # Table 4
  A.length_m: 0.1143
  B.length_m: 0.1143
  C.length_m: 0.0762
  D.length_m: 0.0762
  E.length_m: 0.0762
  A.radius_m: 0.083
  B.radius_m: 0.083
  C.radius_m: 0.108
  D.radius_m: 0.108
  E.radius_m: 0.108
  A.height_m: 0.0762
  B.height_m: 0.0762
  C.height_m: 0.0254
  D.height_m: 0.019
  E.height_m: 0.0254
  A.angle_deg: -11.25
  B.angle_deg: 11.25
  C.angle_deg: -22.5
  D.angle_deg: 0.0
  E.angle_deg: 22.5
  A.twist_deg: 45
  B.twist_deg: -45
  C.twist_deg: -45
  D.twist_deg: 0
  E.twist_deg: 45
  A.pitch_deg: 10
  B.pitch_deg: 10
  C.pitch_deg: -2.5
  D.pitch_deg: -10
  E.pitch_deg: -2.5
  # Table 6 identified damping (reading 7)
  finger.alpha_4p5in: 180
  finger.alpha_3in: 600
  # football (reading 5)
  football.x_m: 0.6855
  football.y_m: 0.0508
  football.z_m: 0.184
  football.a_m: 0.122
  football.b_m: 0.066
  football.mass_kg: 0.425
  football.rho: ${football.mass_kg / (4 / 3 * pi * football.a_m * football.b_m * football.b_m)}
  football.E: 6.1e6
  football.nu: 0.49
  # Football damping (reading 8): the rubber's own loss, a Prony term on its isochoric
  # stress (material.prony, fe/viscoelastic.hpp; E stays the instantaneous modulus, so
  # the step does not change). g = 0.5 relaxes the shear modulus to half and gives the
  # largest loss, tan(delta) = g / (2 sqrt(1 - g)) = 0.35, at w tau = 1 / sqrt(1 - g): with
  # tau = 2 ms that is the 5 to 10 ms impact of the football on the pallet. Our reading,
  # not the paper's (it gives no damping for the football). Mass damping cannot do it:
  # alpha = 480 1/s relative to the ball's own rigid motion (alpha_relative_to: self)
  # took 5% of the energy per bounce in scenes/football_drop.yaml, since the bounce
  # stores its energy in the small contact zone; against the ground it would drag the
  # ball off the moving pallet. alpha stays available, relative to the ball's own motion.
  # --set football.prony_g=0 gives the undamped football of the earlier grasp results.
  football.prony_g: 0.5
  football.prony_tau_s: 0.002
  # Rolling resistance on the pallet (reading 9, coupling/rolling_resistance.cpp): set
  # down tilted after release, the football rocks about its contact line with a 0.46 s
  # period; the Prony term (tuned to the 5 to 10 ms impact) takes 7% a cycle of that
  # and contact damping nothing (README: Starting from rest). A viscoelastic body rolls
  # against a moment eta N with eta of the order of the loss tangent times the contact
  # half-length (K. L. Johnson, Contact Mechanics, 1985, sec. 9.2): tan(delta) 0.35 of
  # reading 8 and a 20 to 25 mm half-length give eta = 8 mm. Our reading, not the
  # paper's. 0 gives the earlier contact exactly.
  football.rolling_resistance_m: 0.008
  football.alpha: 0
  football.divisions: 10
  # The football's mesh: the cube grid graded shell by shell (map: shells) instead of
  # Nowell's map of every point (nowell), whose corner cells set a 1.62 us step; the
  # surface is the same, the step 4.5 us (the fingers'), the grasp within 5% (README).
  football.mesh_map: shells
  football.rigid_damping: 0.5     # rigid football: contact damping ratio on the pallet (its only damping)
  # conveyor (reading 4, 6)
  pallet.speed_1_m_s: 0.457
  pallet.slowdown_s: 1.19
  pallet.speed_2_m_s: 0.254
  pallet.top_m: ${football.y_m - football.b_m}
  pallet.offset_x_m: 0.0          # pallet centre minus football centre along X at t = 0
  # Friction law (every contact): friction_convention stick_slip, the default: mu_s =
  # 0.4 while a contact sticks (and inside the 3 mm/s stick band), mu_d = 0.3 while it
  # slides (decay 0). The paper gives the two values as a static / dynamic pair; with
  # LS-DYNA's convention (friction_convention: lsdyna, DC = 0) the coefficient would be
  # FS = 0.4 in sliding too and the stated 0.3 would never act.
  friction.static: 0.4
  friction.dynamic: 0.3

simulation:
  end_time_s: 3.0
  dt_scale: 0.9
  # Start from rest (README: Starting from rest): the football settles onto the pallet
  # and the fingers sag under gravity in damped pseudo-time before t = 0; alpha = 2 w of
  # the football's bounce (critical), the tolerance LS-DYNA's default DRTOL. It adds
  # 0.22 s of pseudo-time (134 k steps) before every grasp; --set
  # simulation.equilibrium.enabled=false drops the football onto the pallet at t = 0.
  equilibrium: {enabled: true, max_time_s: 0.5, damping_alpha: 440, kinetic_energy_tolerance: 1.0e-3,
                hold_time_s: 0.01}

fe_bodies:
  # ---- fingers: root at the drum surface, attached to the drum ----
  - name: finger_A
    mesh: {finger: {model: "${A.model}", length_m: "${A.length_m}", section_map: "${finger.section_map}"}}
    damping: {alpha: "${finger.alpha_4p5in}"}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: "${finger.base_twist_deg + A.twist_deg}"}
        - {axis: [0, 0, 1], angle_deg: "${A.pitch_deg}"}
        - {axis: [0, 1, 0], angle_deg: "${hand.initial_angle_deg + A.angle_deg}"}
      translation_m:
        - "${hand.axis_x_m + A.radius_m * cos((hand.initial_angle_deg + A.angle_deg) * pi / 180)}"
        - "${hand.height_origin_m + A.height_m}"
        - "${hand.axis_z_m - A.radius_m * sin((hand.initial_angle_deg + A.angle_deg) * pi / 180)}"
    attach_to: {body: drum_upper, node_set: root}
  - name: finger_B
    mesh: {finger: {model: "${B.model}", length_m: "${B.length_m}", section_map: "${finger.section_map}"}}
    damping: {alpha: "${finger.alpha_4p5in}"}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: "${finger.base_twist_deg + B.twist_deg}"}
        - {axis: [0, 0, 1], angle_deg: "${B.pitch_deg}"}
        - {axis: [0, 1, 0], angle_deg: "${hand.initial_angle_deg + B.angle_deg}"}
      translation_m:
        - "${hand.axis_x_m + B.radius_m * cos((hand.initial_angle_deg + B.angle_deg) * pi / 180)}"
        - "${hand.height_origin_m + B.height_m}"
        - "${hand.axis_z_m - B.radius_m * sin((hand.initial_angle_deg + B.angle_deg) * pi / 180)}"
    attach_to: {body: drum_upper, node_set: root}
  - name: finger_C
    mesh: {finger: {model: "${C.model}", length_m: "${C.length_m}", section_map: "${finger.section_map}"}}
    damping: {alpha: "${finger.alpha_3in}"}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: "${finger.base_twist_deg + C.twist_deg}"}
        - {axis: [0, 0, 1], angle_deg: "${C.pitch_deg}"}
        - {axis: [0, 1, 0], angle_deg: "${hand.initial_angle_deg + C.angle_deg}"}
      translation_m:
        - "${hand.axis_x_m + C.radius_m * cos((hand.initial_angle_deg + C.angle_deg) * pi / 180)}"
        - "${hand.height_origin_m + C.height_m}"
        - "${hand.axis_z_m - C.radius_m * sin((hand.initial_angle_deg + C.angle_deg) * pi / 180)}"
    attach_to: {body: drum_lower, node_set: root}
  - name: finger_D
    mesh: {finger: {model: "${D.model}", length_m: "${D.length_m}", section_map: "${finger.section_map}"}}
    damping: {alpha: "${finger.alpha_3in}"}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: "${finger.base_twist_deg + D.twist_deg}"}
        - {axis: [0, 0, 1], angle_deg: "${D.pitch_deg}"}
        - {axis: [0, 1, 0], angle_deg: "${hand.initial_angle_deg + D.angle_deg}"}
      translation_m:
        - "${hand.axis_x_m + D.radius_m * cos((hand.initial_angle_deg + D.angle_deg) * pi / 180)}"
        - "${hand.height_origin_m + D.height_m}"
        - "${hand.axis_z_m - D.radius_m * sin((hand.initial_angle_deg + D.angle_deg) * pi / 180)}"
    attach_to: {body: drum_lower, node_set: root}
  - name: finger_E
    mesh: {finger: {model: "${E.model}", length_m: "${E.length_m}", section_map: "${finger.section_map}"}}
    damping: {alpha: "${finger.alpha_3in}"}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: "${finger.base_twist_deg + E.twist_deg}"}
        - {axis: [0, 0, 1], angle_deg: "${E.pitch_deg}"}
        - {axis: [0, 1, 0], angle_deg: "${hand.initial_angle_deg + E.angle_deg}"}
      translation_m:
        - "${hand.axis_x_m + E.radius_m * cos((hand.initial_angle_deg + E.angle_deg) * pi / 180)}"
        - "${hand.height_origin_m + E.height_m}"
        - "${hand.axis_z_m - E.radius_m * sin((hand.initial_angle_deg + E.angle_deg) * pi / 180)}"
    attach_to: {body: drum_lower, node_set: root}

  # ---- the deformable football: the half z <= 0 of the ellipsoid, on the plane ----
  - name: football
    when: "${football.model} == deformable"
    mesh: {ellipsoid: {semi_axes_m: ["${football.a_m}", "${football.b_m}", "${football.b_m}"],
                       divisions: "${football.divisions}", map: "${football.mesh_map}", half: "-z"}}
    material: {model: neo-hookean, E: "${football.E}", nu: "${football.nu}", rho: "${football.rho}",
               prony: [{g: "${football.prony_g}", tau_s: "${football.prony_tau_s}"}]}
    damping: {alpha: "${football.alpha}", alpha_relative_to: self}
    placement: {translation_m: ["${football.x_m}", "${football.y_m}", "${football.z_m}"]}
    constraints:
      symmetry_planes: [{normal: z, at_m: "${football.z_m}", tolerance_m: 1.0e-6}]
    initial_velocity_m_s: ["${-pallet.speed_1_m_s}", 0, 0]

rigid_bodies:
  # ---- the rigid football: half the mass, moving in the symmetry plane ----
  - name: football
    when: "${football.model} == rigid"
    type: dynamic
    shape: {ellipsoid: {semi_axes_m: ["${football.a_m}", "${football.b_m}", "${football.b_m}"]}}
    mass_kg: "${football.mass_kg / 2}"
    pose: {translation_m: ["${football.x_m}", "${football.y_m}", "${football.z_m}"]}
    initial_velocity_m_s: ["${-pallet.speed_1_m_s}", 0, 0]
    locked_dofs: [uz, rx, ry]
    sampled_half: -z                # its contact with pallet, drums and floor: the half z <= 0

  - name: pallet
    type: kinematic
    shape: {box: {half_extents_m: [0.1, 0.0025, 0.025]}}
    pose: {translation_m: ["${football.x_m + pallet.offset_x_m}", "${pallet.top_m - 0.0025}", "${football.z_m}"]}
    motion:
      translation:
        direction: [-1, 0, 0]
        profile:
          kind: step
          levels: [[0, "${pallet.speed_1_m_s}"], ["${pallet.slowdown_s}", "${pallet.speed_2_m_s}"]]

  - name: drum_upper
    type: kinematic
    shape: {cylinder: {radius_m: "${A.radius_m}", half_height_m: 0.02}}
    pose: {translation_m: ["${hand.axis_x_m}", "${hand.height_origin_m + A.height_m}", "${hand.axis_z_m}"]}
    motion:
      rotation:
        axis: [0, -1, 0]
        pivot_m: ["${hand.axis_x_m}", 0, "${hand.axis_z_m}"]
        profile: {kind: step, levels_rpm: [["${hand.start_s}", "${hand.rpm}"]]}

  - name: drum_lower
    type: kinematic
    shape: {cylinder: {radius_m: "${C.radius_m}", half_height_m: 0.02}}
    pose: {translation_m: ["${hand.axis_x_m}", "${hand.height_origin_m + D.height_m + 0.003}", "${hand.axis_z_m}"]}
    motion:
      rotation:
        axis: [0, -1, 0]
        pivot_m: ["${hand.axis_x_m}", 0, "${hand.axis_z_m}"]
        profile: {kind: step, levels_rpm: [["${hand.start_s}", "${hand.rpm}"]]}

  - name: floor
    type: static
    shape: {plane: {}}
    pose: {translation_m: [0, "${pallet.top_m - 0.025}", 0]}

contacts:
  - {name: A, pair: [finger_A, football], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: B, pair: [finger_B, football], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: C, pair: [finger_C, football], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: D, pair: [finger_D, football], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: E, pair: [finger_E, football], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: pallet, pair: [football, pallet], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}",
     rolling_resistance_m: "${football.rolling_resistance_m}", when: "${football.model} == deformable"}
  - {name: pallet, pair: [football, pallet], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}",
     damping_ratio: "${football.rigid_damping}", when: "${football.model} == rigid"}
  - {name: drum_upper, pair: [football, drum_upper], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: drum_lower, pair: [football, drum_lower], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}
  - {name: floor, pair: [football, floor], mu_static: "${friction.static}", mu_dynamic: "${friction.dynamic}"}

probes:
  - {name: football, kind: body_center, body: football}
  - {name: pallet, kind: body_center, body: pallet}
  - {name: tip_A, kind: finger_tip, body: finger_A}
  - {name: tip_B, kind: finger_tip, body: finger_B}
  - {name: tip_C, kind: finger_tip, body: finger_C}
  - {name: tip_D, kind: finger_tip, body: finger_D}
  - {name: tip_E, kind: finger_tip, body: finger_E}
  - {name: contact_A, kind: contact_force, pair: [finger_A, football]}
  - {name: contact_B, kind: contact_force, pair: [finger_B, football]}
  - {name: contact_C, kind: contact_force, pair: [finger_C, football]}
  - {name: contact_D, kind: contact_force, pair: [finger_D, football]}
  - {name: contact_E, kind: contact_force, pair: [finger_E, football]}
  - {name: contact_pallet, kind: contact_force, pair: [football, pallet]}
  - {name: stress_A, kind: max_stress, body: finger_A}
  - {name: stress_B, kind: max_stress, body: finger_B}
  - {name: stress_C, kind: max_stress, body: finger_C}
  - {name: stress_D, kind: max_stress, body: finger_D}
  - {name: stress_E, kind: max_stress, body: finger_E}
  - {name: stress_football, kind: max_stress, body: football, when: "${football.model} == deformable"}
  - {name: energy, kind: energies}

analysis:
  lift: {body: football, axis: y, threshold_m: 0.005, rest_time_s: 0.5}
  # the football at rest on the pallet: the pallet carries its weight within 2% (from
  # t = 0 until the fingers come, and from when it comes to rest after release)
  rest: {body: football, support: pallet, tolerance: 0.02}
  release_contacts: [A, B, C, D, E]

output:
  every_s: 5.0e-4
  fields: {every_s: 0.02, format: xdmf}
