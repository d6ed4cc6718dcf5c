# The real beam of scenes/realbeam.yaml with the 52 g weight of load case `load52`
# attached where it sits: on the top edge of the free end. The weight (taken as a steel
# cube of 18.8 mm, 52 g, centred on the end's top edge: its centre 9.4 mm above the top
# face at x = 0) is clamped to the end; the nodes of the end face's upper half
# ("x>=0 && z>=0.02", two rows of the 4 x 4 face) and the weight move as one rigid body
# (point_masses[].offset_m from those nodes' centroid (0, 0.015, 0.025) to the weight's
# centre (0, 0.015, 0.0394); inertia_kg_m2 = m s^2 / 6 = 3.1e-6 about each axis).
#
# Against realbeam.yaml's equal split over the whole end face (load.mass_kg=0.052,
# undamped, 4.5 s; first frequency from the up-crossings of marker m0's z, static sag
# the mean of m0's z after 0.5 s):
#   equal split over the face x = 0:            4.30 Hz, m0 sag 15.7 mm
#   this scene (rigid top patch, offset, inertia): 3.98 Hz, m0 sag 16.7 mm
# The weight's height above the beam (its rotary inertia about the bending axis and the
# moment of its weight as the end turns) lowers the frequency by 7% and adds 6% to the
# sag; the record's first frequency loaded is 4.4 Hz, so the offset alone does not
# explain the difference between model and rig (E, the clamp and damping are fitted
# against it in `cosim damping fit`).
#
#   cosim run scenes/realbeam_load_offset.yaml --out out/realbeam_offset

description: the real beam with its 52 g end weight attached on the top edge as a rigid body with offset and inertia

parameters:
  load.mass_kg: 0.052      # the load52 weight (kg)

simulation:
  end_time_s: 4.5
  gravity: [0, 0, -9.81]

fe_bodies:
  - name: beam
    mesh:
      box: {lengths_m: [0.1, 0.03, 0.03], divisions: [10, 3, 3], origin_m: [-0.1, 0, 0]}
    material: {model: neo-hookean, E: 263824, nu: 0.499, rho: 1070}
    damping: {alpha: 0}
    constraints:
      fixed: ["x<=-0.1"]
    point_masses:
      - node_set: "x>=0 && z>=0.02"
        mass_kg: "${load.mass_kg}"
        offset_m: [0, 0, 0.0144]
        inertia_kg_m2: [3.1e-6, 3.1e-6, 3.1e-6]

# The markers' nominal positions (m, beam frame); each probe is the mesh node nearest
# to its marker (markers stand a few mm off the surface).
probes:
  - {name: m0, kind: point, body: beam, nearest_to_m: [0, 0.015, 0.036]}
  - {name: m1, kind: point, body: beam, nearest_to_m: [0, -0.006, 0.024]}
  - {name: m2, kind: point, body: beam, nearest_to_m: [0, 0.036, 0.006]}
  - {name: m3, kind: point, body: beam, nearest_to_m: [-0.094, -0.01, -0.001]}
  - {name: m4, kind: point, body: beam, nearest_to_m: [-0.094, 0.04, 0.0275]}
  - {name: m5, kind: point, body: beam, nearest_to_m: [-0.094, 0.04, 0]}

output:
  every_s: 1.0e-3
  plots: false
