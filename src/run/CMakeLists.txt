# The one run loop, its observers (probes, samplers, analysis), stop token, progress.
add_library(cosim_run STATIC
  progress.cpp
)
target_include_directories(cosim_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_run PUBLIC cosim_model)
