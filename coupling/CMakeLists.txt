# Broad phase (FCL), penalty contact with Coulomb friction, co-simulation loop.
add_library(cosim_coupling STATIC
  broad_phase.cpp
  contact.cpp
  contact_state.cpp
  convex_contact.cpp
  cosimulation.cpp
  friction.cpp
  rolling_resistance.cpp
  surface_samples.cpp
  world_rigid_system.cpp)
target_include_directories(cosim_coupling PUBLIC ${PROJECT_SOURCE_DIR})
# libccd is FCL's GJK/EPA/MPR solver (GST_LIBCCD, coupling/convex_contact.cpp): linked
# explicitly (found in the top-level CMakeLists.txt), not only through FCL's link interface.
target_link_libraries(cosim_coupling PUBLIC cosim_fe cosim_rigid fcl PkgConfig::CCD)
