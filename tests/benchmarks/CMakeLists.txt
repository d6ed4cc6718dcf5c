find_package(benchmark REQUIRED)
# bench_<library>.cpp links the library it measures.
add_executable(bench_fe bench_fe.cpp)
target_link_libraries(bench_fe PRIVATE cosim_fe benchmark::benchmark)
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE cosim_coupling benchmark::benchmark)
