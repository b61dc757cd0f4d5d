# troupe-view: the browser viewer (civetweb for HTTP and WebSocket), replay of
# LCM logs, and headless rendering (Cairo; ffmpeg for clips). Its library speaks
# the wire types only and links neither the server nor the controllers; the
# program links the in-process engine (tools/inprocess) for one thing alone: to
# play re-simulation recordings (common/resim_format.hpp), whose messages are
# made again by running the trial.
# Debian's civetweb CMake config also names the civetweb server program (another
# package), so the library is found by hand.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(troupe_civetweb INTERFACE)
target_include_directories(troupe_civetweb SYSTEM INTERFACE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(troupe_civetweb INTERFACE ${CIVETWEB_LIBRARY} ${CMAKE_DL_LIBS})
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

# What a trial looks like, from its messages: the Scene and the frames drawn of it (Cairo).
# Apart, so that a program drawing a trial of its own (tools/inprocess/trial_picture.hpp)
# needs neither civetweb nor the log readers.
add_library(troupe_viewer_frame STATIC scene.cpp frame_painter.cpp)
add_library(troupe::viewer_frame ALIAS troupe_viewer_frame)
target_include_directories(troupe_viewer_frame PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_viewer_frame PUBLIC troupe::proto troupe::common nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::CAIRO)

add_library(troupe_viewer STATIC http_guard.cpp page_messages.cpp web_server.cpp live_source.cpp log_index.cpp replay_source.cpp render.cpp)
add_library(troupe::viewer ALIAS troupe_viewer)
target_include_directories(troupe_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_viewer PUBLIC troupe::viewer_frame troupe::proto troupe::common troupe::compact_log nlohmann_json::nlohmann_json
                      PRIVATE troupe_civetweb Threads::Threads)

add_executable(troupe-view main.cpp)
target_link_libraries(troupe-view PRIVATE troupe::viewer troupe::inprocess CLI11::CLI11)

# The page, beside the programs as in an installed tree (bin/../share/troupe/viewer).
foreach(file index.html viewer.js viewer.css)
  configure_file(web/${file} ${TROUPE_SHARE_DIR}/viewer/${file} COPYONLY)
endforeach()
install(TARGETS troupe-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/troupe/viewer)
