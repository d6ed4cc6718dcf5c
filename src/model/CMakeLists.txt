# Spec -> runtime objects: FE bodies, the rigid world, contacts, attachments, probes.
add_library(cosim_model STATIC
  finger_models.cpp
  scene_body.cpp
  scene_runtime.cpp
)
target_include_directories(cosim_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_model PUBLIC cosim_scene cosim_fe cosim_rigid cosim_coupling)
# TEMPORARY (restructure in progress): the runtime writes HDF5 through io/.
target_link_libraries(cosim_model PUBLIC cosim_io)
