# Scene files: the spec as plain data, one description per setting, YAML reading,
# parameters, `when:` and `--set` overrides. The only layer that includes yaml-cpp.
add_library(cosim_scene STATIC
  channel_map.cpp
  parameters.cpp
  parser.cpp
)
target_include_directories(cosim_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_scene PUBLIC cosim_common cosim_fe cosim_rigid PRIVATE yaml-cpp)
# TEMPORARY (restructure in progress): the parser resolves finger recipes of model/.
target_link_libraries(cosim_scene PUBLIC cosim_model)
