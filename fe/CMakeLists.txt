# Explicit finite elements. Depends on Eigen (and Spectra's headers for modal
# analysis) only: nothing here knows about Bullet, FCL or file formats beyond meshes.
add_library(cosim_fe STATIC
  geometry.cpp
  hex8_batch.cpp
  hex8_batch_portable.cpp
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
  model_hex8_batch.cpp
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

# The batched hex8 kernel (fe/hex8_batch.hpp) in two instruction-set variants of one
# source: AVX2+FMA, chosen at run time on CPUs that have it, and a portable one that
# on x86-64 is built without AVX (so it is the code a pre-AVX2 CPU runs, whatever
# COSIM_NATIVE says, and the tests check it on every machine).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" COSIM_COMPILER_HAS_AVX2)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND COSIM_COMPILER_HAS_AVX2)
  target_sources(cosim_fe PRIVATE hex8_batch_avx2.cpp)
  set_source_files_properties(hex8_batch_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(hex8_batch_portable.cpp PROPERTIES COMPILE_OPTIONS "-mno-avx")
  set_source_files_properties(hex8_batch.cpp PROPERTIES COMPILE_DEFINITIONS COSIM_HEX8_BATCH_AVX2=1)
endif()
