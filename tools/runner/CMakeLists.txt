# The experiment runner: trials, experiments, shards, merges, summaries.
add_library(troupe_runner STATIC experiment.cpp trial_runner.cpp summary.cpp score_worker.cpp eta_estimator.cpp)
add_library(troupe::runner ALIAS troupe_runner)
target_include_directories(troupe_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_runner PUBLIC troupe::inprocess troupe::common troupe::strict_yaml nlohmann_json::nlohmann_json)

add_executable(troupe-run main.cpp)
target_link_libraries(troupe-run PRIVATE troupe::runner CLI11::CLI11)
target_compile_definitions(troupe-run PRIVATE TROUPE_VERSION="${PROJECT_VERSION}")
add_dependencies(troupe-run troupe-server troupe-robot)
