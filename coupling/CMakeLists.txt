# Broad phase (FCL), penalty contact with Coulomb friction, co-simulation loop.
file(GLOB COSIM_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(COSIM_COUPLING_SOURCES)
  add_library(cosim_coupling STATIC ${COSIM_COUPLING_SOURCES})
else()
  add_library(cosim_coupling INTERFACE)
endif()
target_include_directories(cosim_coupling INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_coupling INTERFACE cosim_fe cosim_rigid fcl)
