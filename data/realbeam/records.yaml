# The realbeam rig's records for `cosim diagnose`: calibrate the baseline on the
# self-weight release, look for the gap on the 52 g release, hold the replicates out.
scene: ../../scenes/realbeam.yaml
map: map.yaml
calibrate:
  - {file: gravity_a.csv, set: {load.mass_kg: 0}}
diagnose:
  - {file: load52_a.csv, set: {load.mass_kg: 0.052}}
heldout:
  - {file: gravity_b.csv, set: {load.mass_kg: 0}}
  - {file: load52_b.csv, set: {load.mass_kg: 0.052}}
effects: ../../scenes/effects/beam.yaml
