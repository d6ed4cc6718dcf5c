# The real-beam rig of data/realbeam: a 30 x 30 x 100 mm Dragon Skin 10 silicone beam,
# one 30 x 30 end clamped, held straight and released under gravity; it falls and rings
# down about its static deflection. Motion capture of six markers (m0..m5) is the
# measured record (data/realbeam/*.csv, mapped onto this scene by data/realbeam/map.yaml).
#
# Frame (the beam's own, as the rig's description gives the marker positions): the long
# axis is x, clamp face at x = -0.1 m, free end at x = 0; the cross-section is
# y, z in [0, 0.03] m; gravity is -z, the bending direction. (The rigid frame fit of the
# capture data puts gravity 6.7 deg off -z, towards +x: the rig's beam points slightly
# downwards, or the nominal marker positions are a little off; the bending load differs
# by 1 - cos 6.7 deg = 0.7%, left out here.)
#
# Start: straight and unloaded at t = 0, gravity from t = 0 (the release). Material: the
# source's own fit, E = 263824 Pa, nu = 0.499, rho = 1070 kg/m^3, as a starting point
# for `cosim damping fit`. Mesh: 10 x 3 x 3 one-point hexes (first bending mode 7.43 Hz;
# 14 x 4 x 4: 7.41 Hz, 20 x 6 x 6: 7.39 Hz).
#
# Load case `load52`: a 52 g weight on the top edge of the free end. Here it is a point
# mass load.mass_kg (gravity acts on it, and its inertia lowers the frequency: 7.75 Hz ->
# 4.4 Hz measured) split equally over the nodes of the free-end face x = 0: the weight's
# moment about the clamp is the same, its rotary inertia about the end slightly less.
# scenes/realbeam_load_offset.yaml attaches it where it sits instead (the top of the end
# face as one rigid body with the weight's offset and inertia) and states the change.
#
#   cosim run scenes/realbeam.yaml --out out/realbeam
#   cosim run scenes/realbeam.yaml --set load.mass_kg=0.052 --out out/realbeam52
#   cosim damping fit --scene scenes/realbeam.yaml --measured data/realbeam/gravity_a.csv \
#     --map data/realbeam/map.yaml --fit alpha,E,t0 \
#     --validate-on data/realbeam/load52_a.csv --validate-set load.mass_kg=0.052
description: clamped 30 x 30 x 100 mm Dragon Skin 10 beam released under gravity (real rig, data/realbeam)

parameters:
  load.mass_kg: 0.0        # weight on the free end (kg): 0 gravity case, 0.052 load52
  load.mass_factor: 1.0    # true / stated load mass (the diagnosis's load_mass effect, scenes/effects/beam.yaml)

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
      - {node_set: "x>=0", mass_kg: "${load.mass_kg * load.mass_factor}"}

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
