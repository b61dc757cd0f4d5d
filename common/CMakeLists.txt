# Header-only pieces shared by the server and the client: named random streams,
# the strict YAML reader, bounded reading of the files a user names
# (input_file.hpp) and one exit status for a bad command line (cli_parse.hpp).
add_library(troupe_common INTERFACE)
add_library(troupe::common ALIAS troupe_common)
target_include_directories(troupe_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(troupe_strict_yaml INTERFACE)
add_library(troupe::strict_yaml ALIAS troupe_strict_yaml)
target_link_libraries(troupe_strict_yaml INTERFACE troupe::common yaml-cpp)
