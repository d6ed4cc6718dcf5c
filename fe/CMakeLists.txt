# Explicit finite elements. Depends on Eigen (and Spectra's headers for modal
# analysis) only: nothing here knows about Bullet, FCL or file formats beyond meshes.
file(GLOB COSIM_FE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cosim_fe STATIC ${COSIM_FE_SOURCES})
target_include_directories(cosim_fe PUBLIC ${PROJECT_SOURCE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(cosim_fe PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
