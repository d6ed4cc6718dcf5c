# The template of a finger rig's records for `cosim blind make` (no finger rig record
# is in the repository): the layout (time from the strike, the tip's y displacement,
# as data/finger/map.yaml reads it), the sampling (2 kHz, 0.1 s) and the rig's three
# configurations. The CSVs hold zeros: `blind make` takes only their time axis and
# rest from them, and the noise from the library's blind.noise_m.
#   calibrate: the 5 mN s tip pulse of scenes/finger_impulse_4p5in.yaml
#   diagnose:  the whole finger set moving at 0.15 m/s (the first mode alone)
#   heldout:   a pulse of twice the impulse
scene: ../../../scenes/finger_impulse_4p5in.yaml
map: ../map.yaml
effects: ../../../scenes/effects/finger.yaml
calibrate:
  - {file: pulse.csv, set: {strike.impulse_N_s: 0.005}}
diagnose:
  - {file: velocity.csv, set: {strike.impulse_N_s: 0, strike.velocity_m_s: 0.15}}
heldout:
  - {file: pulse_double.csv, set: {strike.impulse_N_s: 0.01}}
