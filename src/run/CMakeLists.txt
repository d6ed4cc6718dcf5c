# The one run loop, its observers (statistics and analysis, probe recorder, sampled
# outputs), the stop token, progress. Writes through the TimeHistorySink interface.
add_library(cosim_run STATIC
  checkpoint.cpp
  executor.cpp
  probe_recorder.cpp
  probe_sensor.cpp
  probe_sampler.cpp
  progress.cpp
  run_guards.cpp
  run_loop.cpp
  scene_runtime.cpp
  signal_stop.cpp
  statistics.cpp
)
target_include_directories(cosim_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_run PUBLIC cosim_model)
