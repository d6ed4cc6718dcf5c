# How the realbeam rig's motion-capture records (gravity_*.csv, load52_*.csv) map
# onto scenes/realbeam.yaml. One map serves every run of the rig.
#
# Scene (beam) frame: clamp face at x = -0.1 m, free end at x = 0, cross-section
# y, z in [0, 0.03] m, gravity along -z. The capture frame differs (gravity along -x,
# long axis near +z), so the markers' positions in the first frames, while the beam is
# still held straight, are fitted rigidly (Kabsch) onto their nominal beam-frame
# positions (from the rig's description, see README.md); that rotation brings every
# frame into the beam frame.
time_column: t_s
markers:
  m0: [m0_x_m, m0_y_m, m0_z_m]
  m1: [m1_x_m, m1_y_m, m1_z_m]
  m2: [m2_x_m, m2_y_m, m2_z_m]
  m3: [m3_x_m, m3_y_m, m3_z_m]
  m4: [m4_x_m, m4_y_m, m4_z_m]
  m5: [m5_x_m, m5_y_m, m5_z_m]
# m0 sits on top of the free end, 6 mm above the surface (the scene probe m0 is the
# surface node under it). Only the vertical component (z, the bending direction) is
# compared: the marker's stand-off would add the end face's rotation times 6 mm to x,
# which a surface node does not have.
channel: {marker: m0, probe: m0, components: [z]}
frame:
  fit: rigid
  markers: [m0, m1, m2, m3, m4, m5]
  nominal:
    m0: [0, 0.015, 0.036]
    m1: [0, -0.006, 0.024]
    m2: [0, 0.036, 0.006]
    m3: [-0.094, -0.01, -0.001]
    m4: [-0.094, 0.04, 0.0275]
    m5: [-0.094, 0.04, 0]
  frames: 10
  capture_gravity: [-1, 0, 0]
release:
  detect: displacement
  threshold_m: 0.0005
  baseline_s: 0.3
