cmake_minimum_required(VERSION 3.22)
# C is enabled because FindHDF5 probes the C compiler.
project(cosim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COSIM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(COSIM_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)

# ccache, when installed, makes rebuilds (and builds in several checkouts) cheap.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(COSIM_NATIVE)
  # AVX-512 off: Eigen 3.4 + GCC 12 warn falsely in its AVX-512 paths, and 256-bit
  # vectors are as fast here for 3x3 and 8-node kernels.
  add_compile_options(-march=native -mno-avx512f)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(fcl REQUIRED)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)  # FCL's GJK/EPA solver, linked explicitly
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

# One library per top-level module; dependencies point one way:
# state (the run-state archive interface, header only) <- fe (Eigen), rigid (Bullet)
# <- coupling (fe + rigid + FCL) <- src/ layers
# (common <- scene <- model <- run <- io, studies <- cli; README: Architecture).
add_subdirectory(state)
add_subdirectory(fe)
add_subdirectory(rigid)
add_subdirectory(coupling)
add_subdirectory(src)

# The plots package (python/cosim_plots) beside the executable, where cosim looks for
# it (src/io/output_files.hpp): a link in the build tree, a copy when installed.
include(GNUInstallDirs)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/cosim/python)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python/cosim_plots ${PROJECT_BINARY_DIR}/share/cosim/python/cosim_plots
     SYMBOLIC)
install(DIRECTORY python/cosim_plots DESTINATION ${CMAKE_INSTALL_DATADIR}/cosim/python
        PATTERN __pycache__ EXCLUDE)

if(COSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
