# Rigid multibody world on Bullet (double precision). Knows nothing about FE.
file(GLOB COSIM_RIGID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(COSIM_RIGID_SOURCES)
  add_library(cosim_rigid STATIC ${COSIM_RIGID_SOURCES})
else()
  add_library(cosim_rigid INTERFACE)
endif()
target_include_directories(cosim_rigid INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_rigid INTERFACE PkgConfig::BULLET Eigen3::Eigen)
