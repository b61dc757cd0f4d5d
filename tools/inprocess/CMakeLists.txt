# Trials in one process: the Trial with the robots' controllers plugged in
# (the runner's --engine inprocess, the benchmarks, the tests), and their
# recordings, and the playing of re-simulation recordings (resim_playback.hpp).
add_library(troupe_inprocess STATIC inprocess_trial.cpp trial_recorder.cpp resim_playback.cpp)
add_library(troupe::inprocess ALIAS troupe_inprocess)
target_include_directories(troupe_inprocess PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_inprocess PUBLIC troupe::server_io troupe::control troupe::compact_log)

# A trial in this process drawn as troupe-view render draws a recorded one (trial_picture.hpp):
# apart from troupe_inprocess, so that only what draws links the viewer's frames and Cairo.
add_library(troupe_trial_picture STATIC trial_picture.cpp)
add_library(troupe::trial_picture ALIAS troupe_trial_picture)
target_include_directories(troupe_trial_picture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_trial_picture PUBLIC troupe::server_io troupe::viewer_frame)
