# The simulation core: Box2D world, device models, metric. No LCM, YAML or CLI.
add_library(troupe_core STATIC
  core/world_def.cpp
  core/polygon.cpp
  core/obstacle_bodies.cpp
  core/world_event.cpp
  core/metric.cpp
  core/floor_plan.cpp
  core/wall_index.cpp
  core/devices/gripper.cpp
  core/devices/laser.cpp
  core/devices/blobfinder.cpp
  core/devices/ranger.cpp
  core/devices/bumper.cpp
  core/devices/fiducial.cpp
  core/devices/sense_devices.cpp
  core/box2d_timers.cpp
  core/simulation.cpp
  core/simulation_changes.cpp
  core/worker_pool.cpp)
add_library(troupe::core ALIAS troupe_core)
target_include_directories(troupe_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
find_package(Threads REQUIRED)
target_link_libraries(troupe_core PUBLIC Eigen3::Eigen troupe::common Threads::Threads PRIVATE box2d::box2d)

# A whole trial around the core: hooks, the record that explains it (server/trial/trial.hpp).
add_library(troupe_trial STATIC
  trial/trial.cpp
  trial/trial_stats.cpp
  trial/world_events.cpp)
add_library(troupe::trial ALIAS troupe_trial)
target_include_directories(troupe_trial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/trial)
target_link_libraries(troupe_trial PUBLIC troupe::core)

# The server's I/O around the core: world files, results files, the LCM adapter, the observers' feed, and the server's rooms.
add_library(troupe_server_io STATIC
  io/world_loader.cpp
  io/floor_plan_image.cpp
  io/floor_plan_section.cpp
  io/obstacle_sections.cpp
  io/world_keys.cpp
  io/stage_syntax.cpp
  io/stage_colours.cpp
  io/stage_world.cpp
  io/device_sections.cpp
  io/results_writer.cpp
  io/lcm_codec.cpp
  io/event_log.cpp
  io/readings_bundles.cpp
  io/robot_links.cpp
  io/trial_feed.cpp
  io/server_transport.cpp
  io/robot_admission.cpp
  io/supervisor_service.cpp
  io/team_waits.cpp
  io/event_actions.cpp
  io/resim_recording.cpp
  io/step_loop.cpp
  io/clock_policies.cpp
  io/arena_server.cpp)
add_library(troupe::server_io ALIAS troupe_server_io)
target_include_directories(troupe_server_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(troupe_server_io PUBLIC troupe::trial troupe::proto troupe::strict_yaml troupe::compact_log nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::PNG PkgConfig::NETPBM)
target_compile_definitions(troupe_server_io PRIVATE TROUPE_VERSION="${PROJECT_VERSION}")

add_executable(troupe-server main.cpp)
target_link_libraries(troupe-server PRIVATE troupe::server_io CLI11::CLI11)
target_compile_definitions(troupe-server PRIVATE TROUPE_VERSION="${PROJECT_VERSION}")

# Stage's world files (docs/STAGE.md): converted to a troupe world's YAML for a person to read and edit.
add_executable(troupe-import-stage import_stage.cpp)
target_link_libraries(troupe-import-stage PRIVATE troupe::server_io CLI11::CLI11)
