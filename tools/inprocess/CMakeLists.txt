# Trials in one process: the Trial with the robots' controllers plugged in
# (the runner's --engine inprocess, the benchmarks, the tests).
add_library(troupe_inprocess STATIC inprocess_trial.cpp trial_recorder.cpp)
add_library(troupe::inprocess ALIAS troupe_inprocess)
target_include_directories(troupe_inprocess PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_inprocess PUBLIC troupe::server_io troupe::control)
