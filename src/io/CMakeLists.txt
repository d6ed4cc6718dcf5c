# Writers and readers of files: HDF5 time histories (the TimeHistorySink of src/run/;
# <hdf5.h> only here), XDMF/VTU fields, CalculiX decks, atomic writes and the plot
# scripts.
add_library(cosim_io STATIC
  calculix.cpp
  checkpoint.cpp
  field_output.cpp
  field_snapshots.cpp
  hdf5_output.cpp
  output_files.cpp
)
target_include_directories(cosim_io PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(cosim_io PUBLIC cosim_run cosim_scene cosim_fe ${HDF5_C_LIBRARIES})
target_link_libraries(cosim_io PUBLIC cosim_common)
