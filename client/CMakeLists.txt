# Device proxies and the attach / lock-step protocol for robot processes.
add_library(troupe_client STATIC robot_link.cpp)
add_library(troupe::client ALIAS troupe_client)
target_include_directories(troupe_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_client PUBLIC troupe::proto)
