# The sim-to-real diagnosis: records files, the gap of a scene on measured records
# (by window, feature and band), the evaluation of a scene on every record.
add_library(cosim_diagnosis STATIC
  blind.cpp
  diagnose.cpp
  evaluate.cpp
  gap.cpp
)
target_include_directories(cosim_diagnosis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosim_diagnosis PUBLIC cosim_studies cosim_scene)
