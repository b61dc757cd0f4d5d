# Benchmarks behind 'tools/troupe bench'. They print figures; they never fail on speed.
add_executable(troupe-bench-core core_bench.cpp)
target_include_directories(troupe-bench-core PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(troupe-bench-core PRIVATE troupe::server_io CLI11::CLI11)

add_executable(troupe-bench-floor-plan floor_plan_bench.cpp)
target_include_directories(troupe-bench-floor-plan PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(troupe-bench-floor-plan PRIVATE troupe::server_io CLI11::CLI11)

add_executable(troupe-bench-controllers controller_bench.cpp)
target_link_libraries(troupe-bench-controllers PRIVATE troupe::inprocess CLI11::CLI11)

add_executable(troupe-bench-soak soak_bench.cpp)
target_link_libraries(troupe-bench-soak PRIVATE troupe::inprocess CLI11::CLI11)

add_executable(troupe-bench-lcm-floor lcm_floor_bench.cpp)
target_link_libraries(troupe-bench-lcm-floor PRIVATE troupe::proto troupe::common CLI11::CLI11)

# One lock-step round's server-side work (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(troupe-bench-round round_bench.cpp)
target_link_libraries(troupe-bench-round PRIVATE troupe::server_io benchmark::benchmark)
