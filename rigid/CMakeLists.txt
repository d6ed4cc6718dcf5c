# Rigid multibody world on Bullet (double precision). Knows nothing about FE.
add_library(cosim_rigid STATIC
  drive.cpp
  motion_profile.cpp
  shapes.cpp
  surface_mesh_io.cpp
  world.cpp)
target_include_directories(cosim_rigid PUBLIC ${PROJECT_SOURCE_DIR})
# PkgConfig::BULLET is an imported target: its include directory is a SYSTEM one for
# consumers, so Bullet's own header warnings do not show up under -Wall -Wextra. It
# also carries -DBT_USE_DOUBLE_PRECISION, which every user of Bullet types must share.
target_link_libraries(cosim_rigid PUBLIC PkgConfig::BULLET Eigen3::Eigen cosim_state)
