# The application: experiments, output writers and the `cosim` command line.
file(GLOB COSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM COSIM_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(cosim_app STATIC ${COSIM_APP_SOURCES})
target_include_directories(cosim_app PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(cosim_app PUBLIC cosim_fe cosim_coupling ${HDF5_C_LIBRARIES}
                      yaml-cpp CLI11::CLI11)
target_compile_definitions(cosim_app PUBLIC COSIM_VERSION="${PROJECT_VERSION}"
                           COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(cosim main.cpp)
target_link_libraries(cosim PRIVATE cosim_app)
set_target_properties(cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
