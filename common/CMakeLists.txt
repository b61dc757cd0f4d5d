# Header-only pieces shared by the server and the client: named random streams,
# the strict YAML reader, bounded reading of the files a user names
# (input_file.hpp) and one exit status for a bad command line (cli_parse.hpp).
add_library(troupe_common INTERFACE)
add_library(troupe::common ALIAS troupe_common)
target_include_directories(troupe_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(troupe_strict_yaml INTERFACE)
add_library(troupe::strict_yaml ALIAS troupe_strict_yaml)
target_link_libraries(troupe_strict_yaml INTERFACE troupe::common yaml-cpp)

# The compact recording format (compact_log.hpp): written by the server and the
# in-process recorder, read by troupe-view. zlib compresses its blocks.
find_package(ZLIB REQUIRED)
add_library(troupe_compact_log STATIC compact_log.cpp)
add_library(troupe::compact_log ALIAS troupe_compact_log)
target_include_directories(troupe_compact_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_compact_log PRIVATE ZLIB::ZLIB)
