# Spec -> runtime objects: FE bodies, the rigid world, contacts, attachments, loads,
# probes. Knows nothing of run loops or files.
add_library(cosim_model STATIC
  fe_mesh_builder.cpp
  finger_models.cpp
  node_selection.cpp
  placement.cpp
  rigid_shapes.cpp
  scene_body.cpp
  scene_model.cpp
)
target_include_directories(cosim_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_model PUBLIC cosim_scene cosim_fe cosim_rigid cosim_coupling)
