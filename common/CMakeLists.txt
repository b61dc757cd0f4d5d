# Header-only helpers that both the server's I/O layer and the client use.
add_library(troupe_strict_yaml INTERFACE)
add_library(troupe::strict_yaml ALIAS troupe_strict_yaml)
target_include_directories(troupe_strict_yaml INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_strict_yaml INTERFACE yaml-cpp)
