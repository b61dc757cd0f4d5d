# The robot side: the protocol library (attach, readings, commands), the
# client-side device proxies, and the behaviour-based controllers.
add_library(troupe_client STATIC robot_link.cpp client_lanes.cpp bundle_reader.cpp command_bundle.cpp device_proxies.cpp)
add_library(troupe::client ALIAS troupe_client)
target_include_directories(troupe_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_client PUBLIC troupe::proto troupe::common)

# Every algorithm is one file in control/algorithms/ (and one row of the table
# in control/algorithms.cpp): the folder is taken whole, so adding one touches
# no build file.
file(GLOB troupe_algorithm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/control/algorithms/*.cpp)
add_library(troupe_control STATIC
  control/params.cpp
  control/param_keys.cpp
  control/conditions.cpp
  control/behaviours.cpp
  control/network.cpp
  control/algorithms.cpp
  control/controller.cpp
  control/state_message.cpp
  ${troupe_algorithm_sources})
add_library(troupe::control ALIAS troupe_control)
target_include_directories(troupe_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/control)
target_link_libraries(troupe_control PUBLIC troupe::client troupe::common PRIVATE troupe::strict_yaml)

add_executable(troupe-robot robot_main.cpp)
target_link_libraries(troupe-robot PRIVATE troupe::control CLI11::CLI11)
