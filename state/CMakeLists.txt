# The run-state archive interface (state/state_archive.hpp): header only, below every
# engine layer, so that fe/, rigid/ and coupling/ describe their own state for
# checkpoints without knowing files (the io layer implements the archive on HDF5).
add_library(cosim_state INTERFACE)
target_include_directories(cosim_state INTERFACE ${PROJECT_SOURCE_DIR})
