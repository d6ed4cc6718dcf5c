# Experiments as library functions returning result structs: time-step study, timing,
# modal, damping identification; a scene run with its output files.
add_library(cosim_studies STATIC
  damping.cpp
  impulse_preset.cpp
  measured_record.cpp
  modal.cpp
  least_squares.cpp
  nelder_mead.cpp
  record_comparison.cpp
  ring_down.cpp
  scene_run.cpp
  timing.cpp
  timestep.cpp
)
target_include_directories(cosim_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_studies PUBLIC cosim_run cosim_io cosim_model)
