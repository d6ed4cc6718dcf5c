# The `cosim` command line: the only place that includes CLI11.
add_library(cosim_cli STATIC
  cmd_blind.cpp
  cmd_damping.cpp
  cmd_diagnose.cpp
  cmd_impulse.cpp
  cmd_modal.cpp
  cmd_run.cpp
  cmd_scene.cpp
  cmd_sweep.cpp
  cmd_timestep.cpp
  cmd_timing.cpp
)
target_include_directories(cosim_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_cli PUBLIC cosim_diagnosis cosim_studies cosim_run cosim_io cosim_model cosim_scene CLI11::CLI11)

add_executable(cosim main.cpp)
target_link_libraries(cosim PRIVATE cosim_cli)
set_target_properties(cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS cosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
