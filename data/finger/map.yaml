# How a finger rig's record maps onto the finger impulse scenes
# (scenes/finger_impulse_*.yaml) for `cosim damping fit` and `cosim diagnose`: a CSV of
# the tip's y displacement (m, the scene's bending direction) against time (s), time 0
# at the strike, the tip at rest in the first row:
#
#   t_s,tip_y_m
#   0.0000,0.0
#   0.0005,-0.00012
#   ...
time_column: t_s
displacements:
  tip: {y: tip_y_m}
channel: {displacement: tip, probe: tip}
frame: {fit: identity}
release: {detect: time, time_s: 0, baseline_s: 0}
