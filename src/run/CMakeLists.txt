# The one run loop, its observers (statistics and analysis, probe recorder, sampled
# outputs), the stop token, progress. Writes through the TimeHistorySink interface.
add_library(cosim_run STATIC
  checkpoint.cpp
  executor.cpp
  mpi_ranks.cpp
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

# MPI ranks for the executor (src/run/mpi_ranks.hpp) when an MPI is installed
# (OpenMPI from Debian: openmpi-bin libopenmpi-dev); without one the executor runs
# local worker processes only.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(cosim_run PUBLIC MPI::MPI_CXX)
  target_compile_definitions(cosim_run PRIVATE COSIM_WITH_MPI=1)
  message(STATUS "cosim: MPI ranks for the executor (${MPI_CXX_LIBRARIES})")
endif()
