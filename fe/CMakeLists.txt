# Explicit finite elements. Depends on Eigen (and Spectra's headers for modal
# analysis) only: nothing here knows about Bullet, FCL or file formats beyond meshes.
add_library(cosim_fe STATIC
  geometry.cpp
  material.cpp
  frequency_range_damping.cpp
  mesh.cpp
  mesh_generators.cpp
  mesh_io.cpp
  mesh_io_detail.cpp
  mesh_io_inp.cpp
  mesh_io_msh.cpp
  mesh_quality.cpp
  modal.cpp
  model_step.cpp
  model.cpp
  rigid_cluster.cpp
  solid_elements.cpp
  stable_time_step.cpp
  stiffness.cpp
  supports.cpp
  time_history.cpp)
target_include_directories(cosim_fe PUBLIC ${PROJECT_SOURCE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(cosim_fe PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX cosim_state)
