# Scene files: the spec as plain data, one description per setting, YAML reading,
# parameters, `when:` and `--set` overrides. The only layer that includes yaml-cpp.
add_library(cosim_scene STATIC
  archive.cpp
  channel_map.cpp
  conditions.cpp
  effect_library.cpp
  finger_recipe.cpp
  json_writer.cpp
  overrides.cpp
  parameters.cpp
  parser.cpp
  read_scene.cpp
  records_file.cpp
  scene_error.cpp
  scene_parameters.cpp
  schema.cpp
  schema_doc.cpp
  selectors.cpp
  spec.cpp
  sweep_grid.cpp
  validator.cpp
  yaml_file_reader.cpp
  yaml_tree.cpp
)
target_include_directories(cosim_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_scene PUBLIC cosim_common cosim_fe cosim_rigid PRIVATE yaml-cpp)
