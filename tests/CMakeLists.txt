find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; each test file is tests/<module>/test_<unit>.cpp.
# Tests whose name ends in "Long" are verification runs labelled `long` and kept out
# of the default suite (run them with tools/verify.sh).
foreach(module fe rigid coupling src)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${module} ${sources})
  # Each suite links only its own module, which keeps the dependency direction honest.
  if(module STREQUAL "src")
    set(module_library cosim_app)
  else()
    set(module_library cosim_${module})
  endif()
  target_link_libraries(test_${module} PRIVATE ${module_library} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    COSIM_BINARY="${PROJECT_BINARY_DIR}/cosim"
    COSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(test_${module} TEST_FILTER "-*Long*" PROPERTIES LABELS quick
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(test_${module} TEST_FILTER "*Long*" TEST_SUFFIX ".long"
                       PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
endforeach()
target_sources(test_coupling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/coupling/simple_rigid.cpp)

if(COSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
