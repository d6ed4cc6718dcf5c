# A torque-limited drum drive loaded two-way: one 4.5-in SM-A finger on a drum
# (r = 83 mm, the lbts upper drum) commanded to 20 rpm from rest, its tip striking a
# static block about 15 degrees on. The drive (rigid_bodies[].motion.rotation.drive,
# pi_torque) spins the drum up at its torque limit, then the finger's contact with the
# block loads the drum through the finger's root and the drum slows: the `drum` probe
# records commanded and actual angle and rate, the motor torque and the load torque.
#
#   cosim run scenes/drum_drive.yaml --out out/drum_drive
#   cosim run scenes/drum_drive.yaml --set drive.torque_limit_N_m=0.1   # a weaker motor
# Without the `drive` block the drum turns exactly as commanded (the ideal drive).
#
# Units SI, Y up; the drum turns about -Y (clockwise seen from above), so the finger,
# radial along +X at t = 0, sweeps towards +Z.
description: >-
  One 4.5-in finger on a pi_torque drum drive (20 rpm command, 0.3 N m limit) striking a
  static block: the drum slows when the finger hits

parameters:
  drive.inertia_kg_m2: 0.008      # an aluminium drum 83 mm x 40 mm (2.3 kg), m r^2 / 2
  drive.kp_N_m_s_rad: 0.5
  drive.ki_N_m_rad: 5.0
  drive.torque_limit_N_m: 0.3
  drum.rpm: 20
  drum.radius_m: 0.083
  finger.height_m: 0.0762

simulation:
  end_time_s: 0.3
  gravity: [0, 0, 0]

fe_bodies:
  - name: finger
    mesh: {finger: {model: SM-A, length_m: 0.1143}}
    damping: {alpha: 180}
    placement:
      rotations:
        - {axis: [1, 0, 0], angle_deg: 90}  # the thin (bending) direction horizontal
      translation_m: ["${drum.radius_m}", "${finger.height_m}", 0]
    attach_to: {body: drum, node_set: root}

rigid_bodies:
  - name: drum
    type: kinematic
    shape: {cylinder: {radius_m: "${drum.radius_m}", half_height_m: 0.02}}
    pose: {translation_m: [0, "${finger.height_m}", 0]}
    motion:
      rotation:
        axis: [0, -1, 0]
        pivot_m: [0, 0, 0]
        profile: {kind: step, levels_rpm: [[0.0, "${drum.rpm}"]]}
        drive:
          model: pi_torque
          inertia_kg_m2: "${drive.inertia_kg_m2}"
          kp_N_m_s_rad: "${drive.kp_N_m_s_rad}"
          ki_N_m_rad: "${drive.ki_N_m_rad}"
          torque_limit_N_m: "${drive.torque_limit_N_m}"
  - name: block
    type: static
    shape: {box: {half_extents_m: [0.03, 0.03, 0.02]}}
    pose: {translation_m: [0.18, "${finger.height_m}", 0.07]}

contacts:
  - {name: strike, pair: [finger, block], mu_static: 0.4, mu_dynamic: 0.3}

probes:
  - {name: drum, kind: drive, body: drum}
  - {name: tip, kind: finger_tip, body: finger}
  - {name: strike, kind: contact_force, pair: [finger, block]}
  - {name: energy, kind: energies}

output:
  every_s: 1.0e-3
  plots: false
