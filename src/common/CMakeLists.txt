# Errors with context, text utilities, JSON. Standard library only.
add_library(cosim_common STATIC
  error.cpp
  json.cpp
  text.cpp
)
target_include_directories(cosim_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(cosim_common PUBLIC COSIM_VERSION="${PROJECT_VERSION}")
